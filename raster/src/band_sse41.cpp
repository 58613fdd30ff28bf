// The tile kernel compiled for SSE4.1, the baseline every supported x86-64 has (flags in
// raster/CMakeLists.txt). It also counts coverage for count_coverage.
#define SSAO_RASTER_SSE41
#include "band_kernel.inl"

namespace ssao::raster_detail {
void band_sse41(const BandJob& job) {
    run_band(job);
}
void count_band_sse41(const BandJob& job, uint32_t* count, size_t stride) {
    count_band(job, count, stride);
}
} // namespace ssao::raster_detail
