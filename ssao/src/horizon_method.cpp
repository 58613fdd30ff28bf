// The horizon method's set-up: each pixel's surface as a screen-space plane of inverse eye distance
// (the plane fetch of the steps, the centre's normal), then tiles of raw AO in parallel.
#include <algorithm>
#include <cmath>
#include <vector>

#include "methods.h"
#include "ssao/core/parallel.h"
#include "ssao/core/tiles.h"
#include "surface.h"

namespace ssao::detail {

namespace {
constexpr int kRowGrain = 4;
// Pixels go out in 256 x 32 tiles in Morton order, as the seed method's (seed_method.cpp): a
// pixel's slices reach its radius in every direction, and consecutive tiles of the curve share
// most of those texels. (scaling_bench, sponza, 3 x 16 at full resolution, pairs of frames
// alternating with row order on an AMD EPYC VM: 0.54x the time at 1920x1080, 0.50x at 3840x2160;
// with coarse fetches from 16 px 0.95x and 0.73x.)
constexpr int kTileWidth = 256, kTileHeight = 32;
static_assert(kTileWidth % kSeedColumnBlock == 0, "tiles must not split a SIMD block");
} // namespace

// Rows of level l of the surface pyramid: level 0 padded to a multiple of 2^kMaxLod rows, so that
// level l starts at row 2 H' - 2 H' / 2^l (a float lane computes it without a table).
int padded_rows(int H) {
    const int block = 1 << HorizonJob::kMaxLod;
    return (H + block - 1) / block * block;
}

// A texel of 2x2 children at rows child_row0.. of `src` (child_w x child_h texels): the plane of
// its nearest child (largest rd, the first in row order on a tie; background children never),
// moved to the texel's centre, half_child child pixels from each child's. Its slopes are per child
// pixel times slope_scale. A planar surface thus gives the same plane at every level; at a depth
// edge the nearer surface extends over the texel, which keeps thin occluders from vanishing.
inline void nearest_child_texel(const FloatPlane& src, int child_row0, int child_w, int child_h,
                                int x, int y, float half_child, float slope_scale, float* t) {
    t[0] = t[1] = t[2] = t[3] = 0.0f;
    const float* best = nullptr;
    float dx = 0.0f, dy = 0.0f;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const int cx = 2 * x + i, cy = 2 * y + j;
            if (cx >= child_w || cy >= child_h) continue;
            const float* c = src.row(child_row0 + cy) + 4 * size_t(cx);
            if (c[0] > 0.0f && (!best || c[0] > best[0])) {
                best = c;
                dx = i == 0 ? half_child : -half_child;
                dy = j == 0 ? half_child : -half_child;
            }
        }
    if (!best) return;
    const float rd = (best[0] + best[1] * dx) + best[2] * dy;
    if (!(rd > 0.0f)) return; // the plane leaves the view before the centre
    t[0] = rd;
    t[1] = best[1] * slope_scale;
    t[2] = best[2] * slope_scale;
}

// Grid pixel (x, y) of the 2x2 blocks from the image's rd: nearest_child_texel of the image's
// texels (rd, for_each_slope_row's slopes) with half_child 1/2 and slope_scale 2, computed from rd
// directly, with the slopes of the nearest pixel only (the same expressions, so the same bits,
// without a full-resolution texel plane).
inline void nearest_pixel_texel(const FloatPlane& rd, int x, int y, float* t) {
    const int W = rd.width(), H = rd.height();
    t[0] = t[1] = t[2] = t[3] = 0.0f;
    int bx = -1, by = -1;
    float best = 0.0f, dx = 0.0f, dy = 0.0f;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const int cx = 2 * x + i, cy = 2 * y + j;
            if (cx >= W || cy >= H) continue;
            const float c = rd.row(cy)[cx];
            if (c > 0.0f && (bx < 0 || c > best)) {
                best = c;
                bx = cx, by = cy;
                dx = i == 0 ? 0.5f : -0.5f;
                dy = j == 0 ? 0.5f : -0.5f;
            }
        }
    if (bx < 0) return;
    const float* r = rd.row(by);
    const float left = bx > 0 ? r[bx - 1] : 0.0f, right = bx + 1 < W ? r[bx + 1] : 0.0f;
    const float below = by > 0 ? rd.row(by - 1)[bx] : 0.0f;
    const float above = by + 1 < H ? rd.row(by + 1)[bx] : 0.0f;
    const float slope_x = slope_between(left, best, right);
    const float slope_y = slope_between(below, best, above);
    const float centre = (best + slope_x * dx) + slope_y * dy;
    if (!(centre > 0.0f)) return; // the plane leaves the view before the centre
    t[0] = centre;
    t[1] = slope_x * 2.0f;
    t[2] = slope_y * 2.0f;
}

