// The SIMD twin of blur_reference.cpp, written once against `Lanes` (simd.h) and included by one
// translation unit per ISA, after seed_simd.inl or on its own.
#include "path_abi.h"
#include "simd.h"

namespace ssao::detail {
namespace {

using L = Lanes;
using F = L::F;
using M = L::M;

// The blur, instantiated once for the box (every tap weighs 1: the reference's `sum + 1 * v` is
// `sum + v` exactly, and no depth is read) and once for the depth-aware blur.
template <bool kDepthAware> struct Blur {
    // Tap weight: only taps whose eye distance is within `tolerance` (relative) of the centre's.
    static F tap_weight(const BlurJob& j, F centre, F tap) {
        return L::select(L::le(L::abs(L::sub(tap, centre)), L::mul(L::set1(j.tolerance), centre)),
                         L::set1(1.0f), L::zero());
    }
    static void add_tap(const BlurJob& j, F centre, F value, F depth, F& sum, F& weight) {
        if (!kDepthAware) {
            sum = L::add(sum, value);
            return;
        }
        const F w = tap_weight(j, centre, depth);
        sum = L::add(sum, L::mul(w, value));
        weight = L::add(weight, w);
    }
    // The reference copies background pixels (eye distance +inf) through the depth-aware blur.
    static bool all_background(F centre_depth) {
        return kDepthAware && !L::any(L::lt(centre_depth, L::set1(__builtin_inff())));
    }
    static F finish(const BlurJob& j, F sum, F weight, F centre_depth, F centre_value) {
        if (!kDepthAware) return L::div(sum, L::set1(float(j.hi - j.lo + 1)));
        return L::select(L::lt(centre_depth, L::set1(__builtin_inff())), L::div(sum, weight),
                         centre_value);
    }

    static void rows_h(const BlurJob& j, int y0, int y1) {
        alignas(64) float tv[L::kWidth], td[L::kWidth];
        for (int y = y0; y < y1; ++y) {
            const float* in = j.in + size_t(y - j.in_row0) * j.stride;
            const float* dz = j.depth + size_t(y) * j.stride;
            float* out = j.out + size_t(y - j.out_row0) * j.stride;
            for (int x = 0; x < j.width; x += L::kWidth) {
                const bool interior = x + j.lo >= 0 && x + L::kWidth - 1 + j.hi < j.width;
                const F centre = kDepthAware ? L::load(dz + x) : L::zero();
                if (all_background(centre)) {
                    L::store(out + x, L::load(in + x));
                    continue;
                }
                F sum = L::zero(), weight = L::zero();
                for (int o = j.lo; o <= j.hi; ++o) {
                    F value, depth = L::zero();
                    if (interior) {
                        value = L::load(in + x + o);
                        if (kDepthAware) depth = L::load(dz + x + o);
                    } else { // clamp to edge lane by lane, as the reference does
                        for (int l = 0; l < L::kWidth; ++l) {
                            const int xt = x + l + o < 0          ? 0
                                           : x + l + o >= j.width ? j.width - 1
                                                                  : x + l + o;
                            tv[l] = in[xt];
                            if (kDepthAware) td[l] = dz[xt];
                        }
                        value = L::load(tv);
                        if (kDepthAware) depth = L::load(td);
                    }
                    add_tap(j, centre, value, depth, sum, weight);
                }
                L::store(out + x, finish(j, sum, weight, centre, L::load(in + x)));
            }
        }
    }

    static void rows_v(const BlurJob& j, int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* dz = j.depth + size_t(y) * j.stride;
            const float* in = j.in + size_t(y - j.in_row0) * j.stride;
            float* out = j.out + size_t(y - j.out_row0) * j.stride;
            for (int x = 0; x < j.width; x += L::kWidth) {
                const F centre = kDepthAware ? L::load(dz + x) : L::zero();
                if (all_background(centre)) {
                    L::store(out + x, L::load(in + x));
                    continue;
                }
                F sum = L::zero(), weight = L::zero();
                for (int o = j.lo; o <= j.hi; ++o) {
                    const int yt = y + o < 0 ? 0 : y + o >= j.height ? j.height - 1 : y + o;
                    const float* tap_in = j.in + size_t(yt - j.in_row0) * j.stride + size_t(x);
                    const float* tap_dz = j.depth + size_t(yt) * j.stride + size_t(x);
                    add_tap(j, centre, L::load(tap_in), kDepthAware ? L::load(tap_dz) : L::zero(),
                            sum, weight);
                }
                L::store(out + x, finish(j, sum, weight, centre, L::load(in + x)));
            }
        }
    }
};

void blur_h(const BlurJob& j, int y0, int y1) {
    j.depth_aware ? Blur<true>::rows_h(j, y0, y1) : Blur<false>::rows_h(j, y0, y1);
}
void blur_v(const BlurJob& j, int y0, int y1) {
    j.depth_aware ? Blur<true>::rows_v(j, y0, y1) : Blur<false>::rows_v(j, y0, y1);
}

// The plane-aware blur, tap for tap as plane_blur_pixel_reference. Groups whose footprint leaves
// the image on the left, or the rows' allocation on the right, take the reference per pixel (the
// same operations, so the same bits); elsewhere columns past the width are masked off (their rd
// is the padding's 0, and the column test covers taps beyond it).
void blur_plane(const PlaneBlurJob& j, int y0, int y1) {
    const F zero = L::zero(), one = L::set1(1.0f);
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < j.width; x += L::kWidth) {
            const size_t at = size_t(y) * j.stride + size_t(x);
            if (x + j.lo < 0 || size_t(x + j.hi + L::kWidth) > j.stride) {
                for (int i = 0; i < L::kWidth && x + i < j.width; ++i)
                    j.out[at + size_t(i)] = plane_blur_pixel_reference(j, x + i, y);
                continue;
            }
            const F rd = L::load(j.rd + at), centre_in = L::load(j.in + at);
            const M foreground = L::gt(rd, zero);
            if (!L::any(foreground)) {
                L::store(j.out + at, centre_in);
                continue;
            }
            const F sx = L::load(j.slope_x + at), sy = L::load(j.slope_y + at);
            const F limit = L::mul(L::set1(j.tolerance), rd);
            const F columns = L::add(L::set1(float(x)), L::iota());
            F sum = zero, weight = zero;
            for (int dy = j.lo; dy <= j.hi; ++dy) {
                const int ty = y + dy;
                if (ty < 0 || ty >= j.height) continue;
                for (int dx = j.lo; dx <= j.hi; ++dx) {
                    const size_t t_at = size_t(ty) * j.stride + size_t(x + dx);
                    const F on_plane = L::add(L::add(rd, L::mul(sx, L::set1(float(dx)))),
                                              L::mul(sy, L::set1(float(dy))));
                    const F tap_rd = L::load(j.rd + t_at);
                    const M inside =
                        L::lt(L::add(columns, L::set1(float(dx))), L::set1(float(j.width)));
                    const M mixed = L::mand(L::mand(inside, L::gt(tap_rd, zero)),
                                            L::le(L::abs(L::sub(tap_rd, on_plane)), limit));
                    sum = L::add(sum, L::select(mixed, L::load(j.in + t_at), zero));
                    weight = L::add(weight, L::select(mixed, one, zero));
                }
            }
            L::store(j.out + at, L::select(foreground, L::div(sum, weight), centre_in));
        }
    }
}

} // namespace
} // namespace ssao::detail
