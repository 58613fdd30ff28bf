// The SSAO kernel and blurs compiled for one ISA (flags in ssao/CMakeLists.txt).
#define SSAO_ISA_AVX2
#include "ssao_simd.inl"

namespace ssao::detail {
void ao_rows_avx2(const AoJob& j, int y0, int y1) {
    ao_rows(j, y0, y1);
}
void blur_h_avx2(const BlurJob& j, int y0, int y1) {
    blur_h(j, y0, y1);
}
void blur_v_avx2(const BlurJob& j, int y0, int y1) {
    blur_v(j, y0, y1);
}
} // namespace ssao::detail
