// The SSAO kernel and blurs compiled for one ISA (flags in ssao/CMakeLists.txt).
#define SSAO_ISA_SSE41
#include "ssao_simd.inl"

namespace ssao::detail {
void ao_rows_sse41(const AoJob& j, int y0, int y1) {
    ao_rows(j, y0, y1);
}
void blur_h_sse41(const BlurJob& j, int y0, int y1) {
    blur_h(j, y0, y1);
}
void blur_v_sse41(const BlurJob& j, int y0, int y1) {
    blur_v(j, y0, y1);
}
} // namespace ssao::detail
