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

// rd of every pixel into `rd` (W x H), 0 for background and in the row padding.
inline void inverse_eye_distance_plane(const GBuffer& g, const Projection& proj, int threads,
                                       FloatPlane& rd) {
    const int W = g.width(), H = g.height();
    rd.resize(W, H);
    parallel_chunks(threads, H, 16, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* d = g.depth.row(y);
            float* r = rd.row(y);
            for (int x = 0; x < W; ++x)
                r[x] = d[x] < 1.0f ? inv_eye_distance_at_ndc_depth(d[x] * 2.0f - 1.0f, proj.inv_p32,
                                                                   proj.p22_over_p32)
                                   : 0.0f;
            for (size_t x = size_t(W); x < rd.stride(); ++x) r[x] = 0.0f;
        }
    });
}

// The step of rd across one pixel from its neighbours lo (left or below) and hi: the one-sided
// difference of smaller magnitude (the other one may cross a depth edge), the only one where one
// neighbour is background, 0 for background. Written without branches (0 stands for a missing
// neighbour: rd > 0 on every foreground pixel), so the loops below vectorize.
inline float slope_between(float lo, float centre, float hi) {
    const bool has_lo = lo > 0.0f, has_hi = hi > 0.0f;
    const float down = centre - lo, up = hi - centre;
    const float both = std::fabs(down) <= std::fabs(up) ? down : up;
    const float pick = has_lo ? (has_hi ? both : down) : (has_hi ? up : 0.0f);
    return centre > 0.0f ? pick : 0.0f;
}

// Calls write(y, slope_x, slope_y) once per row with the slopes of rd (two arrays of W floats),
// rows in parallel.
template <class Write> void for_each_slope_row(const FloatPlane& rd, int threads, Write write) {
    const int W = rd.width(), H = rd.height();
    parallel_chunks(threads, H, 16, [&](int y0, int y1) {
        std::vector<float> rows(3 * size_t(W));
        float *dx = rows.data(), *dy = dx + W, *none = dy + W; // none: the row beyond an edge
        for (int y = y0; y < y1; ++y) {
            const float* r = rd.row(y);
            const float* below = y > 0 ? rd.row(y - 1) : none;
            const float* above = y + 1 < H ? rd.row(y + 1) : none;
            for (int x = 0; x < W; ++x) dy[x] = slope_between(below[x], r[x], above[x]);
            dx[0] = slope_between(0.0f, r[0], W > 1 ? r[1] : 0.0f);
            for (int x = 1; x + 1 < W; ++x) dx[x] = slope_between(r[x - 1], r[x], r[x + 1]);
            if (W > 1) dx[W - 1] = slope_between(r[W - 2], r[W - 1], 0.0f);
            write(y, static_cast<const float*>(dx), static_cast<const float*>(dy));
        }
    });
}

} // namespace ssao::detail
