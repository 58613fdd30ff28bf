// det_math_lanes.inl for avx2 (flags in tests/CMakeLists.txt).
#define SSAO_ISA_AVX2
#include "det_math_lanes.inl"

void det_math_batch_avx2(const float* x, const float* y, int n, float* acos_out, float* atan2_out,
                         float* sin_out, float* cos_out) {
    ssao::detail::det_math_batch(x, y, n, acos_out, atan2_out, sin_out, cos_out);
}