// Level l (texels of 2^l x 2^l grid pixels) from level l - 1. Slopes stay per grid pixel, and
// the parent centre minus a child centre is 2^(l-1) (1/2 - i) for child column (row) i.
void build_level(FloatPlane& surface, int W, int H, int level, int threads) {
    const int Hp = padded_rows(H);
    const int child_base = 2 * Hp - ((2 * Hp) >> (level - 1));
    const int base = 2 * Hp - ((2 * Hp) >> level);
    const int child_w = (W + (1 << (level - 1)) - 1) >> (level - 1);
    const int child_h = (H + (1 << (level - 1)) - 1) >> (level - 1);
    const int w = (W + (1 << level) - 1) >> level, h = Hp >> level;
    const float half_child = float(1 << (level - 1)) * 0.5f;
    parallel_chunks(threads, h, kRowGrain, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* out = surface.row(base + y);
            for (int x = 0; x < W; ++x) {
                float* t = out + 4 * size_t(x);
                if (x >= w) {
                    t[0] = t[1] = t[2] = t[3] = 0.0f;
                    continue;
                }
                nearest_child_texel(surface, child_base, child_w, child_h, x, y, half_child, 1.0f,
                                    t);
            }
        }
    });
}

// The coarse levels any step of this frame can reach: level l serves steps at offset / lod_pixels
// >= 2^(l-1), and every step lies within its pixel's projected radius, (R h) / distance, largest at
// the nearest pixel. The kernels' own expressions, rounded the same way: the bound is exact, and
// the levels left out are ones no lane would have chosen (the same bits as building them all).
int levels_reached(const FloatPlane& eye_distance, float radius_times_half_height,
                   float inv_lod_pixels, int threads) {
    const int H = eye_distance.height(), W = eye_distance.width();
    std::vector<float> nearest((size_t(H) + kRowGrain - 1) / kRowGrain, 0.0f);
    parallel_chunks(threads, H, kRowGrain, [&](int y0, int y1) {
        float m = eye_distance.row(y0)[0];
        for (int y = y0; y < y1; ++y) // background pixels are farther than any surface
            for (const float* d = eye_distance.row(y); d != eye_distance.row(y) + W; ++d)
                m = std::min(m, *d);
        nearest[size_t(y0 / kRowGrain)] = m;
    });
    if (nearest.empty()) return 0;
    const float min_distance = *std::min_element(nearest.begin(), nearest.end());
    const float max_ratio = radius_times_half_height / min_distance * inv_lod_pixels;
    int levels = 0;
    float threshold = 1.0f;
    while (levels < HorizonJob::kMaxLod && max_ratio >= threshold) ++levels, threshold *= 2.0f;
    return levels;
}

