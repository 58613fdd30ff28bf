// Triangle set-up: the vertex stage (transform, outcodes, window positions once per vertex), then
// per triangle the trivial reject, clipping in homogeneous space against the near plane and the
// guard band, snapping to 1/256 pixel and the depth and normal planes (ScanTri, NormalPlane).
//
// Overflow: triangles reaching beyond a guard band of kGuardPixels around the viewport are clipped,
// so snapped coordinates stay below 2^25 in magnitude and every edge function value below 2^52:
// exact in int64 (and in double) with margin.
#include <algorithm>
#include <cmath>
#include <string>

#if defined(__aarch64__)
#include <arm_neon.h>
#else
#include <emmintrin.h>
#endif

#include "binning.h"
#include "ssao/core/error.h"

namespace ssao::raster_detail {

namespace {

// Clip coordinates are kept in double from the vertex transform on: a huge triangle clipped at the
// near plane would otherwise carry the float rounding of its far-away vertices (1e-5 relative
// depth error for a 200-unit floor seen from 1 unit away) into every pixel near the camera.
struct ClipVertex {
    glm::dvec4 clip;
    glm::vec3 normal; // eye space
};

// Plane through three window-space points: value and gradient at point 0. Zero gradient for a
// triangle whose unsnapped area vanishes (a sliver that snapping widened).
struct PlaneFit {
    double det, ax, ay, bx, by;
    PlaneFit(const double* xw, const double* yw)
        : ax(xw[1] - xw[0]), ay(yw[1] - yw[0]), bx(xw[2] - xw[0]), by(yw[2] - yw[0]) {
        det = ax * by - bx * ay;
    }
    // (d/dx, d/dy) of the plane through (v0, v1, v2): (az by - bz ay) / det and
    // (ax bz - bx az) / det side by side in one register (one division instruction for two, SSE2
    // on x86-64, NEON on aarch64: the same IEEE operations); both zero if either is not finite.
    struct Gradient {
        double dx, dy;
    };
    Gradient gradient(double v0, double v1, double v2) const {
        if (det == 0.0) return {0.0, 0.0};
        const double az = v1 - v0, bz = v2 - v0;
#if defined(__aarch64__)
        const double l0[2] = {az, ax}, r0[2] = {by, bz}, l1[2] = {bz, bx}, r1[2] = {ay, az};
        const float64x2_t num = vsubq_f64(vmulq_f64(vld1q_f64(l0), vld1q_f64(r0)),
                                          vmulq_f64(vld1q_f64(l1), vld1q_f64(r1)));
        const float64x2_t g = vdivq_f64(num, vdupq_n_f64(det));
        const uint64x2_t ok = vcltq_f64(vabsq_f64(g), vdupq_n_f64(INFINITY));
        if ((vgetq_lane_u64(ok, 0) & vgetq_lane_u64(ok, 1)) == 0) return {0.0, 0.0};
        return {vgetq_lane_f64(g, 0), vgetq_lane_f64(g, 1)};
#else
        const __m128d num = _mm_sub_pd(_mm_mul_pd(_mm_setr_pd(az, ax), _mm_setr_pd(by, bz)),
                                       _mm_mul_pd(_mm_setr_pd(bz, bx), _mm_setr_pd(ay, az)));
        const __m128d g = _mm_div_pd(num, _mm_set1_pd(det));
        const __m128d magnitude = _mm_andnot_pd(_mm_set1_pd(-0.0), g);
        const bool finite = _mm_movemask_pd(_mm_cmplt_pd(magnitude, _mm_set1_pd(INFINITY))) == 3;
        if (!finite) return {0.0, 0.0};
        return {_mm_cvtsd_f64(g), _mm_cvtsd_f64(_mm_unpackhi_pd(g, g))};
#endif
    }
};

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

// Window coordinates beyond this (in pixels) cannot come from a vertex inside the guard band.
constexpr double kSafeWindow = kMaxViewport + 2 * kGuardPixels;

// False when w <= 0 (possible inside the clip volume only at w == 0), or when the window position
// is not inside the guard band (give or take rounding): clipping a triangle whose coordinates are
// ~1e30 loses all precision, and its snapped vertices would overflow the fixed-point arithmetic.
inline bool project(const Setup& s, const glm::dvec4& c, Projected& p) {
    const double w = c.w;
    if (!(w > 0.0)) return false;
    p.inv_w = 1.0 / w;
    p.xw = c.x * p.inv_w * s.half_w + s.half_w;
    p.yw = c.y * p.inv_w * s.half_h + s.half_h;
    if (!(std::fabs(p.xw) <= kSafeWindow && std::fabs(p.yw) <= kSafeWindow)) return false;
    p.wz = c.z * p.inv_w * 0.5 + 0.5;
    p.sx = int32_t(int64_t(std::floor(p.xw * double(kSubpixel) + 0.5)));
    p.sy = int32_t(int64_t(std::floor(p.yw * double(kSubpixel) + 0.5)));
    return true;
}

// Snaps one (already clipped and projected) triangle into `t` and `np`; false (and counted) when it
// has no area, faces away (when culling) or covers no pixel centre. Inlined into the loop over
// unclipped triangles, which then passes the vertices in registers (out of line it costs about 10 %
// of the set-up); the rare pieces of clipped triangles call it through assemble_clipped.
__attribute__((always_inline)) inline bool assemble(const Setup& s, const Projected* const* pv,
                                                    const glm::vec3* const* nrm, uint32_t prim,
                                                    ScanTri& t, NormalPlane& np,
                                                    TriangleCounts& counts) {
    int64_t x[3], y[3];
    double wz[3], inv_w[3], xw[3], yw[3];
    for (int i = 0; i < 3; ++i) {
        xw[i] = pv[i]->xw;
        yw[i] = pv[i]->yw;
        wz[i] = pv[i]->wz;
        inv_w[i] = pv[i]->inv_w;
        x[i] = pv[i]->sx;
        y[i] = pv[i]->sy;
    }
    const int64_t area2 = edge_function(x[0], y[0], x[1], y[1], x[2], y[2]);
    if (area2 == 0) {
        ++counts.dropped;
        return false;
    }
    if (area2 < 0 && s.cull_backfaces) {
        ++counts.culled;
        return false;
    }
    if (area2 < 0) { // make it counter-clockwise; a back face keeps its own normals
        std::swap(x[1], x[2]);
        std::swap(y[1], y[2]);
    }
    // Pixel (px, py) has its centre at (256 px + 128, 256 py + 128).
    const int64_t min_x = std::min({x[0], x[1], x[2]}), max_x = std::max({x[0], x[1], x[2]});
    const int64_t min_y = std::min({y[0], y[1], y[2]}), max_y = std::max({y[0], y[1], y[2]});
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
        return false;
    }
    for (int i = 0; i < 3; ++i) {
        t.x[i] = int32_t(x[i]);
        t.y[i] = int32_t(y[i]);
    }
    t.bx0 = int(bx0);
    t.bx1 = int(bx1);
    t.by0 = int(by0);
    t.by1 = int(by1);
    // Edge i is opposite vertex i: from vertex i+1 to vertex i+2.
    t.bias = 0;
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        if (!is_top_left(x[b] - x[a], y[b] - y[a])) t.bias |= 1u << i;
    }
    t.small =
        max_x - min_x <= kSmallExtent * kSubpixel && max_y - min_y <= kSmallExtent * kSubpixel;
    // Attribute planes do not depend on the vertex order, so they use the unswapped vertices.
    const PlaneFit fit(xw, yw);
    t.z0 = wz[0];
    t.x0 = xw[0];
    t.y0 = yw[0];
    const PlaneFit::Gradient gz = fit.gradient(wz[0], wz[1], wz[2]);
    t.dzdx = gz.dx;
    t.dzdy = gz.dy;
    np.x0 = float(xw[0]);
    np.y0 = float(yw[0]);
    np.prim = prim;
    for (int c = 0; c < 3; ++c) {
        double q[3];
        for (int i = 0; i < 3; ++i) q[i] = double((*nrm[i])[c]) * inv_w[i];
        const PlaneFit::Gradient g = fit.gradient(q[0], q[1], q[2]);
        const double ddx = g.dx, ddy = g.dy;
        // Relative to the float-rounded origin, so that q0 + dqdx (x - x0) is exact at vertex 0.
        np.q0[c] = float(q[0] + ddx * (double(np.x0) - xw[0]) + ddy * (double(np.y0) - yw[0]));
        np.dqdx[c] = float(ddx);
        np.dqdy[c] = float(ddy);
    }
    return true;
}

