// One SIMD path: every method's twin and the blurs compiled for AArch64 Advanced SIMD (NEON), the
// aarch64 build's only SIMD path (no flags: NEON is part of the AArch64 base architecture).
#define SSAO_ISA_NEON
#include "blur_simd.inl"
#include "horizon_simd.inl"
#include "seed_simd.inl"
#include "spread_simd.inl"

namespace ssao::detail {
extern const PathFunctions kNeonFunctions = {seed_rows, horizon_rows, blur_h,
                                             blur_v,    blur_plane,   spread_rows};
} // namespace ssao::detail
