// Tile-binned, fixed-point, half-space rasterizer (Pineda 1988) that writes what an OpenGL frame
// buffer would hold: float window depth and eye-space normals.
//
// Pipeline: a vertex stage (transform, outcodes and window positions once per vertex), triangle
// set-up and binning in fixed chunks of triangles (each chunk bins its own triangles to tiles, in
// submission order), then one task per tile that clears it, scan-converts its triangles chunk by
// chunk into depth and a visibility buffer, and resolves the visible triangles' normals while the
// tile is still in cache. The tile kernel exists once per instruction set (band_kernel.inl), chosen
// at run time; all give the same bits.
//
// Determinism: every value a pixel receives is a function of one triangle's set-up and the pixel's
// absolute coordinates, evaluated in exact integer or fixed-order IEEE arithmetic. Each tile visits
// its triangles in submission order and is written by one task, so neither thread count nor
// scheduling nor instruction set can change a bit.
//
// Overflow: coordinates are snapped to 1/256 pixel. Triangles reaching beyond a guard band of
// kGuardPixels around the viewport are clipped (with the near plane) in homogeneous space, so
// snapped coordinates stay below 2^25 in magnitude and every edge function value below 2^52: exact
// in int64 (and in double) with margin.
#include "ssao/raster/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <smmintrin.h>

#include <glm/glm.hpp>

#include "raster_internal.h"
#include "ssao/core/parallel.h"