__attribute__((noinline)) bool assemble_clipped(const Setup& s, const Projected* const* pv,
                                                const glm::vec3* const* nrm, uint32_t prim,
                                                ScanTri& t, NormalPlane& np,
                                                TriangleCounts& counts) {
    return assemble(s, pv, nrm, prim, t, np, counts);
}

bool finite4(const glm::dvec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

} // namespace

void setup_chunk(const FrameInputs& in, RasterFrame& f, int c, int64_t* sort_ns) {
    const Setup& s = f.s;
    const Mesh& mesh = *in.mesh;
    const VertexData& vd = f.vd;
    ChunkOut& out = f.chunks[size_t(c)];
    const size_t begin = size_t(c) * kTriangleChunk,
                 end = std::min(in.ntri, begin + kTriangleChunk);
    const bool flat = vd.eye_nrm.empty();
    const size_t nv = mesh.positions.size();
    const uint32_t ntri = f.ntri;
    out.overflow.clear();
    out.overflow_normals.clear();
    out.bad_index = SIZE_MAX;
    TriangleCounts counts; // kept here during the loop, stored at the end
    size_t emitted = 0;
    begin_bins(s, end - begin, out);
    for (size_t tri = begin; tri < end; ++tri) {
        const uint32_t* idx = &mesh.indices[3 * tri];
        if (idx[0] >= nv || idx[1] >= nv || idx[2] >= nv) {
            out.bad_index = 3 * tri + (idx[0] >= nv ? 0 : idx[1] >= nv ? 1 : 2);
            break;
        }
        const VertexOut* v[3] = {&vd.out[idx[0]], &vd.out[idx[1]], &vd.out[idx[2]]};
        const uint32_t any = v[0]->code | v[1]->code | v[2]->code;
        if (any & kNotFinite) {
            ++counts.dropped;
            continue;
        }
        glm::vec3 face_normal(0.0f);
        if (flat) {
            // Face normal in eye space from the eye-space positions (counter-clockwise front).
            const glm::vec3 e1 = vd.eye_pos[idx[1]] - vd.eye_pos[idx[0]];
            const glm::vec3 e2 = vd.eye_pos[idx[2]] - vd.eye_pos[idx[0]];
            const glm::vec3 c = glm::cross(e1, e2);
            const float len2 = glm::dot(c, c);
            if (!(len2 > 0.0f) || !std::isfinite(len2)) {
                ++counts.dropped;
                continue;
            }
            face_normal = c * (1.0f / std::sqrt(len2));
        }
        // Trivial reject: all three outside one frustum plane.
        if (v[0]->code & v[1]->code & v[2]->code & kOutsideMask) {
            ++counts.culled;
            continue;
        }
        if (any & kNeedsClip) {
            ++counts.clipped;
            ClipVertex a[9], b[9]; // up to 3 + 5 vertices after five planes
            for (int i = 0; i < 3; ++i) {
                a[i].clip = vd.clip[idx[i]];
                a[i].normal = flat ? glm::vec3(0.0f) : vd.eye_nrm[idx[i]];
            }
            using C = const glm::dvec4&;
            const double gx = s.guard_x, gy = s.guard_y;
            int n = 3;
            n = clip_polygon(a, n, b, [](C c) { return c.z + c.w; });
            n = clip_polygon(b, n, a, [gx](C c) { return gx * c.w - c.x; });
            n = clip_polygon(a, n, b, [gx](C c) { return gx * c.w + c.x; });
            n = clip_polygon(b, n, a, [gy](C c) { return gy * c.w - c.y; });
            n = clip_polygon(a, n, b, [gy](C c) { return gy * c.w + c.y; });
            for (int i = 1; i + 1 < n; ++i) {
                const ClipVertex* fan[3] = {&b[0], &b[i], &b[i + 1]};
                Projected p[3];
                bool ok = true;
                for (int k = 0; k < 3 && ok; ++k) ok = project(s, fan[k]->clip, p[k]);
                if (!ok) {
                    ++counts.dropped;
                    continue;
                }
                const Projected* pv[3] = {&p[0], &p[1], &p[2]};
                const glm::vec3* nrm[3] = {flat ? &face_normal : &fan[0]->normal,
                                           flat ? &face_normal : &fan[1]->normal,
                                           flat ? &face_normal : &fan[2]->normal};
                ScanTri t;
                NormalPlane np;
                if (assemble_clipped(s, pv, nrm, uint32_t(tri), t, np, counts)) {
                    bin_triangle(s, t, ntri + uint32_t(out.overflow.size()), out);
                    out.overflow.push_back(t);
                    out.overflow_normals.push_back(np);
                }
            }
            continue;
        }
        if (any & kBadW) {
            ++counts.dropped;
            continue;
        }
        const Projected* pv[3] = {&v[0]->p, &v[1]->p, &v[2]->p};
        const glm::vec3* nrm[3] = {flat ? &face_normal : &vd.eye_nrm[idx[0]],
                                   flat ? &face_normal : &vd.eye_nrm[idx[1]],
                                   flat ? &face_normal : &vd.eye_nrm[idx[2]]};
        if (assemble(s, pv, nrm, uint32_t(tri), f.tris[tri], f.normals[tri], counts)) {
            bin_triangle(s, f.tris[tri], uint32_t(tri), out);
            ++emitted;
        }
    }
    out.counts = counts;
    out.emitted = emitted;
    const int64_t t_sort = sort_ns ? profile_clock_ns() : 0;
    finish_bins(s, out);
    if (sort_ns) *sort_ns += profile_clock_ns() - t_sort;
}

