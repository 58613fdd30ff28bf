// The x86-64 build's tile kernels (tile_kernels.h): SSE4.1, the baseline, and AVX2 and AVX-512.
#include "tile_kernels.h"

namespace ssao::raster_detail {

SimdPath baseline_tile_path() {
    return SimdPath::sse41;
}

BandKernel tile_kernel(SimdPath path) {
    switch (path) {
    case SimdPath::avx512:
        return band_avx512;
    case SimdPath::avx2:
        return band_avx2;
    default:
        return band_sse41;
    }
}

void count_band_baseline(const BandJob& job, uint32_t* count, size_t stride) {
    count_band_sse41(job, count, stride);
}

} // namespace ssao::raster_detail