namespace ssao {

using namespace raster_detail;

namespace {

// Tiles are bands of full rows: a wide triangle is then walked once per row, not once per row and
// tile column, and a band's depth and record rows (1920 x 16 x 8 bytes = 240 KiB) stay in L2 from
// the clear through the resolve. 68 bands at 1080p are plenty for dynamic hand-out to a few
// threads.
constexpr int kTileRows = 16;
static_assert(kTileRows <= kMaxRows, "a tile's rows must fit the row-span arrays");
constexpr int kTileColumns = 2048;
constexpr double kGuardPixels = 16384.0;
constexpr int kMaxViewport = 65536;
constexpr int kTriangleChunk = 2048;
constexpr int kVertexChunk = 8192;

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

// Plane through three window-space points: value and gradient at point 0. Zero gradient for a
// triangle whose unsnapped area vanishes (a sliver that snapping widened).
struct PlaneFit {
    double det, ax, ay, bx, by;
    PlaneFit(const double* xw, const double* yw)
        : ax(xw[1] - xw[0]), ay(yw[1] - yw[0]), bx(xw[2] - xw[0]), by(yw[2] - yw[0]) {
        det = ax * by - bx * ay;
    }
    // (d/dx, d/dy) of the plane through (v0, v1, v2): (az by - bz ay) / det and
    // (ax bz - bx az) / det side by side in one register (one division instruction for two);
    // both zero if either is not finite.
    __m128d gradient(double v0, double v1, double v2) const {
        if (det == 0.0) return _mm_setzero_pd();
        const double az = v1 - v0, bz = v2 - v0;
        const __m128d num = _mm_sub_pd(_mm_mul_pd(_mm_setr_pd(az, ax), _mm_setr_pd(by, bz)),
                                       _mm_mul_pd(_mm_setr_pd(bz, bx), _mm_setr_pd(ay, az)));
        const __m128d g = _mm_div_pd(num, _mm_set1_pd(det));
        const __m128d magnitude = _mm_andnot_pd(_mm_set1_pd(-0.0), g);
        const bool finite = _mm_movemask_pd(_mm_cmplt_pd(magnitude, _mm_set1_pd(INFINITY))) == 3;
        return finite ? g : _mm_setzero_pd();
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
    int tiles_x, ntiles;
};

struct TriangleCounts {
    size_t dropped = 0, culled = 0, clipped = 0;
};

// A vertex in window coordinates: position (double), 1/w, and the position snapped to 1/256 pixel.
struct Projected {
    double xw, yw, wz, inv_w;
    int32_t sx, sy;
};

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

// Vertex outcodes: bits 0-5 outside one frustum plane, then the reasons a triangle cannot take the
// fast path.
constexpr uint32_t kOutsideMask = 0x3fu;
constexpr uint32_t kNeedsClip = 1u << 6; // behind the near plane or beyond the guard band
constexpr uint32_t kNotFinite = 1u << 7;
constexpr uint32_t kBadW = 1u << 8; // w <= 0 although inside the clip volume (project fails)

struct VertexOut {
    Projected p; // valid when code has none of kNeedsClip, kNotFinite, kBadW
    uint32_t code;
};

// Snaps one (already clipped and projected) triangle into `t` and `np`; false (and counted) when it
// has no area, faces away (when culling) or covers no pixel centre.
bool assemble(const Setup& s, const Projected* const* pv, const glm::vec3* const* nrm,
              uint32_t prim, ScanTri& t, NormalPlane& np, TriangleCounts& counts) {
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
    const __m128d gz = fit.gradient(wz[0], wz[1], wz[2]);
    t.dzdx = _mm_cvtsd_f64(gz);
    t.dzdy = _mm_cvtsd_f64(_mm_unpackhi_pd(gz, gz));
    np.x0 = float(xw[0]);
    np.y0 = float(yw[0]);
    np.prim = prim;
    for (int c = 0; c < 3; ++c) {
        double q[3];
        for (int i = 0; i < 3; ++i) q[i] = double((*nrm[i])[c]) * inv_w[i];
        const __m128d g = fit.gradient(q[0], q[1], q[2]);
        const double ddx = _mm_cvtsd_f64(g), ddy = _mm_cvtsd_f64(_mm_unpackhi_pd(g, g));
        // Relative to the float-rounded origin, so that q0 + dqdx (x - x0) is exact at vertex 0.
        np.q0[c] = float(q[0] + ddx * (double(np.x0) - xw[0]) + ddy * (double(np.y0) - yw[0]));
        np.dqdx[c] = float(ddx);
        np.dqdy[c] = float(ddy);
    }
    return true;
}

bool finite4(const glm::dvec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// Whether any pixel centre of tile [tx0, tx1] x [ty0, ty1] can be inside all three edges: each
// edge function is affine, so its largest value over the tile's centres is at a corner.
inline bool touches_tile(const ScanTri& t, int tx0, int ty0, int tx1, int ty1) {
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const int64_t dx = int64_t(t.x[b]) - t.x[a], dy = int64_t(t.y[b]) - t.y[a];
        // E grows with y when dx > 0 and with x when dy < 0.
        const int64_t px = int64_t(dy < 0 ? tx1 : tx0) * kSubpixel + kSubpixel / 2;
        const int64_t py = int64_t(dx > 0 ? ty1 : ty0) * kSubpixel + kSubpixel / 2;
        if (edge_function(t.x[a], t.y[a], t.x[b], t.y[b], px, py) - int64_t((t.bias >> i) & 1u) < 0)
            return false;
    }
    return true;
}

// One chunk of input triangles after set-up: its tiles' entries (see ChunkBins) and the pieces of
// its clipped triangles, which do not fit the one-slot-per-input-triangle arrays.
// Cache-line aligned: chunks are set up by different threads, and neighbours sharing a line (a
// vector's size, a counter) would bounce it between cores on every triangle.
struct alignas(64) ChunkOut {
    std::vector<uint32_t> start, entries;
    std::vector<uint64_t> pairs; // (tile << 32) | entry, in submission order
    std::vector<ScanTri> overflow;
    std::vector<NormalPlane> overflow_normals;
    TriangleCounts counts;
    size_t emitted = 0;          // set-up triangles in the per-input-triangle slots
    size_t bad_index = SIZE_MAX; // first position in mesh.indices that is out of range
};

// An array of trivially copyable records that keeps its memory from frame to frame and never
// initializes it (only binned slots are ever written and read).
template <class T> struct Slots {
    std::unique_ptr<T[]> data;
    size_t capacity = 0;
    T* reserve(size_t n) {
        if (n > capacity) {
            data.reset(new T[n]);
            capacity = n;
        }
        return data.get();
    }
};

struct VertexData {
    std::vector<glm::dvec4> clip;
    std::vector<glm::vec3> eye_pos, eye_nrm; // eye_pos only for meshes without normals
    std::vector<VertexOut> out;
};

// One frame's state before scan conversion (not the pipeline's ssao::Frame). Kept in a small pool
// between calls (see FrameLease): a frame's ~10 MB of set-up records freshly allocated would be
// freshly mapped by the kernel, and those page faults cost as much as the set-up itself.
struct RasterFrame {
    Setup s;
    uint32_t ntri = 0;
    Slots<ScanTri> tri_slots;        // by input triangle
    Slots<NormalPlane> normal_slots; // by input triangle
    ScanTri* tris = nullptr;
    NormalPlane* normals = nullptr;
    std::vector<ChunkOut> chunks; // only the first nchunks are in use
    int nchunks = 0;
    std::vector<ChunkBins> bins;               // one per chunk in use
    std::vector<NormalPlane> overflow_normals; // by record - ntri
    VertexData vd;
};

struct FramePool {
    std::mutex lock;
    std::vector<std::unique_ptr<RasterFrame>> free;
};

FramePool& frame_pool() {
    static auto* pool = new FramePool(); // never destroyed: may be used until exit
    return *pool;
}

// A frame's scratch memory from the pool (concurrent calls each get their own), returned on
// destruction. At most kPooledFrames are kept.
constexpr size_t kPooledFrames = 4;
struct FrameLease {
    std::unique_ptr<RasterFrame> f;
    FrameLease() {
        FramePool& p = frame_pool();
        std::lock_guard<std::mutex> guard(p.lock);
        if (!p.free.empty()) {
            f = std::move(p.free.back());
            p.free.pop_back();
        }
        if (!f) f = std::make_unique<RasterFrame>();
    }
    ~FrameLease() {
        FramePool& p = frame_pool();
        std::lock_guard<std::mutex> guard(p.lock);
        if (p.free.size() < kPooledFrames) p.free.push_back(std::move(f));
    }
    FrameLease(const FrameLease&) = delete;
    FrameLease& operator=(const FrameLease&) = delete;
    RasterFrame& operator*() { return *f; }
};

// Sets up triangles [begin, end) and bins them to tiles.
void setup_chunk(const Setup& s, const Mesh& mesh, const VertexData& vd, size_t begin, size_t end,
                 RasterFrame& f, ChunkOut& out) {
    const bool flat = vd.eye_nrm.empty();
    const size_t nv = mesh.positions.size();
    const uint32_t ntri = f.ntri;
    out.start.assign(size_t(s.ntiles) + 2, 0); // counts at [tile + 2], then offsets at [tile + 1]
    out.overflow.clear();
    out.overflow_normals.clear();
    out.bad_index = SIZE_MAX;
    TriangleCounts counts; // kept here during the loop, stored at the end
    size_t emitted = 0;
    std::vector<uint64_t>& pairs = out.pairs;
    pairs.clear();
    pairs.reserve((end - begin) + (end - begin) / 2);
    auto bin = [&](const ScanTri& t, uint32_t entry) {
        const int tx_lo = t.bx0 / kTileColumns, tx_hi = t.bx1 / kTileColumns;
        const int ty_lo = t.by0 / kTileRows, ty_hi = t.by1 / kTileRows;
        const bool single = tx_lo == tx_hi && ty_lo == ty_hi;
        // A triangle is binned to the tiles its bounding box overlaps, except those its edges
        // exclude: a long diagonal sliver would otherwise walk every row of every tile under it.
        for (int ty = ty_lo; ty <= ty_hi; ++ty)
            for (int tx = tx_lo; tx <= tx_hi; ++tx)
                if (single || touches_tile(t, tx * kTileColumns, ty * kTileRows,
                                           std::min(s.width, (tx + 1) * kTileColumns) - 1,
                                           std::min(s.height, (ty + 1) * kTileRows) - 1)) {
                    const uint32_t tile = uint32_t(ty * s.tiles_x + tx);
                    ++out.start[tile + 2];
                    pairs.push_back((uint64_t(tile) << 32) | entry);
                }
    };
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
                if (assemble(s, pv, nrm, uint32_t(tri), t, np, counts)) {
                    bin(t, ntri + uint32_t(out.overflow.size()));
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
            bin(f.tris[tri], uint32_t(tri));
            ++emitted;
        }
    }
    out.counts = counts;
    out.emitted = emitted;
    // Counting sort by tile, stable: entries of a tile stay in submission order.
    std::vector<uint32_t>& st = out.start;
    for (int t = 0; t < s.ntiles; ++t) st[t + 2] += st[t + 1];
    out.entries.resize(pairs.size());
    for (uint64_t p : pairs) out.entries[st[(p >> 32) + 1]++] = uint32_t(p);
    st.pop_back(); // now st[tile] .. st[tile + 1]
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

// What the tasks of one frame share (see rasterize): the inputs and the chunking.
struct FrameInputs {
    const Mesh* mesh = nullptr;
    glm::mat3 normal_matrix{1.0f};
    glm::dmat4 view_d{1.0}, projection_d{1.0};
    size_t nv = 0, ntri = 0;
    int vertex_chunks = 0, triangle_chunks = 0;
    bool flat = false;
};

// Checks the parameters (throws before anything is written) and sizes the frame's arrays.
void prepare_frame(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                   const RasterParams& params, RasterStats& st, RasterFrame& f, FrameInputs& in) {
    check_inputs(mesh, params);
    const int W = params.width, H = params.height;
    if (size_t(W) * size_t(H) > (size_t(1) << 28)) {
        // A bad index is reported first (the set-up pass checks them where the size is valid).
        for (size_t i = 0; i < mesh.indices.size(); ++i)
            if (mesh.indices[i] >= mesh.positions.size()) throw_bad_index(mesh, i);
        throw Error("rasterize: viewport " + std::to_string(W) + "x" + std::to_string(H) +
                    " exceeds 2^28 pixels");
    }
    const size_t ntri = mesh.triangle_count();
    if (ntri >= size_t(kNoRecord)) throw Error("rasterize: more than 2^32 - 2 triangles");
    st.triangles_in = ntri;

    Setup& s = f.s;
    s.width = W;
    s.height = H;
    s.half_w = 0.5 * W;
    s.half_h = 0.5 * H;
    s.guard_x = 1.0 + 2.0 * kGuardPixels / W;
    s.guard_y = 1.0 + 2.0 * kGuardPixels / H;
    s.cull_backfaces = params.cull_backfaces;
    s.tiles_x = (W + kTileColumns - 1) / kTileColumns;
    s.ntiles = s.tiles_x * ((H + kTileRows - 1) / kTileRows);

    in.mesh = &mesh;
    in.nv = mesh.positions.size();
    in.ntri = ntri;
    in.flat = mesh.normals.empty();
    in.normal_matrix = glm::mat3(view); // lookAt is a rotation + translation
    in.view_d = glm::dmat4(view);
    in.projection_d = glm::dmat4(projection);
    in.vertex_chunks = int((in.nv + kVertexChunk - 1) / kVertexChunk);
    in.triangle_chunks = int((ntri + kTriangleChunk - 1) / kTriangleChunk);
    VertexData& vd = f.vd;
    vd.clip.resize(in.nv);
    vd.out.resize(in.nv);
    vd.eye_pos.resize(in.flat ? in.nv : 0);
    vd.eye_nrm.resize(in.flat ? 0 : in.nv);
    // A triangle that needs no clipping fills the slot of its input index, so chunks need no
    // concatenation.
    f.ntri = uint32_t(ntri);
    f.tris = f.tri_slots.reserve(std::max<size_t>(ntri, 1));
    f.normals = f.normal_slots.reserve(std::max<size_t>(ntri, 1));
    f.nchunks = in.triangle_chunks;
    if (f.chunks.size() < size_t(f.nchunks)) f.chunks.resize(size_t(f.nchunks));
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

// Triangle set-up and binning, chunk c (needs every vertex chunk).
void triangle_chunk(const FrameInputs& in, RasterFrame& f, int c) {
    const size_t tb = size_t(c) * kTriangleChunk;
    setup_chunk(f.s, *in.mesh, f.vd, tb, std::min(in.ntri, tb + kTriangleChunk), f, f.chunks[c]);
}

// After every triangle chunk: errors found by the chunks (throws), the pieces of clipped
// triangles, the statistics.
void merge_chunks(const FrameInputs& in, RasterFrame& f, RasterStats& st) {
    const int nchunks = f.nchunks;
    size_t overflow = 0;
    for (int c = 0; c < nchunks; ++c) {
        if (f.chunks[c].bad_index != SIZE_MAX) throw_bad_index(*in.mesh, f.chunks[c].bad_index);
        overflow += f.chunks[c].overflow.size();
    }
    if (in.ntri + overflow >= size_t(kNoRecord))
        throw Error("rasterize: more than 2^32 - 1 triangles after clipping");
    f.bins.resize(size_t(nchunks));
    f.overflow_normals.clear();
    f.overflow_normals.reserve(overflow);
    for (int c = 0; c < nchunks; ++c) {
        ChunkOut& co = f.chunks[c];
        f.bins[c] = {co.start.data(), co.entries.data(), co.overflow.data(),
                     uint32_t(f.overflow_normals.size())};
        f.overflow_normals.insert(f.overflow_normals.end(), co.overflow_normals.begin(),
                                  co.overflow_normals.end());
        st.triangles_dropped += co.counts.dropped;
        st.triangles_culled += co.counts.culled;
        st.triangles_clipped += co.counts.clipped;
        st.triangles_rasterized += co.emitted + co.overflow.size();
    }
}

using BandKernel = void (*)(const BandJob&);

// The widest kernel this CPU (and OS) supports, or the one SSAO_RASTER_ISA names (sse4.1, avx2,
// avx512) if the CPU has it: all give the same bits, so the choice is only a matter of speed.
BandKernel pick_kernel(const char** name) {
    static const int best = [] {
        __builtin_cpu_init();
        if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
            __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq"))
            return 2;
        return __builtin_cpu_supports("avx2") ? 1 : 0;
    }();
    int level = best;
    if (const char* isa = std::getenv("SSAO_RASTER_ISA")) {
        const std::string name(isa);
        level = name == "sse4.1" ? 0 : name == "avx2" ? 1 : name == "avx512" ? 2 : best;
        level = std::min(level, best);
    }
    static constexpr BandKernel kernels[3] = {band_sse41, band_avx2, band_avx512};
    static constexpr const char* names[3] = {"sse4.1", "avx2", "avx512"};
    if (name) *name = names[level];
    return kernels[level];
}

BandJob band_job(const RasterFrame& f, int tile) {
    BandJob j;
    j.width = f.s.width;
    j.height = f.s.height;
    j.tile = tile;
    j.tx0 = (tile % f.s.tiles_x) * kTileColumns;
    j.ty0 = (tile / f.s.tiles_x) * kTileRows;
    j.tx1 = std::min(f.s.width, j.tx0 + kTileColumns) - 1;
    j.ty1 = std::min(f.s.height, j.ty0 + kTileRows) - 1;
    j.chunks = f.bins.data();
    j.nchunks = int(f.bins.size());
    j.tris = f.tris;
    j.ntri = f.ntri;
    j.normals = f.normals;
    j.overflow_normals = f.overflow_normals.data();
    j.stride = 0;
    j.depth = nullptr;
    j.prim = nullptr;
    j.nx = j.ny = j.nz = nullptr;
    return j;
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
    FrameLease lease;
    RasterFrame& f = *lease;
    FrameInputs in;
    prepare_frame(mesh, view, projection, params, st, f, in);
    const int W = params.width, H = params.height, threads = std::max(1, params.threads);
    const BandKernel kernel = pick_kernel(&st.kernel);

    // One parallel region per frame: a list of tasks (vertex chunks, triangle chunks, one merge,
    // tiles) claimed in order from one counter, each waiting only for what it reads. A thread that
    // joins late (waking a pool thread can take milliseconds on a loaded machine) simply claims
    // later tasks; no thread waits for one that has not started, since every task of an earlier
    // stage was claimed by a running thread. Outputs depend only on the task, never on who ran it.
    const int nv = in.vertex_chunks, nt = in.triangle_chunks, ntiles = f.s.ntiles;
    const int merge_task = nv + nt, total = merge_task + 1 + ntiles;
    std::atomic<int> next{0}, vertices_done{0}, triangles_done{0}, merged{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_lock;
    double t1 = t0;
    auto wait_for = [&](const std::atomic<int>& count, int target) {
        for (int spin = 0; count.load(std::memory_order_acquire) < target; ++spin) {
            if (failed.load(std::memory_order_relaxed)) return false;
            if (spin < 2048)
                _mm_pause();
            else
                std::this_thread::yield();
        }
        return true;
    };
    auto worker = [&] {
        for (;;) {
            const int k = next.fetch_add(1, std::memory_order_relaxed);
            if (k >= total || failed.load(std::memory_order_relaxed)) return;
            try {
                if (k < nv) {
                    vertex_chunk(in, f, k);
                    vertices_done.fetch_add(1, std::memory_order_release);
                } else if (k < merge_task) {
                    if (!wait_for(vertices_done, nv)) return;
                    triangle_chunk(in, f, k - nv);
                    triangles_done.fetch_add(1, std::memory_order_release);
                } else if (k == merge_task) {
                    if (!wait_for(triangles_done, nt)) return;
                    merge_chunks(in, f, st);
                    for (FloatPlane* p : {&g.depth, &g.nx, &g.ny, &g.nz}) p->resize(W, H);
                    g.prim_id.resize(W, H);
                    t1 = now_ms();
                    merged.store(1, std::memory_order_release);
                } else {
                    if (!wait_for(merged, 1)) return;
                    BandJob j = band_job(f, k - merge_task - 1);
                    j.stride = g.depth.stride();
                    j.depth = g.depth.data();
                    j.prim = g.prim_id.data();
                    j.nx = g.nx.data();
                    j.ny = g.ny.data();
                    j.nz = g.nz.data();
                    kernel(j);
                }
            } catch (...) {
                std::lock_guard<std::mutex> guard(error_lock);
                if (!error) error = std::current_exception();
                failed.store(true);
                return;
            }
        }
    };
    if (threads == 1)
        worker();
    else
        parallel_chunks(threads, threads, 1, [&](int, int) { worker(); });
    if (error) std::rethrow_exception(error);
    st.setup_ms = t1 - t0;
    st.raster_ms = now_ms() - t1; // scan conversion and the resolve, fused per tile
    if (stats) *stats = st;
}

Plane<uint32_t> count_coverage(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                               const RasterParams& params, RasterStats* stats) {
    RasterStats st;
    FrameLease lease;
    RasterFrame& f = *lease;
    FrameInputs in;
    prepare_frame(mesh, view, projection, params, st, f, in);
    const int threads = std::max(1, params.threads);
    parallel_chunks(threads, in.vertex_chunks, 1, [&](int b, int e) {
        for (int c = b; c < e; ++c) vertex_chunk(in, f, c);
    });
    parallel_chunks(threads, in.triangle_chunks, 1, [&](int b, int e) {
        for (int c = b; c < e; ++c) triangle_chunk(in, f, c);
    });
    merge_chunks(in, f, st);
    Plane<uint32_t> count(params.width, params.height, 0u);
    parallel_chunks(threads, f.s.ntiles, 1, [&](int begin, int end) {
        for (int tile = begin; tile < end; ++tile)
            count_band_sse41(band_job(f, tile), count.data(), count.stride());
    });
    if (stats) *stats = st;
    return count;
}

} // namespace ssao
