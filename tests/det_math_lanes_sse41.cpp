// det_math_lanes.inl for sse41 (flags in tests/CMakeLists.txt).
#define SSAO_ISA_SSE41
#include "det_math_lanes.inl"

void det_math_batch_sse41(const float* x, const float* y, int n, float* acos_out, float* atan2_out,
                          float* sin_out, float* cos_out) {
    ssao::detail::det_math_batch(x, y, n, acos_out, atan2_out, sin_out, cos_out);
}
