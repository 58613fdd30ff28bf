// The SSAO kernel and blurs compiled for one ISA (flags in ssao/CMakeLists.txt).
// GCC 12 warns about _mm512_undefined_ps() inside its own intrinsics headers (GCC bug 105593).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define SSAO_ISA_AVX512
#include "ssao_simd.inl"

namespace ssao::detail {
void ao_rows_avx512(const AoJob& j, int y0, int y1) {
    ao_rows(j, y0, y1);
}
void blur_h_avx512(const BlurJob& j, int y0, int y1) {
    blur_h(j, y0, y1);
}
void blur_v_avx512(const BlurJob& j, int y0, int y1) {
    blur_v(j, y0, y1);
}
} // namespace ssao::detail
