// Tile-binned, fixed-point, half-space rasterizer (Pineda 1988) that writes what an OpenGL frame
// buffer would hold: float window depth and eye-space normals.
//
// Determinism: every value a pixel receives is a function of one triangle's set-up and the pixel's
// absolute coordinates, evaluated in exact integer or fixed-order IEEE arithmetic. Triangles are
// binned to tiles in submission order and each tile is rasterized by one task, so neither thread
// count nor scheduling can change a bit.
//
// Overflow: coordinates are snapped to 1/256 pixel in int64. Triangles reaching beyond a guard band
// of kGuardPixels around the viewport are clipped (with the near plane) in homogeneous space, so
// snapped coordinates stay below 2^25 in magnitude and every edge function value below 2^52: exact
// in int64 (and in double) with margin.
#include "ssao/raster/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <emmintrin.h>
#include <string>

#include <glm/glm.hpp>

#include "ssao/raster/parallel.h"

namespace ssao {

namespace {

constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixel = int64_t(1) << kSubpixelBits;
// Tiles are bands of full rows: a wide triangle is then walked once per row, not once per row and
// tile column, and a band's depth rows (1920 x 16 floats = 120 KiB) stay in L2. 68 bands at 1080p
// are plenty for dynamic hand-out to a few threads.
constexpr int kTileRows = 16;
constexpr int kTileColumns = 2048;
constexpr double kGuardPixels = 16384.0;
constexpr int kMaxViewport = 65536;
constexpr int kTriangleChunk = 2048;
constexpr uint32_t kNoRecord = 0xffffffffu;

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// Clip coordinates are kept in double from the vertex transform on: a huge triangle clipped at the
// near plane would otherwise carry the float rounding of its far-away vertices (1e-5 relative
// depth error for a 200-unit floor seen from 1 unit away) into every pixel near the camera.
struct ClipVertex {
    glm::dvec4 clip;
    glm::vec3 normal; // eye space
};

// A triangle ready for scan conversion: snapped, counter-clockwise, with the per-vertex terms
// that depth and perspective-correct normal interpolation need.
struct RasterTriangle {
    int64_t x[3], y[3];     // window position in 1/256 pixel
    int64_t bias[3];        // 0 for top-left edges (inclusive), 1 otherwise: the fill rule
    int bx0, by0, bx1, by1; // pixel bounding box, inclusive, clamped to the viewport
    // Window depth as a plane through the unsnapped vertices, z = z0 + dzdx (x - x0) + dzdy (y -
    // y0): snapping moves a vertex by up to 1/512 pixel, which on a steep plane near the horizon
    // would shift depth by several float ulps.
    double z0, x0, y0, dzdx, dzdy;
};

// What the normal resolve needs of a triangle, kept apart so that the resolve pass streams 48
// bytes per triangle: the eye normal divided by clip w is affine in window space (perspective-
// correct interpolation), q(x, y) = q0 + dqdx (x - x0) + dqdy (y - y0), and the common factor
// 1 / sum(l_i / w_i) cancels when the result is normalized.
struct NormalPlane {
    float x0, y0;
    glm::vec3 q0, dqdx, dqdy;
    uint32_t prim;
};

// Plane through three window-space points: value and gradient at point 0. Zero gradient for a
// triangle whose unsnapped area vanishes (a sliver that snapping widened).
struct PlaneFit {
    double det, ax, ay, bx, by;
    PlaneFit(const double* xw, const double* yw)
        : ax(xw[1] - xw[0]), ay(yw[1] - yw[0]), bx(xw[2] - xw[0]), by(yw[2] - yw[0]) {
        det = ax * by - bx * ay;
    }
    void gradient(double v0, double v1, double v2, double& ddx, double& ddy) const {
        const double az = v1 - v0, bz = v2 - v0;
        ddx = det != 0.0 ? (az * by - bz * ay) / det : 0.0;
        ddy = det != 0.0 ? (ax * bz - bx * az) / det : 0.0;
        if (!std::isfinite(ddx) || !std::isfinite(ddy)) ddx = ddy = 0.0;
    }
};

// Edge function of edge a->b at fixed-point point (px, py): twice the signed area of (a, b, p),
// positive when p lies to the left of a->b (inside a counter-clockwise triangle).
inline int64_t edge_function(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px,
                             int64_t py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Top-left rule with y up (GL window coordinates, row 0 at the bottom) for a counter-clockwise
// triangle: a left edge runs downward, a top edge is horizontal and runs right to left.
inline bool is_top_left(int64_t dx, int64_t dy) {
    return dy < 0 || (dy == 0 && dx < 0);
}

// Sutherland-Hodgman against one plane, distance d(v) >= 0 inside. The intersection is always
// computed from the inside vertex towards the outside one, so two triangles sharing an edge get
// bit-identical new vertices whatever their winding.
template <class Dist>
int clip_polygon(const ClipVertex* in, int count, ClipVertex* out, Dist dist) {
    int n = 0;
    for (int i = 0; i < count; ++i) {
        const ClipVertex& a = in[i];
        const ClipVertex& b = in[(i + 1) % count];
        const double da = dist(a.clip), db = dist(b.clip);
        if (da >= 0) out[n++] = a;
        if ((da >= 0) != (db >= 0)) {
            const ClipVertex& inside = da >= 0 ? a : b;
            const ClipVertex& outside = da >= 0 ? b : a;
            const double di = da >= 0 ? da : db, dout = da >= 0 ? db : da;
            const double t = di / (di - dout);
            ClipVertex v;
            v.clip = inside.clip + t * (outside.clip - inside.clip);
            v.normal = inside.normal + float(t) * (outside.normal - inside.normal);
            out[n++] = v;
        }
    }
    return n;
}

struct Setup {
    int width, height;
    double half_w, half_h;
    double guard_x, guard_y; // guard band in NDC units
    bool cull_backfaces;
};

struct TriangleCounts {
    size_t dropped = 0, culled = 0, clipped = 0;
};

// Snaps one (already clipped) triangle and appends it to `out` unless it has no area.
void emit_triangle(const Setup& s, const ClipVertex* v, uint32_t prim, bool flat,
                   const glm::vec3& face_normal, std::vector<RasterTriangle>& out,
                   std::vector<NormalPlane>& normals, TriangleCounts& counts) {
    RasterTriangle t;
    double wz[3], inv_w[3], xw[3], yw[3];
    for (int i = 0; i < 3; ++i) {
        const double w = v[i].clip.w;
        if (!(w > 0.0)) {
            ++counts.dropped;
            return;
        }
        inv_w[i] = 1.0 / w;
        xw[i] = v[i].clip.x * inv_w[i] * s.half_w + s.half_w;
        yw[i] = v[i].clip.y * inv_w[i] * s.half_h + s.half_h;
        wz[i] = v[i].clip.z * inv_w[i] * 0.5 + 0.5;
        t.x[i] = int64_t(std::floor(xw[i] * double(kSubpixel) + 0.5));
        t.y[i] = int64_t(std::floor(yw[i] * double(kSubpixel) + 0.5));
    }
    int64_t area2 = edge_function(t.x[0], t.y[0], t.x[1], t.y[1], t.x[2], t.y[2]);
    if (area2 == 0) {
        ++counts.dropped;
        return;
    }
    if (area2 < 0 && s.cull_backfaces) {
        ++counts.culled;
        return;
    }
    if (area2 < 0) { // make it counter-clockwise; a back face keeps its own normals
        std::swap(t.x[1], t.x[2]);
        std::swap(t.y[1], t.y[2]);
    }
    // Attribute planes do not depend on the vertex order, so they use the unswapped vertices.
    const PlaneFit fit(xw, yw);
    t.z0 = wz[0];
    t.x0 = xw[0];
    t.y0 = yw[0];
    fit.gradient(wz[0], wz[1], wz[2], t.dzdx, t.dzdy);
    NormalPlane np;
    np.x0 = float(xw[0]);
    np.y0 = float(yw[0]);
    np.prim = prim;
    for (int c = 0; c < 3; ++c) {
        double q[3];
        for (int i = 0; i < 3; ++i)
            q[i] = double(flat ? face_normal[c] : v[i].normal[c]) * inv_w[i];
        double ddx, ddy;
        fit.gradient(q[0], q[1], q[2], ddx, ddy);
        // Relative to the float-rounded origin, so that q0 + dqdx (x - x0) is exact at vertex 0.
        np.q0[c] = float(q[0] + ddx * (double(np.x0) - xw[0]) + ddy * (double(np.y0) - yw[0]));
        np.dqdx[c] = float(ddx);
        np.dqdy[c] = float(ddy);
    }
    // Edge i is opposite vertex i: from vertex i+1 to vertex i+2.
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        t.bias[i] = is_top_left(t.x[b] - t.x[a], t.y[b] - t.y[a]) ? 0 : 1;
    }
    // Pixel (px, py) has its centre at (256 px + 128, 256 py + 128).
    const int64_t min_x = std::min({t.x[0], t.x[1], t.x[2]});
    const int64_t max_x = std::max({t.x[0], t.x[1], t.x[2]});
    const int64_t min_y = std::min({t.y[0], t.y[1], t.y[2]});
    const int64_t max_y = std::max({t.y[0], t.y[1], t.y[2]});
    auto first_centre = [](int64_t v) { // smallest p with 256 p + 128 >= v
        const int64_t num = v - kSubpixel / 2;
        return num >= 0 ? (num + kSubpixel - 1) / kSubpixel : -((-num) / kSubpixel);
    };
    auto last_centre = [](int64_t v) { // largest p with 256 p + 128 <= v
        const int64_t num = v - kSubpixel / 2;
        return num >= 0 ? num / kSubpixel : -((-num + kSubpixel - 1) / kSubpixel);
    };
    const int64_t bx0 = std::max<int64_t>(0, first_centre(min_x));
    const int64_t bx1 = std::min<int64_t>(s.width - 1, last_centre(max_x));
    const int64_t by0 = std::max<int64_t>(0, first_centre(min_y));
    const int64_t by1 = std::min<int64_t>(s.height - 1, last_centre(max_y));
    if (bx0 > bx1 || by0 > by1) {
        ++counts.culled; // covers no pixel centre
        return;
    }
    t.bx0 = int(bx0);
    t.bx1 = int(bx1);
    t.by0 = int(by0);
    t.by1 = int(by1);
    out.push_back(t);
    normals.push_back(np);
}

bool finite4(const glm::dvec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// Transforms, culls, clips and snaps triangles [begin, end).
void setup_triangles(const Setup& s, const Mesh& mesh, const std::vector<glm::dvec4>& clip,
                     const std::vector<glm::vec3>& eye_pos, const std::vector<glm::vec3>& eye_nrm,
                     size_t begin, size_t end, std::vector<RasterTriangle>& out,
                     std::vector<NormalPlane>& normals, TriangleCounts& counts) {
    const bool flat = eye_nrm.empty();
    for (size_t tri = begin; tri < end; ++tri) {
        const uint32_t* idx = &mesh.indices[3 * tri];
        ClipVertex v[3];
        bool finite = true;
        for (int i = 0; i < 3; ++i) {
            v[i].clip = clip[idx[i]];
            v[i].normal = flat ? glm::vec3(0.0f) : eye_nrm[idx[i]];
            finite = finite && finite4(v[i].clip);
        }
        if (!finite) {
            ++counts.dropped;
            continue;
        }
        glm::vec3 face_normal(0.0f);
        if (flat) {
            // Face normal in eye space from the eye-space positions (counter-clockwise front).
            const glm::vec3 e1 = eye_pos[idx[1]] - eye_pos[idx[0]];
            const glm::vec3 e2 = eye_pos[idx[2]] - eye_pos[idx[0]];
            const glm::vec3 c = glm::cross(e1, e2);
            const float len2 = glm::dot(c, c);
            if (!(len2 > 0.0f) || !std::isfinite(len2)) {
                ++counts.dropped;
                continue;
            }
            face_normal = c * (1.0f / std::sqrt(len2));
        }
        // Trivial reject: all three outside one frustum plane.
        using C = const glm::dvec4&;
        auto all_outside = [&](auto d) {
            return d(v[0].clip) < 0 && d(v[1].clip) < 0 && d(v[2].clip) < 0;
        };
        if (all_outside([](C c) { return c.w - c.x; }) ||
            all_outside([](C c) { return c.w + c.x; }) ||
            all_outside([](C c) { return c.w - c.y; }) ||
            all_outside([](C c) { return c.w + c.y; }) ||
            all_outside([](C c) { return c.w - c.z; }) ||
            all_outside([](C c) { return c.w + c.z; })) {
            ++counts.culled;
            continue;
        }
        const double gx = s.guard_x, gy = s.guard_y;
        auto near_d = [](C c) { return c.z + c.w; };
        auto gx_hi = [gx](C c) { return gx * c.w - c.x; };
        auto gx_lo = [gx](C c) { return gx * c.w + c.x; };
        auto gy_hi = [gy](C c) { return gy * c.w - c.y; };
        auto gy_lo = [gy](C c) { return gy * c.w + c.y; };
        bool needs_clip = false;
        for (int i = 0; i < 3; ++i) {
            C c = v[i].clip;
            needs_clip = needs_clip || near_d(c) < 0 || gx_hi(c) < 0 || gx_lo(c) < 0 ||
                         gy_hi(c) < 0 || gy_lo(c) < 0;
        }
        if (!needs_clip) {
            emit_triangle(s, v, uint32_t(tri), flat, face_normal, out, normals, counts);
            continue;
        }
        ++counts.clipped;
        // Up to 3 + 5 vertices after five planes.
        ClipVertex a[9], b[9];
        int n = 3;
        std::copy(v, v + 3, a);
        n = clip_polygon(a, n, b, near_d);
        n = clip_polygon(b, n, a, gx_hi);
        n = clip_polygon(a, n, b, gx_lo);
        n = clip_polygon(b, n, a, gy_hi);
        n = clip_polygon(a, n, b, gy_lo);
        for (int i = 1; i + 1 < n; ++i) {
            ClipVertex fan[3] = {b[0], b[i], b[i + 1]};
            emit_triangle(s, fan, uint32_t(tri), flat, face_normal, out, normals, counts);
        }
    }
}

// Whether any pixel centre of tile [tx0, tx1] x [ty0, ty1] can be inside all three edges: each
// edge function is affine, so its largest value over the tile's centres is at a corner.
inline bool touches_tile(const RasterTriangle& t, int tx0, int ty0, int tx1, int ty1) {
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const int64_t dx = t.x[b] - t.x[a], dy = t.y[b] - t.y[a];
        // E grows with y when dx > 0 and with x when dy < 0.
        const int64_t px = int64_t(dy < 0 ? tx1 : tx0) * kSubpixel + kSubpixel / 2;
        const int64_t py = int64_t(dx > 0 ? ty1 : ty0) * kSubpixel + kSubpixel / 2;
        if (edge_function(t.x[a], t.y[a], t.x[b], t.y[b], px, py) - t.bias[i] < 0) return false;
    }
    return true;
}

// Floor division and remainder for b > 0: n = q b + r with 0 <= r < b.
inline void floor_divmod(int64_t n, int64_t b, int64_t& q, int64_t& r) {
    q = n / b;
    r = n % b;
    if (r < 0) {
        q -= 1;
        r += b;
    }
}

// Where one edge's half-plane crosses a pixel row, tracked from row to row without division
// (an exact integer DDA). With e the edge value at the row's first pixel and a its step per
// pixel, the covered pixels k satisfy e + a k >= 0:
//   a > 0: k >= bound = ceil(-e / a), kept as -e = bound a - rem, 0 <= rem < a;
//   a < 0: k <= bound = floor(e / -a), kept as  e = bound (-a) + rem, 0 <= rem < -a;
//   a = 0: all pixels or none, by the sign of e.
// Moving down one row adds b to e, so bound moves by a quotient fixed per edge and one carry.
struct EdgeWalk {
    int64_t a = 0, e = 0, bound = 0, rem = 0, step_q = 0, step_r = 0;
    void start(int64_t a_, int64_t e_, int64_t b) {
        a = a_;
        e = e_;
        if (a > 0) {
            floor_divmod(-e, a, bound, rem); // -e = bound a + rem: ceil needs rem folded in
            if (rem != 0) {
                bound += 1;
                rem = a - rem;
            }
            floor_divmod(b, a, step_q, step_r);
        } else if (a < 0) {
            floor_divmod(e, -a, bound, rem);
            floor_divmod(b, -a, step_q, step_r);
        } else {
            step_q = b;
        }
    }
    void next_row() {
        if (a > 0) { // -e' = -e - b = (bound - step_q) a - (rem + step_r)
            bound -= step_q;
            rem += step_r;
            if (rem >= a) {
                bound -= 1;
                rem -= a;
            }
        } else if (a < 0) { // e' = e + b = (bound + step_q)(-a) + rem + step_r
            bound += step_q;
            rem += step_r;
            if (rem >= -a) {
                bound += 1;
                rem += a;
            }
        } else {
            e += step_q;
        }
    }
    void clamp_span(int64_t& lo, int64_t& hi) const {
        if (a > 0)
            lo = std::max(lo, bound);
        else if (a < 0)
            hi = std::min(hi, bound);
        else if (e < 0)
            hi = -1;
    }
};

// Scan-converts one triangle inside one tile: for each row, the exact span of covered pixel
// centres from the three edge functions, then span(y, x_first, x_last, z_row) where the depth of
// pixel x is z_row + dzdx ((x + 0.5) - x0). Long thin triangles cost their rows, not their
// bounding box.
template <class Span>
void raster_in_tile(const RasterTriangle& t, int tx0, int ty0, int tx1, int ty1, Span&& span) {
    const int x0 = std::max(t.bx0, tx0), x1 = std::min(t.bx1, tx1);
    const int y0 = std::max(t.by0, ty0), y1 = std::min(t.by1, ty1);
    if (x0 > x1 || y0 > y1) return;
    const int64_t px0 = int64_t(x0) * kSubpixel + kSubpixel / 2;
    const int64_t py0 = int64_t(y0) * kSubpixel + kSubpixel / 2;
    EdgeWalk walk[3];
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        // Exact integers; the bias turns "> 0 or (== 0 and top-left)" into ">= 0".
        const int64_t e = edge_function(t.x[a], t.y[a], t.x[b], t.y[b], px0, py0) - t.bias[i];
        walk[i].start(-(t.y[b] - t.y[a]) * kSubpixel, e, (t.x[b] - t.x[a]) * kSubpixel);
    }
    const int64_t width = x1 - x0;
    for (int y = y0; y <= y1; ++y) {
        int64_t lo = 0, hi = width;
        for (int i = 0; i < 3; ++i) walk[i].clamp_span(lo, hi);
        if (lo <= hi) {
            // Depth is affine in window space, evaluated from absolute pixel coordinates so that
            // every tile computes the same bits.
            const double z_row = t.z0 + t.dzdy * ((double(y) + 0.5) - t.y0);
            span(y, x0 + int(lo), x0 + int(hi), z_row);
        }
        for (int i = 0; i < 3; ++i) walk[i].next_row();
    }
}

// GL clamps window depth to [0, 1] after clipping (rounding can leave -1e-17 at the near plane).
// Rounded to float first, then clamped: the same value (rounding is monotonic and keeps 0 and 1),
// and the order the SIMD span uses.
inline float window_depth(const RasterTriangle& t, double z_row, int x) {
    const float z = float(z_row + t.dzdx * ((double(x) + 0.5) - t.x0));
    const float lo = z > 0.0f ? z : 0.0f; // -0.0 -> +0.0
    return lo < 1.0f ? lo : 1.0f;
}

// Depth test LESS over pixels [xa, xb] of one row: the first of equal depths wins. Four pixels a
// step with SSE2 (part of x86-64), then one at a time; both compute z in double and round it to
// float once, so they give the same bits.
inline void depth_test_span(const RasterTriangle& t, double z_row, int xa, int xb, uint32_t record,
                            float* depth, uint32_t* records) {
    int x = xa;
    const __m128d dzdx = _mm_set1_pd(t.dzdx), zr = _mm_set1_pd(z_row);
    const __m128d offset = _mm_set1_pd(0.5), x0 = _mm_set1_pd(t.x0);
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    const __m128i rec = _mm_set1_epi32(int(record));
    // Pixel centres x + 0.5 as doubles, stepped by 4: exact, so the same values as in window_depth.
    __m128d xl = _mm_add_pd(_mm_setr_pd(double(x), double(x) + 1.0), offset);
    __m128d xh = _mm_add_pd(xl, _mm_set1_pd(2.0));
    const __m128d four = _mm_set1_pd(4.0);
    for (; x + 3 <= xb; x += 4, xl = _mm_add_pd(xl, four), xh = _mm_add_pd(xh, four)) {
        const __m128d zl = _mm_add_pd(zr, _mm_mul_pd(dzdx, _mm_sub_pd(xl, x0)));
        const __m128d zh = _mm_add_pd(zr, _mm_mul_pd(dzdx, _mm_sub_pd(xh, x0)));
        // Operand order matters: max/min return the second operand on ties, so -0.0 becomes +0.0
        // exactly as in window_depth.
        __m128 z = _mm_movelh_ps(_mm_cvtpd_ps(zl), _mm_cvtpd_ps(zh));
        z = _mm_min_ps(_mm_max_ps(z, zero), one);
        const __m128 d = _mm_loadu_ps(depth + x);
        const __m128 pass = _mm_cmplt_ps(z, d);
        _mm_storeu_ps(depth + x, _mm_or_ps(_mm_and_ps(pass, z), _mm_andnot_ps(pass, d)));
        const __m128i r = _mm_loadu_si128(reinterpret_cast<const __m128i*>(records + x));
        const __m128i m = _mm_castps_si128(pass);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(records + x),
                         _mm_or_si128(_mm_and_si128(m, rec), _mm_andnot_si128(m, r)));
    }
    for (; x <= xb; ++x) {
        const float z = window_depth(t, z_row, x);
        if (z < depth[x]) {
            depth[x] = z;
            records[x] = record;
        }
    }
}

