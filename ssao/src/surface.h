// Each pixel's surface as a screen-space plane of inverse eye distance rd = 1 / (-z_eye): rd at
// the texel centre (0 for background) and its steps per pixel in x and y. rd is affine in window
// coordinates on a planar surface, so (rd, slope x, slope y) predicts rd anywhere on the pixel's
// plane: the horizon method's plane fetch and normal, the plane-aware blur's tap test.
#pragma once

#include <cmath>
#include <vector>

#include "path_abi.h"
#include "ssao/ao/view_space.h"
#include "ssao/core/parallel.h"
#include "ssao/raster/rasterizer.h"

namespace ssao::detail {

// The step of rd across a pixel from its neighbours: the one-sided difference of smaller magnitude
// (the other one may cross a depth edge), 0 with no foreground neighbour.
inline float pick_slope(bool has_lo, float lo, bool has_hi, float hi) {
    if (has_lo && has_hi) return std::fabs(lo) <= std::fabs(hi) ? lo : hi;
    return has_lo ? lo : has_hi ? hi : 0.0f;
}

// Calls write(y, rd, slope_x, slope_y) once per row (three arrays of W floats), rows in parallel.
template <class Write>
void for_each_surface_row(const GBuffer& g, const Projection& proj, int threads, Write write) {
    const int W = g.width(), H = g.height();
    const auto rd_row = [&](int y, float* r) {
        const float* d = g.depth.row(y);
        for (int x = 0; x < W; ++x)
            r[x] = d[x] < 1.0f ? inv_eye_distance_at_ndc_depth(d[x] * 2.0f - 1.0f, proj.inv_p32,
                                                               proj.p22_over_p32)
                               : 0.0f;
    };
    parallel_chunks(threads, H, 16, [&](int y0, int y1) {
        std::vector<float> rows(5 * size_t(W));
        float *below = rows.data(), *r = below + W, *above = r + W, *dx = above + W, *dy = dx + W;
        for (int y = y0; y < y1; ++y) {
            rd_row(y, r);
            if (y > 0) rd_row(y - 1, below);
            if (y + 1 < H) rd_row(y + 1, above);
            for (int x = 0; x < W; ++x) {
                if (!(r[x] > 0.0f)) {
                    dx[x] = dy[x] = 0.0f;
                    continue;
                }
                const bool left = x > 0 && r[x - 1] > 0.0f, right = x + 1 < W && r[x + 1] > 0.0f;
                dx[x] = pick_slope(left, left ? r[x] - r[x - 1] : 0.0f, right,
                                   right ? r[x + 1] - r[x] : 0.0f);
                const bool down = y > 0 && below[x] > 0.0f, up = y + 1 < H && above[x] > 0.0f;
                dy[x] = pick_slope(down, down ? r[x] - below[x] : 0.0f, up,
                                   up ? above[x] - r[x] : 0.0f);
            }
            write(y, static_cast<const float*>(r), static_cast<const float*>(dx),
                  static_cast<const float*>(dy));
        }
    });
}

} // namespace ssao::detail
