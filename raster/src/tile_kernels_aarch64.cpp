// The aarch64 build's tile kernel (tile_kernels.h): NEON, the baseline and the only one.
#include "tile_kernels.h"

namespace ssao::raster_detail {

SimdPath baseline_tile_path() {
    return SimdPath::neon;
}

BandKernel tile_kernel(SimdPath) {
    return band_neon;
}

void count_band_baseline(const BandJob& job, uint32_t* count, size_t stride) {
    count_band_neon(job, count, stride);
}

} // namespace ssao::raster_detail