// Perspective-correct eye normal at pixel (x, y), normalized. Opposite vertex normals can cancel
// to zero: the normal of vertex 0 stands in, and (0, 0, 1) if even that is zero.
inline glm::vec3 resolve_normal(const NormalPlane& p, int x, int y) {
    const float dx = (float(x) + 0.5f) - p.x0, dy = (float(y) + 0.5f) - p.y0;
    glm::vec3 n(p.q0.x + p.dqdx.x * dx + p.dqdy.x * dy, p.q0.y + p.dqdx.y * dx + p.dqdy.y * dy,
                p.q0.z + p.dqdx.z * dx + p.dqdy.z * dy);
    float len2 = n.x * n.x + n.y * n.y + n.z * n.z;
    if (!(len2 > 1e-30f) || !std::isfinite(len2)) {
        n = p.q0;
        len2 = n.x * n.x + n.y * n.y + n.z * n.z;
        if (!(len2 > 1e-30f) || !std::isfinite(len2)) return {0.0f, 0.0f, 1.0f};
    }
    const float inv_len = 1.0f / std::sqrt(len2);
    return {n.x * inv_len, n.y * inv_len, n.z * inv_len};
}

// resolve_normal over pixels [xa, xb) of row y, four at a time with SSE2 in the same operation
// order; a group where a normal degenerates falls back to the scalar code.
inline void resolve_run(const NormalPlane& p, int xa, int xb, int y, float* nx, float* ny,
                        float* nz) {
    int x = xa;
    const float dy = (float(y) + 0.5f) - p.y0;
    // q0 + dqdy dy is evaluated per lane in resolve_normal's order: (q0 + dqdx dx) + dqdy dy.
    const __m128 dyv = _mm_set1_ps(dy), x0 = _mm_set1_ps(p.x0);
    const __m128 q0[3] = {_mm_set1_ps(p.q0.x), _mm_set1_ps(p.q0.y), _mm_set1_ps(p.q0.z)};
    const __m128 gx[3] = {_mm_set1_ps(p.dqdx.x), _mm_set1_ps(p.dqdx.y), _mm_set1_ps(p.dqdx.z)};
    const __m128 gy[3] = {_mm_set1_ps(p.dqdy.x), _mm_set1_ps(p.dqdy.y), _mm_set1_ps(p.dqdy.z)};
    __m128 xc = _mm_add_ps(_mm_setr_ps(float(x), float(x) + 1.0f, float(x) + 2.0f, float(x) + 3.0f),
                           _mm_set1_ps(0.5f));
    for (; x + 4 <= xb; x += 4, xc = _mm_add_ps(xc, _mm_set1_ps(4.0f))) {
        const __m128 dx = _mm_sub_ps(xc, x0);
        __m128 n[3];
        for (int c = 0; c < 3; ++c)
            n[c] = _mm_add_ps(_mm_add_ps(q0[c], _mm_mul_ps(gx[c], dx)), _mm_mul_ps(gy[c], dyv));
        const __m128 len2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(n[0], n[0]), _mm_mul_ps(n[1], n[1])),
                                       _mm_mul_ps(n[2], n[2]));
        const __m128 ok = _mm_and_ps(_mm_cmpgt_ps(len2, _mm_set1_ps(1e-30f)),
                                     _mm_cmplt_ps(len2, _mm_set1_ps(INFINITY)));
        if (_mm_movemask_ps(ok) != 0xf) break; // rare: finish this run one pixel at a time
        const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(len2));
        _mm_storeu_ps(nx + x, _mm_mul_ps(n[0], inv));
        _mm_storeu_ps(ny + x, _mm_mul_ps(n[1], inv));
        _mm_storeu_ps(nz + x, _mm_mul_ps(n[2], inv));
    }
    for (; x < xb; ++x) {
        const glm::vec3 n = resolve_normal(p, x, y);
        nx[x] = n.x;
        ny[x] = n.y;
        nz[x] = n.z;
    }
}

