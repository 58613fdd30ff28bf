// The tile kernel compiled for AVX2 (-mavx2 only, no FMA; flags in raster/CMakeLists.txt).
#define SSAO_RASTER_AVX2
#include "band_kernel.inl"

namespace ssao::raster_detail {
void band_avx2(const BandJob& job) {
    run_band(job);
}
} // namespace ssao::raster_detail
