// det_math_lanes.inl for avx512 (flags in tests/CMakeLists.txt).
// GCC 12 warns about _mm512_undefined_ps() inside its own intrinsics headers (GCC bug 105593).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define SSAO_ISA_AVX512
#include "det_math_lanes.inl"

void det_math_batch_avx512(const float* x, const float* y, int n, float* acos_out, float* atan2_out,
                           float* sin_out, float* cos_out) {
    ssao::detail::det_math_batch(x, y, n, acos_out, atan2_out, sin_out, cos_out);
}
