// The tile kernel compiled for AVX-512 F, VL, BW and DQ (no FMA; flags in raster/CMakeLists.txt).
// GCC 12 warns about the deliberately undefined pass-through operand inside some AVX-512
// intrinsics (_mm512_cvtpd_ps, _mm512_sqrt_ps): GCC bug 105593.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define SSAO_RASTER_AVX512
#include "band_kernel.inl"

namespace ssao::raster_detail {
void band_avx512(const BandJob& job) {
    run_band(job);
}
} // namespace ssao::raster_detail
