// The blurs' scalar reference, one output pixel at a time: the oracle of blur_simd.inl. Sums run
// over the taps left to right, the order the SIMD twin uses.
#include <cmath>

#include "path_abi.h"

namespace ssao::detail {

namespace {
// Blur tap weight: the box takes every tap; the depth-aware blur only taps whose eye distance is
// within `tolerance` (relative) of the centre's. `depth` holds eye distances, +inf for background.
inline float tap_weight(const BlurJob& j, float centre, float tap) {
    if (!j.depth_aware) return 1.0f;
    return std::fabs(tap - centre) <= j.tolerance * centre ? 1.0f : 0.0f;
}

} // namespace

void blur_h_reference(const BlurJob& j, int y0, int y1) {
    const float box_taps = float(j.hi - j.lo + 1);
    for (int y = y0; y < y1; ++y) {
        const float* in = j.in + size_t(y - j.in_row0) * j.stride;
        const float* dz = j.depth + size_t(y) * j.stride;
        float* out = j.out + size_t(y - j.out_row0) * j.stride;
        for (int x = 0; x < j.width; ++x) {
            if (j.depth_aware && !(dz[x] < INFINITY)) {
                out[x] = in[x];
                continue;
            }
            float sum = 0.0f, weight = 0.0f;
            for (int o = j.lo; o <= j.hi; ++o) {
                const int xt = x + o < 0          ? 0
                               : x + o >= j.width ? j.width - 1
                                                  : x + o; // clamp to edge
                const float w = tap_weight(j, dz[x], dz[xt]);
                sum = sum + w * in[xt];
                weight = weight + w;
            }
            out[x] = sum / (j.depth_aware ? weight : box_taps);
        }
    }
}

void blur_v_reference(const BlurJob& j, int y0, int y1) {
    const float box_taps = float(j.hi - j.lo + 1);
    for (int y = y0; y < y1; ++y) {
        const float* dz = j.depth + size_t(y) * j.stride;
        float* out = j.out + size_t(y - j.out_row0) * j.stride;
        for (int x = 0; x < j.width; ++x) {
            if (j.depth_aware && !(dz[x] < INFINITY)) {
                out[x] = j.in[size_t(y - j.in_row0) * j.stride + size_t(x)];
                continue;
            }
            float sum = 0.0f, weight = 0.0f;
            for (int o = j.lo; o <= j.hi; ++o) {
                const int yt = y + o < 0 ? 0 : y + o >= j.height ? j.height - 1 : y + o;
                const float w = tap_weight(j, dz[x], j.depth[size_t(yt) * j.stride + size_t(x)]);
                sum = sum + w * j.in[size_t(yt - j.in_row0) * j.stride + size_t(x)];
                weight = weight + w;
            }
            out[x] = sum / (j.depth_aware ? weight : box_taps);
        }
    }
}

float plane_blur_pixel_reference(const PlaneBlurJob& j, int x, int y) {
    const size_t at = size_t(y) * j.stride + size_t(x);
    const float rd = j.rd[at];
    if (!(rd > 0.0f)) return j.in[at]; // background
    const float sx = j.slope_x[at], sy = j.slope_y[at];
    const float limit = j.tolerance * rd;
    float sum = 0.0f, weight = 0.0f;
    for (int dy = j.lo; dy <= j.hi; ++dy) {
        const int ty = y + dy;
        if (ty < 0 || ty >= j.height) continue;
        for (int dx = j.lo; dx <= j.hi; ++dx) {
            const int tx = x + dx;
            if (tx < 0 || tx >= j.width) continue;
            const size_t t_at = size_t(ty) * j.stride + size_t(tx);
            const float on_plane = (rd + sx * float(dx)) + sy * float(dy);
            // The centre passes (its difference is 0), so weight >= 1.
            const bool mixed = j.rd[t_at] > 0.0f && std::fabs(j.rd[t_at] - on_plane) <= limit;
            sum = sum + (mixed ? j.in[t_at] : 0.0f);
            weight = weight + (mixed ? 1.0f : 0.0f);
        }
    }
    return sum / weight;
}

void blur_plane_reference(const PlaneBlurJob& j, int y0, int y1) {
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < j.width; ++x)
            j.out[size_t(y) * j.stride + size_t(x)] = plane_blur_pixel_reference(j, x, y);
}

} // namespace ssao::detail