// Vertex stage, triangle set-up and binning: everything before scan conversion.
struct Binned {
    std::vector<RasterTriangle> tris;
    std::vector<NormalPlane> normals; // one per triangle in tris
    std::vector<uint32_t> tile_start, bins;
    int tiles_x = 0, ntiles = 0;
};

Binned setup_and_bin(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                     const RasterParams& params, RasterStats& st) {
    const int W = params.width, H = params.height;
    if (W < 1 || H < 1 || W > kMaxViewport || H > kMaxViewport)
        throw Error("rasterize: viewport " + std::to_string(W) + "x" + std::to_string(H) +
                    " outside 1..65536 per side");
    if (mesh.indices.size() % 3 != 0)
        throw Error("rasterize: index count " + std::to_string(mesh.indices.size()) +
                    " is not a multiple of 3");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        throw Error("rasterize: " + std::to_string(mesh.normals.size()) + " normals for " +
                    std::to_string(mesh.positions.size()) + " positions");
    for (size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= mesh.positions.size())
            throw Error("rasterize: triangle " + std::to_string(i / 3) + " uses vertex " +
                        std::to_string(mesh.indices[i]) + " of " +
                        std::to_string(mesh.positions.size()));
    if (size_t(W) * size_t(H) > (size_t(1) << 28))
        throw Error("rasterize: viewport " + std::to_string(W) + "x" + std::to_string(H) +
                    " exceeds 2^28 pixels");
    const int threads = std::max(1, params.threads);
    st.triangles_in = mesh.triangle_count();

    // Vertex stage.
    const size_t nv = mesh.positions.size();
    std::vector<glm::dvec4> clip(nv);
    std::vector<glm::vec3> eye_pos(nv), eye_nrm(mesh.normals.empty() ? 0 : nv);
    const glm::mat3 normal_matrix = glm::mat3(view); // lookAt is a rotation + translation
    const glm::dmat4 view_d(view), projection_d(projection);
    parallel_chunks(threads, int(nv), 8192, [&](int b, int e) {
        for (int i = b; i < e; ++i) {
            const glm::dvec4 eye = view_d * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0);
            eye_pos[i] = glm::vec3(eye);
            clip[i] = projection_d * eye;
            if (!eye_nrm.empty()) eye_nrm[i] = normal_matrix * mesh.normals[i];
        }
    });

    // Triangle set-up in fixed chunks, concatenated in chunk order.
    Setup s;
    s.width = W;
    s.height = H;
    s.half_w = 0.5 * W;
    s.half_h = 0.5 * H;
    s.guard_x = 1.0 + 2.0 * kGuardPixels / W;
    s.guard_y = 1.0 + 2.0 * kGuardPixels / H;
    s.cull_backfaces = params.cull_backfaces;
    const size_t ntri = mesh.triangle_count();
    const int nchunks = int((ntri + kTriangleChunk - 1) / kTriangleChunk);
    std::vector<std::vector<RasterTriangle>> chunk_out(nchunks);
    std::vector<std::vector<NormalPlane>> chunk_normals(nchunks);
    std::vector<TriangleCounts> chunk_counts(nchunks);
    parallel_chunks(threads, nchunks, 1, [&](int b, int e) {
        for (int c = b; c < e; ++c) {
            const size_t tb = size_t(c) * kTriangleChunk;
            const size_t te = std::min(ntri, tb + kTriangleChunk);
            chunk_out[c].reserve(te - tb);
            chunk_normals[c].reserve(te - tb);
            setup_triangles(s, mesh, clip, eye_pos, eye_nrm, tb, te, chunk_out[c], chunk_normals[c],
                            chunk_counts[c]);
        }
    });
    Binned out;
    std::vector<RasterTriangle>& tris = out.tris;
    {
        size_t total = 0;
        for (auto& c : chunk_out) total += c.size();
        tris.reserve(total);
        out.normals.reserve(total);
        for (int c = 0; c < nchunks; ++c) {
            tris.insert(tris.end(), chunk_out[c].begin(), chunk_out[c].end());
            out.normals.insert(out.normals.end(), chunk_normals[c].begin(), chunk_normals[c].end());
            st.triangles_dropped += chunk_counts[c].dropped;
            st.triangles_culled += chunk_counts[c].culled;
            st.triangles_clipped += chunk_counts[c].clipped;
        }
        chunk_out.clear();
    }
    st.triangles_rasterized = tris.size();
    if (tris.size() >= kNoRecord)
        throw Error("rasterize: more than 2^32 - 1 triangles after clipping");

    // Binning: a counting sort of (tile, triangle) pairs, triangles in submission order per tile.
    const int tiles_x = (W + kTileColumns - 1) / kTileColumns,
              tiles_y = (H + kTileRows - 1) / kTileRows;
    const int ntiles = tiles_x * tiles_y;
    out.tiles_x = tiles_x;
    out.ntiles = ntiles;
    std::vector<uint32_t>& tile_start = out.tile_start;
    tile_start.assign(size_t(ntiles) + 1, 0);
    // A triangle is binned to the tiles its bounding box overlaps, except those its edges exclude:
    // a long diagonal sliver would otherwise walk every row of every tile under its box.
    auto for_tiles = [&](const RasterTriangle& t, auto&& fn) {
        const int tx_lo = t.bx0 / kTileColumns, tx_hi = t.bx1 / kTileColumns;
        const int ty_lo = t.by0 / kTileRows, ty_hi = t.by1 / kTileRows;
        const bool single = tx_lo == tx_hi && ty_lo == ty_hi;
        for (int ty = ty_lo; ty <= ty_hi; ++ty)
            for (int tx = tx_lo; tx <= tx_hi; ++tx)
                if (single || touches_tile(t, tx * kTileColumns, ty * kTileRows,
                                           std::min(W, (tx + 1) * kTileColumns) - 1,
                                           std::min(H, (ty + 1) * kTileRows) - 1))
                    fn(size_t(ty) * tiles_x + tx);
    };
    for (const RasterTriangle& t : tris) for_tiles(t, [&](size_t tile) { ++tile_start[tile + 1]; });
    for (int i = 0; i < ntiles; ++i) tile_start[i + 1] += tile_start[i];
    std::vector<uint32_t>& bins = out.bins;
    bins.resize(tile_start[ntiles]);
    {
        std::vector<uint32_t> cursor(tile_start.begin(), tile_start.end() - 1);
        for (uint32_t r = 0; r < tris.size(); ++r) {
            for_tiles(tris[r], [&](size_t tile) { bins[cursor[tile]++] = r; });
        }
    }
    return out;
}