void check_inputs(const Mesh& mesh, const RasterParams& params) {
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
}

[[noreturn]] void throw_bad_index(const Mesh& mesh, size_t i) {
    throw Error("rasterize: triangle " + std::to_string(i / 3) + " uses vertex " +
                std::to_string(mesh.indices[i]) + " of " + std::to_string(mesh.positions.size()));
}

// Vertex stage, chunk c: transform, outcodes, and the window position of every vertex that needs
// no clipping (each vertex is shared by about six triangles).
void vertex_chunk(const FrameInputs& in, RasterFrame& f, int c) {
    const Setup& s = f.s;
    const Mesh& mesh = *in.mesh;
    VertexData& vd = f.vd;
    const double gx = s.guard_x, gy = s.guard_y;
    const glm::dmat4 view_d = in.view_d, projection_d = in.projection_d;
    const glm::mat3 normal_matrix = in.normal_matrix;
    const size_t b = size_t(c) * kVertexChunk, e = std::min(in.nv, b + kVertexChunk);
    for (size_t i = b; i < e; ++i) {
        const glm::dvec4 eye = view_d * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0);
        if (in.flat)
            vd.eye_pos[i] = glm::vec3(eye);
        else
            vd.eye_nrm[i] = normal_matrix * mesh.normals[i];
        const glm::dvec4 cv = projection_d * eye;
        vd.clip[i] = cv;
        VertexOut& o = vd.out[i];
        if (!finite4(cv)) {
            o.code = kNotFinite;
            continue;
        }
        uint32_t code = 0;
        code |= (cv.w - cv.x < 0) ? 1u : 0u;
        code |= (cv.w + cv.x < 0) ? 2u : 0u;
        code |= (cv.w - cv.y < 0) ? 4u : 0u;
        code |= (cv.w + cv.y < 0) ? 8u : 0u;
        code |= (cv.w - cv.z < 0) ? 16u : 0u;
        code |= (cv.w + cv.z < 0) ? 32u : 0u;
        if (cv.z + cv.w < 0 || gx * cv.w - cv.x < 0 || gx * cv.w + cv.x < 0 ||
            gy * cv.w - cv.y < 0 || gy * cv.w + cv.y < 0)
            code |= kNeedsClip;
        else if (!project(s, cv, o.p))
            code |= kBadW;
        o.code = code;
    }
}

} // namespace ssao::raster_detail
