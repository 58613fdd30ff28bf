// The lane templates of ssao/core/det_math_lanes.h instantiated with one ISA's Lanes (simd.h),
// over arrays: test_core.cpp checks that every lane gives the scalar functions' bits. Included by
// one translation unit per ISA, compiled with that ISA's flags (tests/CMakeLists.txt).
#include "simd.h" // ssao/src, white-box (tests/CMakeLists.txt)
#include "ssao/core/det_math_lanes.h"

namespace ssao::detail {
namespace {
void det_math_batch(const float* x, const float* y, int n, float* acos_out, float* atan2_out,
                    float* sin_out, float* cos_out) {
    using L = Lanes;
    for (int i = 0; i + L::kWidth <= n; i += L::kWidth) {
        const L::F vx = L::load(x + i), vy = L::load(y + i);
        L::store(acos_out + i, det::acos<L>(vx));
        L::store(atan2_out + i, det::atan2<L>(vy, vx));
        L::F s, c;
        det::sincos<L>(vx, s, c);
        L::store(sin_out + i, s);
        L::store(cos_out + i, c);
    }
}
} // namespace
} // namespace ssao::detail
