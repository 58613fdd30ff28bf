// The tile kernel compiled for AArch64 Advanced SIMD (NEON), the aarch64 build's only tile kernel
// (no flags: NEON is part of the AArch64 base architecture). It also counts coverage for
// count_coverage.
#define SSAO_RASTER_NEON
#include "band_kernel.inl"

namespace ssao::raster_detail {
void band_neon(const BandJob& job) {
    run_band(job);
}
void count_band_neon(const BandJob& job, uint32_t* count, size_t stride) {
    count_band(job, count, stride);
}
} // namespace ssao::raster_detail
