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
#include <string>

#include <glm/glm.hpp>

#include "ssao/raster/parallel.h"

namespace ssao {

namespace {

constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixel = int64_t(1) << kSubpixelBits;
constexpr int kTileSize = 64;
constexpr double kGuardPixels = 16384.0;
constexpr int kMaxViewport = 65536;
constexpr int kTriangleChunk = 2048;
constexpr uint32_t kNoRecord = 0xffffffffu;

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

struct ClipVertex {
    glm::vec4 clip;
    glm::vec3 normal; // eye space
};

// A triangle ready for scan conversion: snapped, counter-clockwise, with the per-vertex terms
// that depth and perspective-correct normal interpolation need.
struct RasterTriangle {
    int64_t x[3], y[3]; // window position in 1/256 pixel
    int64_t bias[3];    // 0 for top-left edges (inclusive), 1 otherwise: the fill rule
    int bx0, by0, bx1, by1; // pixel bounding box, inclusive, clamped to the viewport
    double inv_area2;       // 1 / (twice the signed area), in 1/256-pixel units squared
    double z[3];            // window depth
    glm::vec3 n_over_w[3];  // eye normal / clip w: linear in screen space
    uint32_t prim;
};

// Edge function of edge a->b at fixed-point point (px, py): twice the signed area of (a, b, p),
// positive when p lies to the left of a->b (inside a counter-clockwise triangle).
inline int64_t edge_function(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px,
                             int64_t py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Top-left rule with y up (GL window coordinates, row 0 at the bottom) for a counter-clockwise
// triangle: a left edge runs downward, a top edge is horizontal and runs right to left.
inline bool is_top_left(int64_t dx, int64_t dy) { return dy < 0 || (dy == 0 && dx < 0); }

// Sutherland-Hodgman against one plane, distance d(v) >= 0 inside. The intersection is always
// computed from the inside vertex towards the outside one, so two triangles sharing an edge get
// bit-identical new vertices whatever their winding.
template <class Dist>
int clip_polygon(const ClipVertex* in, int count, ClipVertex* out, Dist dist) {
    int n = 0;
    for (int i = 0; i < count; ++i) {
        const ClipVertex& a = in[i];
        const ClipVertex& b = in[(i + 1) % count];
        const float da = dist(a.clip), db = dist(b.clip);
        if (da >= 0) out[n++] = a;
        if ((da >= 0) != (db >= 0)) {
            const ClipVertex& inside = da >= 0 ? a : b;
            const ClipVertex& outside = da >= 0 ? b : a;
            const float di = da >= 0 ? da : db, dout = da >= 0 ? db : da;
            const float t = di / (di - dout);
            ClipVertex v;
            v.clip = inside.clip + t * (outside.clip - inside.clip);
            v.normal = inside.normal + t * (outside.normal - inside.normal);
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
                   TriangleCounts& counts) {
    RasterTriangle t;
    double wz[3], inv_w[3];
    for (int i = 0; i < 3; ++i) {
        const double w = v[i].clip.w;
        if (!(w > 0.0)) {
            ++counts.dropped;
            return;
        }
        inv_w[i] = 1.0 / w;
        const double xw = double(v[i].clip.x) * inv_w[i] * s.half_w + s.half_w;
        const double yw = double(v[i].clip.y) * inv_w[i] * s.half_h + s.half_h;
        wz[i] = double(v[i].clip.z) * inv_w[i] * 0.5 + 0.5;
        t.x[i] = int64_t(std::floor(xw * double(kSubpixel) + 0.5));
        t.y[i] = int64_t(std::floor(yw * double(kSubpixel) + 0.5));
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
    int order[3] = {0, 1, 2};
    if (area2 < 0) { // make it counter-clockwise; a back face keeps its own normals
        std::swap(order[1], order[2]);
        std::swap(t.x[1], t.x[2]);
        std::swap(t.y[1], t.y[2]);
        area2 = -area2;
    }
    for (int i = 0; i < 3; ++i) {
        const int k = order[i];
        t.z[i] = wz[k];
        const glm::vec3 n = flat ? face_normal : v[k].normal;
        t.n_over_w[i] = n * float(inv_w[k]);
    }
    // Edge i is opposite vertex i: from vertex i+1 to vertex i+2.
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        t.bias[i] = is_top_left(t.x[b] - t.x[a], t.y[b] - t.y[a]) ? 0 : 1;
    }
    t.inv_area2 = 1.0 / double(area2);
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
    t.prim = prim;
    out.push_back(t);
}

bool finite4(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// Transforms, culls, clips and snaps triangles [begin, end).
void setup_triangles(const Setup& s, const Mesh& mesh, const std::vector<glm::vec4>& clip,
                     const std::vector<glm::vec3>& eye_pos, const std::vector<glm::vec3>& eye_nrm,
                     size_t begin, size_t end, std::vector<RasterTriangle>& out,
                     TriangleCounts& counts) {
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
        auto all_outside = [&](auto d) { return d(v[0].clip) < 0 && d(v[1].clip) < 0 && d(v[2].clip) < 0; };
        if (all_outside([](const glm::vec4& c) { return c.w - c.x; }) ||
            all_outside([](const glm::vec4& c) { return c.w + c.x; }) ||
            all_outside([](const glm::vec4& c) { return c.w - c.y; }) ||
            all_outside([](const glm::vec4& c) { return c.w + c.y; }) ||
            all_outside([](const glm::vec4& c) { return c.w - c.z; }) ||
            all_outside([](const glm::vec4& c) { return c.w + c.z; })) {
            ++counts.culled;
            continue;
        }
        const float gx = float(s.guard_x), gy = float(s.guard_y);
        auto near_d = [](const glm::vec4& c) { return c.z + c.w; };
        auto gx_hi = [gx](const glm::vec4& c) { return gx * c.w - c.x; };
        auto gx_lo = [gx](const glm::vec4& c) { return gx * c.w + c.x; };
        auto gy_hi = [gy](const glm::vec4& c) { return gy * c.w - c.y; };
        auto gy_lo = [gy](const glm::vec4& c) { return gy * c.w + c.y; };
        bool needs_clip = false;
        for (int i = 0; i < 3; ++i) {
            const glm::vec4& c = v[i].clip;
            needs_clip = needs_clip || near_d(c) < 0 || gx_hi(c) < 0 || gx_lo(c) < 0 ||
                         gy_hi(c) < 0 || gy_lo(c) < 0;
        }
        if (!needs_clip) {
            emit_triangle(s, v, uint32_t(tri), flat, face_normal, out, counts);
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
            emit_triangle(s, fan, uint32_t(tri), flat, face_normal, out, counts);
        }
    }
}

// Scan-converts one triangle inside one tile, calling fragment(x, y, z) for each covered pixel.
template <class Fragment>
void raster_in_tile(const RasterTriangle& t, int tx0, int ty0, int tx1, int ty1, Fragment&& fragment) {
    const int x0 = std::max(t.bx0, tx0), x1 = std::min(t.bx1, tx1);
    const int y0 = std::max(t.by0, ty0), y1 = std::min(t.by1, ty1);
    if (x0 > x1 || y0 > y1) return;
    const int64_t px0 = int64_t(x0) * kSubpixel + kSubpixel / 2;
    const int64_t py0 = int64_t(y0) * kSubpixel + kSubpixel / 2;
    int64_t row_e[3], step_x[3], step_y[3];
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        // Exact integers; the bias turns "> 0 or (== 0 and top-left)" into ">= 0".
        row_e[i] = edge_function(t.x[a], t.y[a], t.x[b], t.y[b], px0, py0) - t.bias[i];
        step_x[i] = -(t.y[b] - t.y[a]) * kSubpixel;
        step_y[i] = (t.x[b] - t.x[a]) * kSubpixel;
    }
    const double dz1 = t.z[1] - t.z[0], dz2 = t.z[2] - t.z[0];
    for (int y = y0; y <= y1; ++y) {
        int64_t e0 = row_e[0], e1 = row_e[1], e2 = row_e[2];
        for (int x = x0; x <= x1; ++x) {
            if ((e0 | e1 | e2) >= 0) {
                // Barycentrics from the unbiased edge values: z is affine in window space.
                const double l1 = double(e1 + t.bias[1]) * t.inv_area2;
                const double l2 = double(e2 + t.bias[2]) * t.inv_area2;
                // Clamped to [0, 1] as GL does after clipping (rounding can leave -0.0 or -1e-17).
                fragment(x, y, float(std::max(0.0, t.z[0] + l1 * dz1 + l2 * dz2)));
            }
            e0 += step_x[0];
            e1 += step_x[1];
            e2 += step_x[2];
        }
        for (int i = 0; i < 3; ++i) row_e[i] += step_y[i];
    }
}

// Perspective-correct normal of record `t` at pixel (x, y): normalize(sum l_i n_i / w_i); the
// common factor 1 / sum(l_i / w_i) cancels in the normalization.
glm::vec3 resolve_normal(const RasterTriangle& t, int x, int y) {
    const int64_t px = int64_t(x) * kSubpixel + kSubpixel / 2;
    const int64_t py = int64_t(y) * kSubpixel + kSubpixel / 2;
    const int64_t e1 = edge_function(t.x[2], t.y[2], t.x[0], t.y[0], px, py);
    const int64_t e2 = edge_function(t.x[0], t.y[0], t.x[1], t.y[1], px, py);
    const float l1 = float(double(e1) * t.inv_area2);
    const float l2 = float(double(e2) * t.inv_area2);
    const float l0 = 1.0f - l1 - l2;
    const glm::vec3 n = t.n_over_w[0] * l0 + t.n_over_w[1] * l1 + t.n_over_w[2] * l2;
    const float len2 = glm::dot(n, n);
    if (!(len2 > 0.0f) || !std::isfinite(len2)) {
        // Opposite normals cancelling: fall back to the vertex with the largest weight.
        const glm::vec3& m = l0 >= l1 && l0 >= l2 ? t.n_over_w[0] : l1 >= l2 ? t.n_over_w[1] : t.n_over_w[2];
        const float m2 = glm::dot(m, m);
        return m2 > 0.0f ? m * (1.0f / std::sqrt(m2)) : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    return n * (1.0f / std::sqrt(len2));
}


// Vertex stage, triangle set-up and binning: everything before scan conversion.
struct Binned {
    std::vector<RasterTriangle> tris;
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
    std::vector<glm::vec4> clip(nv);
    std::vector<glm::vec3> eye_pos(nv), eye_nrm(mesh.normals.empty() ? 0 : nv);
    const glm::mat3 normal_matrix = glm::mat3(view); // lookAt is a rotation + translation
    parallel_chunks(threads, int(nv), 8192, [&](int b, int e) {
        for (int i = b; i < e; ++i) {
            const glm::vec4 eye = view * glm::vec4(mesh.positions[i], 1.0f);
            eye_pos[i] = glm::vec3(eye);
            clip[i] = projection * eye;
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
    std::vector<TriangleCounts> chunk_counts(nchunks);
    parallel_chunks(threads, nchunks, 1, [&](int b, int e) {
        for (int c = b; c < e; ++c) {
            const size_t tb = size_t(c) * kTriangleChunk;
            const size_t te = std::min(ntri, tb + kTriangleChunk);
            chunk_out[c].reserve(te - tb);
            setup_triangles(s, mesh, clip, eye_pos, eye_nrm, tb, te, chunk_out[c],
                            chunk_counts[c]);
        }
    });
    Binned out;
    std::vector<RasterTriangle>& tris = out.tris;
    {
        size_t total = 0;
        for (auto& c : chunk_out) total += c.size();
        tris.reserve(total);
        for (int c = 0; c < nchunks; ++c) {
            tris.insert(tris.end(), chunk_out[c].begin(), chunk_out[c].end());
            st.triangles_dropped += chunk_counts[c].dropped;
            st.triangles_culled += chunk_counts[c].culled;
            st.triangles_clipped += chunk_counts[c].clipped;
        }
        chunk_out.clear();
    }
    st.triangles_rasterized = tris.size();
    if (tris.size() >= kNoRecord) throw Error("rasterize: more than 2^32 - 1 triangles after clipping");

    // Binning: a counting sort of (tile, triangle) pairs, triangles in submission order per tile.
    const int tiles_x = (W + kTileSize - 1) / kTileSize, tiles_y = (H + kTileSize - 1) / kTileSize;
    const int ntiles = tiles_x * tiles_y;
    out.tiles_x = tiles_x;
    out.ntiles = ntiles;
    std::vector<uint32_t>& tile_start = out.tile_start;
    tile_start.assign(size_t(ntiles) + 1, 0);
    for (const RasterTriangle& t : tris)
        for (int ty = t.by0 / kTileSize; ty <= t.by1 / kTileSize; ++ty)
            for (int tx = t.bx0 / kTileSize; tx <= t.bx1 / kTileSize; ++tx)
                ++tile_start[size_t(ty) * tiles_x + tx + 1];
    for (int i = 0; i < ntiles; ++i) tile_start[i + 1] += tile_start[i];
    std::vector<uint32_t>& bins = out.bins;
    bins.resize(tile_start[ntiles]);
    {
        std::vector<uint32_t> cursor(tile_start.begin(), tile_start.end() - 1);
        for (uint32_t r = 0; r < tris.size(); ++r) {
            const RasterTriangle& t = tris[r];
            for (int ty = t.by0 / kTileSize; ty <= t.by1 / kTileSize; ++ty)
                for (int tx = t.bx0 / kTileSize; tx <= t.bx1 / kTileSize; ++tx)
                    bins[cursor[size_t(ty) * tiles_x + tx]++] = r;
        }
    }
    return out;
}

// Each tile is one task; its triangles are visited in submission order.
template <class PerTriangle>
void for_each_tile(int threads, int W, int H, const Binned& b, PerTriangle&& per_triangle) {
    parallel_chunks(threads, b.ntiles, 1, [&](int begin, int end) {
        for (int tile = begin; tile < end; ++tile) {
            const int tx0 = (tile % b.tiles_x) * kTileSize, ty0 = (tile / b.tiles_x) * kTileSize;
            const int tx1 = std::min(W, tx0 + kTileSize) - 1, ty1 = std::min(H, ty0 + kTileSize) - 1;
            for (uint32_t k = b.tile_start[tile]; k < b.tile_start[tile + 1]; ++k)
                per_triangle(b.tris[b.bins[k]], b.bins[k], tx0, ty0, tx1, ty1);
        }
    });
}

} // namespace

GBuffer rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                  const RasterParams& params, RasterStats* stats) {
    RasterStats st;
    const double t0 = now_ms();
    const Binned binned = setup_and_bin(mesh, view, projection, params, st);
    const std::vector<RasterTriangle>& tris = binned.tris;
    const int W = params.width, H = params.height, threads = std::max(1, params.threads);
    const double t1 = now_ms();
    st.setup_ms = t1 - t0;

    GBuffer g;
    g.depth = FloatPlane(W, H, 1.0f);
    Plane<uint32_t> records(W, H, kNoRecord);
    for_each_tile(threads, W, H, binned,
                  [&](const RasterTriangle& t, uint32_t record, int tx0, int ty0, int tx1, int ty1) {
                      raster_in_tile(t, tx0, ty0, tx1, ty1, [&](int x, int y, float z) {
                          float& d = g.depth.at(x, y);
                          if (z < d) { // depth test LESS: the first of equal depths wins
                              d = z;
                              records.at(x, y) = record;
                          }
                      });
                  });
    const double t2 = now_ms();
    st.raster_ms = t2 - t1;

    // Resolve: normals once per visible pixel (a visibility buffer, so overdraw costs no normals).
    g.nx = FloatPlane(W, H, 0.0f);
    g.ny = FloatPlane(W, H, 0.0f);
    g.nz = FloatPlane(W, H, 0.0f);
    g.prim_id = Plane<uint32_t>(W, H, kNoPrimitive);
    parallel_chunks(threads, H, 16, [&](int b, int e) {
        for (int y = b; y < e; ++y) {
            const uint32_t* rrow = records.row(y);
            float *nx = g.nx.row(y), *ny = g.ny.row(y), *nz = g.nz.row(y);
            uint32_t* prow = g.prim_id.row(y);
            for (int x = 0; x < W; ++x) {
                if (rrow[x] == kNoRecord) continue;
                const RasterTriangle& t = tris[rrow[x]];
                const glm::vec3 n = resolve_normal(t, x, y);
                nx[x] = n.x;
                ny[x] = n.y;
                nz[x] = n.z;
                prow[x] = t.prim;
            }
        }
    });
    st.resolve_ms = now_ms() - t2;
    if (stats) *stats = st;
    return g;
}

Plane<uint32_t> count_coverage(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                               const RasterParams& params, RasterStats* stats) {
    RasterStats st;
    const Binned binned = setup_and_bin(mesh, view, projection, params, st);
    Plane<uint32_t> count(params.width, params.height, 0u);
    for_each_tile(std::max(1, params.threads), params.width, params.height, binned,
                  [&](const RasterTriangle& t, uint32_t, int tx0, int ty0, int tx1, int ty1) {
                      raster_in_tile(t, tx0, ty0, tx1, ty1,
                                     [&](int x, int y, float z) { count.at(x, y) += z < 1.0f; });
                  });
    if (stats) *stats = st;
    return count;
}

} // namespace ssao