namespace {

// The grid the slices are marched on: the image's pixels (scale 1), or its 2x2 blocks (scale 2),
// each at the block's centre on the plane of its nearest pixel. A grid pixel's centre lies at
// image position scale (x + 1/2), so its NDC and its pixels per unit scale by 1 / scale.
struct Grid {
    int width, height, scale;
    const float* eye_distance; // stride floats per row
    size_t stride;
    const float* ndc_x_inv_p00;
    const float* ndc_y_inv_p11;
};

// Level 0 of the surface: every pixel's texel, or the grid's at scale 2 (with its eye distances
// and NDC per column and row).
Grid level_zero(const MethodInputs& in, int scale, SsaoWorkspace::HorizonPlanes& ws,
                FloatPlane& surface_level0_rows) {
    const GBuffer& g = in.gbuffer;
    const Projection& proj = in.projection;
    const int W = g.width(), H = g.height();
    inverse_eye_distance_plane(g, proj, in.threads, ws.rd);
    if (scale == 1) {
        for_each_slope_row(ws.rd, in.threads, [&](int y, const float* dx, const float* dy) {
            const float* rd = ws.rd.row(y);
            float* texel = surface_level0_rows.row(y);
            for (int x = 0; x < W; ++x, texel += 4) {
                texel[0] = rd[x];
                texel[1] = dx[x];
                texel[2] = dy[x];
                texel[3] = 0.0f;
            }
        });
        ws.ndc_y_inv_p11.resize(size_t(H));
        for (int y = 0; y < H; ++y) { // the seed method's expression (seed_reference.cpp)
            const float v_tex = (float(y) + 0.5f) / float(H);
            ws.ndc_y_inv_p11[size_t(y)] = (v_tex * 2.0f - 1.0f) * proj.inv_p11;
        }
        return {W,
                H,
                1,
                in.view.eye_inv_w.data(),
                in.view.eye_inv_w.stride(),
                in.view.ndc_x_inv_p00.data(),
                ws.ndc_y_inv_p11.data()};
    }
    const int w = (W + 1) / 2, h = (H + 1) / 2;
    ws.grid_eye_distance.resize(w, h);
    const float background = eye_w_at_ndc_depth(1.0f, proj.inv_p32, proj.p22_over_p32);
    parallel_chunks(in.threads, h, kRowGrain, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* texel = surface_level0_rows.row(y);
            float* dist = ws.grid_eye_distance.row(y);
            for (int x = 0; x < w; ++x, texel += 4) {
                // Slopes per grid pixel: twice those per image pixel (exact).
                nearest_pixel_texel(ws.rd, x, y, texel);
                dist[x] = texel[0] > 0.0f ? 1.0f / texel[0] : background;
            }
            for (size_t x = size_t(w); x < ws.grid_eye_distance.stride(); ++x) dist[x] = 1.0f;
        }
    });
    const size_t stride = ws.grid_eye_distance.stride();
    ws.ndc_x_inv_p00.resize(stride);
    for (size_t x = 0; x < stride; ++x) {
        const float u = float(2 * x + 1) / float(W);
        ws.ndc_x_inv_p00[x] = (u * 2.0f - 1.0f) * proj.inv_p00;
    }
    ws.ndc_y_inv_p11.resize(size_t(h));
    for (int y = 0; y < h; ++y) {
        const float v = float(2 * y + 1) / float(H);
        ws.ndc_y_inv_p11[size_t(y)] = (v * 2.0f - 1.0f) * proj.inv_p11;
    }
    return {w,
            h,
            2,
            ws.grid_eye_distance.data(),
            stride,
            ws.ndc_x_inv_p00.data(),
            ws.ndc_y_inv_p11.data()};
}

// A 2x2-block grid's AO spread to the image's pixels (spread_reference.cpp), with the spread
// tolerance below. (ssao_report methods, 3 x 16 on 2x2 blocks at 1280x720: tolerances 0.0005 to
// 0.002 are within 0.0004 RMSE of each other on every mesh; 0.03 and no test at all cost up to
// 0.003 on the Cornell box, whose walls meet at creases.)
constexpr float kSpreadTolerance = 0.002f;
void spread_blocks(const MethodInputs& in, const FloatPlane& grid_ao, const FloatPlane& surface,
                   const FloatPlane& rd, FloatPlane& out) {
    SpreadJob j;
    j.rd = rd.data();
    j.out = out.data();
    j.stride = rd.stride();
    j.width = rd.width();
    j.height = rd.height();
    j.grid_ao = grid_ao.data();
    j.grid_ao_stride = grid_ao.stride();
    j.grid_surface = surface.data();
    j.grid_surface_stride = surface.stride();
    j.grid_width = grid_ao.width();
    j.grid_height = grid_ao.height();
    j.tolerance = kSpreadTolerance;
    const SpreadRowsFn rows = in.path.spread_rows;
    parallel_chunks(in.threads, j.height, kRowGrain, [&](int y0, int y1) { rows(j, y0, y1); });
}

} // namespace

