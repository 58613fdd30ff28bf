// det_math_lanes.inl for neon (aarch64 builds; no flags: NEON is part of the base architecture).
#define SSAO_ISA_NEON
#include "det_math_lanes.inl"

void det_math_batch_neon(const float* x, const float* y, int n, float* acos_out, float* atan2_out,
                         float* sin_out, float* cos_out) {
    ssao::detail::det_math_batch(x, y, n, acos_out, atan2_out, sin_out, cos_out);
}
