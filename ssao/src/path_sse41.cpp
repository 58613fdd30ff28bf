// One SIMD path: every method's twin and the blurs compiled for one ISA (flags in
// ssao/CMakeLists.txt), exported as one table.
#define SSAO_ISA_SSE41
#include "blur_simd.inl"
#include "horizon_simd.inl"
#include "seed_simd.inl"
#include "spread_simd.inl"

namespace ssao::detail {
extern const PathFunctions kSse41Functions = {seed_rows, horizon_rows, blur_h,
                                              blur_v,    blur_plane,   spread_rows};
} // namespace ssao::detail
