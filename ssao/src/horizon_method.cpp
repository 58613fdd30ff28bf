// The horizon method's set-up: each pixel's surface as a screen-space plane of inverse eye distance
// (the plane fetch of the steps, the centre's normal), then tiles of raw AO in parallel.
#include <algorithm>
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

// Level l (texels of 2^l x 2^l pixels) from level l - 1: each texel takes the plane of its nearest
// child (largest rd, the first in row order on a tie; background children never), moved to the
// texel's centre. A planar surface thus gives the same plane at every level; at a depth edge the
// nearer surface extends over the coarse texel, which keeps thin occluders from vanishing.
void build_level(FloatPlane& surface, int W, int H, int level, int threads) {
    const int Hp = padded_rows(H);
    const int child_base = 2 * Hp - ((2 * Hp) >> (level - 1));
    const int base = 2 * Hp - ((2 * Hp) >> level);
    const int child_w = (W + (1 << (level - 1)) - 1) >> (level - 1);
    const int child_h = (H + (1 << (level - 1)) - 1) >> (level - 1);
    const int w = (W + (1 << level) - 1) >> level, h = Hp >> level;
    // Parent centre minus child centre: 2^(l-1) (1/2 - i) for child column (row) i of the pair.
    const float half_child = float(1 << (level - 1)) * 0.5f;
    parallel_chunks(threads, h, kRowGrain, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* out = surface.row(base + y);
            for (int x = 0; x < W; ++x) {
                float* t = out + 4 * size_t(x);
                t[0] = t[1] = t[2] = t[3] = 0.0f;
                if (x >= w) continue;
                const float* best = nullptr;
                float dx = 0.0f, dy = 0.0f;
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const int cx = 2 * x + i, cy = 2 * y + j;
                        if (cx >= child_w || cy >= child_h) continue;
                        const float* c = surface.row(child_base + cy) + 4 * size_t(cx);
                        if (c[0] > 0.0f && (!best || c[0] > best[0])) {
                            best = c;
                            dx = i == 0 ? half_child : -half_child;
                            dy = j == 0 ? half_child : -half_child;
                        }
                    }
                if (!best) continue;
                const float rd = (best[0] + best[1] * dx) + best[2] * dy;
                if (!(rd > 0.0f)) continue; // the plane leaves the view before the centre
                t[0] = rd;
                t[1] = best[1];
                t[2] = best[2];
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

void run_horizon_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& ws) {
    const GBuffer& g = in.gbuffer;
    const Projection& proj = in.projection;
    const int W = g.width(), H = g.height();
    const bool coarse = in.params.horizon.lod_pixels > 0.0f;
    const float half_height_p11 = float(H) * proj.p11 * 0.5f;
    const float inv_lod_pixels = coarse ? 1.0f / in.params.horizon.lod_pixels : 0.0f;
    const int levels =
        coarse ? levels_reached(in.view.eye_inv_w, in.params.occlusion.radius * half_height_p11,
                                inv_lod_pixels, in.threads)
               : 0;
    const int Hp = padded_rows(H);
    FloatPlane& surface = ws.horizon.surface;
    surface.resize(4 * W,
                   levels > 0 ? 2 * Hp - (Hp >> levels) : H); // the rows up to level `levels`
    inverse_eye_distance_plane(g, proj, in.threads, ws.horizon.rd);
    for_each_slope_row(ws.horizon.rd, in.threads, [&](int y, const float* dx, const float* dy) {
        const float* rd = ws.horizon.rd.row(y);
        float* texel = surface.row(y);
        for (int x = 0; x < W; ++x, texel += 4) {
            texel[0] = rd[x];
            texel[1] = dx[x];
            texel[2] = dy[x];
            texel[3] = 0.0f;
        }
    });
    for (int y = H; y < surface.height(); ++y) // level 0's padding rows: background
        std::fill(surface.row(y), surface.row(y) + 4 * size_t(W), 0.0f);
    for (int level = 1; level <= levels; ++level) build_level(surface, W, H, level, in.threads);

    const OcclusionParams& op = in.params.occlusion;
    const HorizonSampling& hp = in.params.horizon;
    out.resize(W, H);
    HorizonJob j;
    j.stride = g.depth.stride();
    j.width = W;
    j.height = H;
    j.eye_inv_w = in.view.eye_inv_w.data();
    j.ndc_x_inv_p00 = in.view.ndc_x_inv_p00.data();
    j.surface = surface.data();
    j.surface_stride = surface.stride() / 4;
    j.out = out.data();
    j.slices = hp.slices;
    j.steps = hp.steps;
    j.inv_steps = 1.0f / float(hp.steps);
    j.quadratic_spacing = hp.spacing_power == 2;
    j.seed = uint32_t(hp.seed) ^ uint32_t(hp.seed >> 32);
    j.inv_p00 = proj.inv_p00;
    j.inv_p11 = proj.inv_p11;
    j.half_width_p00 = float(W) * proj.p00 * 0.5f;
    j.half_height_p11 = half_height_p11;
    j.two_over_width = 2.0f / float(W);
    j.two_over_height = 2.0f / float(H);
    j.radius = op.radius;
    j.inv_radius = 1.0f / op.radius;
    j.bias_eye = op.bias * op.radius;
    j.thickness_eye = hp.thickness * op.radius;
    j.falloff_power = op.falloff_power;
    j.lod_levels = levels;
    j.inv_lod_pixels = inv_lod_pixels;
    for (int l = 0; l <= HorizonJob::kMaxLod; ++l)
        j.lod_base_row[l] = float(2 * Hp - ((2 * Hp) >> l));
    const HorizonRowsFn rows = in.path.horizon_rows;
    const std::vector<TileRect> tiles = morton_tiles(W, H, kTileWidth, kTileHeight);
    parallel_chunks(in.threads, int(tiles.size()), 1, [&](int t0, int t1) {
        for (int t = t0; t < t1; ++t) {
            const TileRect& r = tiles[size_t(t)];
            rows(j, r.x0, r.x1, r.y0, r.y1);
        }
    });
}

} // namespace ssao::detail
