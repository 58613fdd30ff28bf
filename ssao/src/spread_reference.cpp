// The spread of a 2x2-block grid's AO to the image's pixels, the scalar reference of
// spread_simd.inl (same order of operations; no FMA, -ffp-contract=off). Grid pixel (gx, gy) has
// its centre at image position (2 gx + 1, 2 gy + 1), so a pixel's centre (x + 1/2, y + 1/2) lies
// between grid columns floor((x - 1) / 2) and the next, 1/4 or 3/4 of a grid pixel from each: the
// bilinear weights are 3/4 and 1/4 per axis. A grid pixel counts only where its plane, extended to
// the pixel's centre, predicts the pixel's rd within tolerance * rd (no mixing across depth edges
// or creases).
#include <algorithm>
#include <cmath>

#include "path_abi.h"

namespace ssao::detail {

void spread_rows_reference(const SpreadJob& j, int y0, int y1) {
    const int w = j.grid_width, h = j.grid_height;
    for (int y = y0; y < y1; ++y) {
        const float* r = j.rd + size_t(y) * j.stride;
        float* o = j.out + size_t(y) * j.stride;
        const int gy0 = (y - 1) >> 1; // floor((y - 1) / 2): the grid row below the centre
        const float wy0 = (y & 1) ? 0.75f : 0.25f;
        const int rows[2] = {std::max(gy0, 0), std::min(gy0 + 1, h - 1)};
        // The pixel's centre from each grid centre, in grid pixels: (y + 1/2 - (2 gy + 1)) / 2.
        const float oy[2] = {(float(y) - float(2 * rows[0]) - 0.5f) * 0.5f,
                             (float(y) - float(2 * rows[1]) - 0.5f) * 0.5f};
        const float wy[2] = {wy0, 1.0f - wy0};
        for (int x = 0; x < j.width; ++x) {
            const float centre = r[x];
            if (!(centre > 0.0f)) {
                o[x] = 1.0f;
                continue;
            }
            const int gx0 = (x - 1) >> 1;
            const float wx0 = (x & 1) ? 0.75f : 0.25f;
            const int cols[2] = {std::max(gx0, 0), std::min(gx0 + 1, w - 1)};
            const float ox[2] = {(float(x) - float(2 * cols[0]) - 0.5f) * 0.5f,
                                 (float(x) - float(2 * cols[1]) - 0.5f) * 0.5f};
            const float wx[2] = {wx0, 1.0f - wx0};
            const float limit = j.tolerance * centre;
            float sum = 0.0f, weight = 0.0f, best_error = 0.0f, best_ao = 1.0f;
            bool have_best = false;
            for (int jy = 0; jy < 2; ++jy)
                for (int ix = 0; ix < 2; ++ix) {
                    const float* t = j.grid_surface + size_t(rows[jy]) * j.grid_surface_stride +
                                     4 * size_t(cols[ix]);
                    if (!(t[0] > 0.0f)) continue;
                    const float predicted = (t[0] + t[1] * ox[ix]) + t[2] * oy[jy];
                    const float error = std::fabs(predicted - centre);
                    const float ao =
                        j.grid_ao[size_t(rows[jy]) * j.grid_ao_stride + size_t(cols[ix])];
                    if (error <= limit) {
                        sum = sum + (wx[ix] * wy[jy]) * ao;
                        weight = weight + wx[ix] * wy[jy];
                    }
                    if (!have_best || error < best_error) {
                        have_best = true;
                        best_error = error;
                        best_ao = ao;
                    }
                }
            o[x] = weight > 0.0f ? sum / weight : best_ao;
        }
        for (size_t x = size_t(j.width); x < j.stride; ++x) o[x] = 1.0f;
    }
}

} // namespace ssao::detail