void run_horizon_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& ws) {
    const GBuffer& g = in.gbuffer;
    const Projection& proj = in.projection;
    const int W = g.width(), H = g.height();
    const int scale = in.params.horizon.resolution;
    const int w = (W + scale - 1) / scale, h = (H + scale - 1) / scale;
    const bool coarse = in.params.horizon.lod_pixels > 0.0f;
    // Pixels per unit at distance 1 on the grid: W P00 / 2 and H P11 / 2 over the scale (a power
    // of two, exact).
    const float grid_scale = 1.0f / float(scale);
    const float half_width_p00 = float(W) * proj.p00 * 0.5f * grid_scale;
    const float half_height_p11 = float(H) * proj.p11 * 0.5f * grid_scale;
    // Coarse fetches from lod_pixels image pixels: lod_pixels / scale grid pixels.
    const float inv_lod_pixels = coarse ? float(scale) / in.params.horizon.lod_pixels : 0.0f;
    const int Hp = padded_rows(h);
    FloatPlane& surface = ws.horizon.surface;
    // Sized before the levels are known (they need the grid's eye distances): every level.
    surface.resize(4 * w, coarse ? 2 * Hp - (Hp >> HorizonJob::kMaxLod) : h);
    const Grid grid = level_zero(in, scale, ws.horizon, surface);
    const FloatPlane& eye = scale == 1 ? in.view.eye_inv_w : ws.horizon.grid_eye_distance;
    const int levels = coarse ? levels_reached(eye, in.params.occlusion.radius * half_height_p11,
                                               inv_lod_pixels, in.threads)
                              : 0;
    for (int y = h; y < (levels > 0 ? Hp : h); ++y) // level 0's padding rows: background
        std::fill(surface.row(y), surface.row(y) + 4 * size_t(w), 0.0f);
    for (int level = 1; level <= levels; ++level) build_level(surface, w, h, level, in.threads);

    const OcclusionParams& op = in.params.occlusion;
    const HorizonSampling& hp = in.params.horizon;
    FloatPlane& grid_out = scale == 1 ? out : ws.horizon.grid_ao;
    grid_out.resize(w, h);
    HorizonJob j;
    j.stride = grid.stride;
    j.width = w;
    j.height = h;
    j.eye_inv_w = grid.eye_distance;
    j.ndc_x_inv_p00 = grid.ndc_x_inv_p00;
    j.ndc_y_inv_p11 = grid.ndc_y_inv_p11;
    j.surface = surface.data();
    j.surface_stride = surface.stride() / 4;
    j.out = grid_out.data();
    j.slices = hp.slices;
    j.steps = hp.steps;
    j.inv_steps = 1.0f / float(hp.steps);
    j.quadratic_spacing = hp.spacing_power == 2;
    j.seed = uint32_t(hp.seed) ^ uint32_t(hp.seed >> 32);
    j.inv_p00 = proj.inv_p00;
    j.inv_p11 = proj.inv_p11;
    j.half_width_p00 = half_width_p00;
    j.half_height_p11 = half_height_p11;
    // NDC = image position 2 / W - 1 = grid position 2 scale / W - 1.
    j.two_over_width = 2.0f * float(scale) / float(W);
    j.two_over_height = 2.0f * float(scale) / float(H);
    j.radius = op.radius;
    j.inv_radius = 1.0f / op.radius;
    j.bias_eye = op.bias * op.radius;
    j.thickness_eye = hp.thickness * op.radius;
    j.falloff_power = op.falloff_power;
    j.lod_levels = levels;
    j.inv_lod_pixels = inv_lod_pixels;
    for (int l = 0; l <= HorizonJob::kMaxLod; ++l)
        j.lod_base_row[l] = float(2 * Hp - ((2 * Hp) >> l));
    j.lod_pyramid_rows = float(2 * Hp);
    const HorizonRowsFn rows = in.path.horizon_rows;
    const std::vector<TileRect> tiles = morton_tiles(w, h, kTileWidth, kTileHeight);
    parallel_chunks(in.threads, int(tiles.size()), 1, [&](int t0, int t1) {
        for (int t = t0; t < t1; ++t) {
            const TileRect& r = tiles[size_t(t)];
            rows(j, r.x0, r.x1, r.y0, r.y1);
        }
    });
    if (scale == 1) return;
    out.resize(W, H);
    spread_blocks(in, grid_out, surface, ws.horizon.rd, out);
}

} // namespace ssao::detail
