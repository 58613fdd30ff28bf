// One SIMD path: every method's twin and the blurs compiled for one ISA (flags in
// ssao/CMakeLists.txt), exported as one table.
// GCC 12 warns about _mm512_undefined_ps() inside its own intrinsics headers (GCC bug 105593).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized" // the same, at -O2
#endif
#define SSAO_ISA_AVX512
#include "blur_simd.inl"
#include "horizon_simd.inl"
#include "seed_simd.inl"
#include "spread_simd.inl"

namespace ssao::detail {
extern const PathFunctions kAvx512Functions = {seed_rows, horizon_rows, blur_h,
                                               blur_v,    blur_plane,   spread_rows};
} // namespace ssao::detail