// Each tile is one task; its triangles are visited in submission order.
template <class PerTile, class PerTriangle>
void for_each_tile(int threads, int W, int H, const Binned& b, PerTile&& per_tile,
                   PerTriangle&& per_triangle) {
    parallel_chunks(threads, b.ntiles, 1, [&](int begin, int end) {
        for (int tile = begin; tile < end; ++tile) {
            const int tx0 = (tile % b.tiles_x) * kTileColumns, ty0 = (tile / b.tiles_x) * kTileRows;
            const int tx1 = std::min(W, tx0 + kTileColumns) - 1,
                      ty1 = std::min(H, ty0 + kTileRows) - 1;
            per_tile(tx0, ty0, tx1, ty1);
            for (uint32_t k = b.tile_start[tile]; k < b.tile_start[tile + 1]; ++k)
                per_triangle(b.tris[b.bins[k]], b.bins[k], tx0, ty0, tx1, ty1);
        }
    });
}

} // namespace

GBuffer rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                  const RasterParams& params, RasterStats* stats) {
    GBuffer g;
    rasterize(mesh, view, projection, params, g, stats);
    return g;
}

void rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
               const RasterParams& params, GBuffer& g, RasterStats* stats) {
    RasterStats st;
    const double t0 = now_ms();
    const Binned binned = setup_and_bin(mesh, view, projection, params, st);
    const int W = params.width, H = params.height, threads = std::max(1, params.threads);
    for (FloatPlane* p : {&g.depth, &g.nx, &g.ny, &g.nz}) p->resize(W, H);
    g.prim_id.resize(W, H);
    const double t1 = now_ms();
    st.setup_ms = t1 - t0;

    // Scan conversion. Until the resolve, prim_id holds the index of the visible set-up triangle
    // (a visibility buffer), so overdraw costs no normal interpolation.
    const size_t stride = g.depth.stride();
    for_each_tile(
        threads, W, H, binned,
        [&](int tx0, int ty0, int tx1, int ty1) {
            for (int y = ty0; y <= ty1; ++y) { // clear this tile's pixels (and the row padding)
                const int xe = tx1 == W - 1 ? int(stride) : tx1 + 1;
                std::fill(g.depth.row(y) + tx0, g.depth.row(y) + xe, 1.0f);
                std::fill(g.prim_id.row(y) + tx0, g.prim_id.row(y) + xe, kNoRecord);
            }
        },
        [&](const RasterTriangle& t, uint32_t record, int tx0, int ty0, int tx1, int ty1) {
            raster_in_tile(t, tx0, ty0, tx1, ty1, [&](int y, int xa, int xb, double z_row) {
                depth_test_span(t, z_row, xa, xb, record, g.depth.row(y), g.prim_id.row(y));
            });
        });
    const double t2 = now_ms();
    st.raster_ms = t2 - t1;

    // Resolve: eye normals once per visible pixel, and set-up triangle -> input triangle.
    parallel_chunks(threads, H, 16, [&](int b, int e) {
        for (int y = b; y < e; ++y) {
            float *nx = g.nx.row(y), *ny = g.ny.row(y), *nz = g.nz.row(y);
            uint32_t* prim = g.prim_id.row(y);
            // Runs of one triangle share its plane: four pixels a step with broadcast coefficients.
            for (int x = 0; x < W;) {
                const uint32_t record = prim[x];
                int end = x + 1;
                while (end < W && prim[end] == record) ++end;
                if (record == kNoRecord) {
                    std::fill(nx + x, nx + end, 0.0f);
                    std::fill(ny + x, ny + end, 0.0f);
                    std::fill(nz + x, nz + end, 0.0f);
                } else {
                    const NormalPlane& p = binned.normals[record];
                    resolve_run(p, x, end, y, nx, ny, nz);
                    std::fill(prim + x, prim + end, p.prim);
                }
                x = end;
            }
            for (size_t x = size_t(W); x < stride; ++x) nx[x] = ny[x] = nz[x] = 0.0f;
        }
    });
    st.resolve_ms = now_ms() - t2;
    if (stats) *stats = st;
}

Plane<uint32_t> count_coverage(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                               const RasterParams& params, RasterStats* stats) {
    RasterStats st;
    const Binned binned = setup_and_bin(mesh, view, projection, params, st);
    Plane<uint32_t> count(params.width, params.height, 0u);
    for_each_tile(
        std::max(1, params.threads), params.width, params.height, binned, [](int, int, int, int) {},
        [&](const RasterTriangle& t, uint32_t, int tx0, int ty0, int tx1, int ty1) {
            raster_in_tile(t, tx0, ty0, tx1, ty1, [&](int y, int xa, int xb, double z_row) {
                uint32_t* c = count.row(y);
                for (int x = xa; x <= xb; ++x) c[x] += window_depth(t, z_row, x) < 1.0f;
            });
        });
    if (stats) *stats = st;
    return count;
}

} // namespace ssao
