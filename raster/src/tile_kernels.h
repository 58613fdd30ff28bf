// The tile kernels of the target architecture. One definition per architecture, and only the
// target's is compiled (raster/CMakeLists.txt): tile_kernels_x86_64.cpp (the SSE4.1 baseline, AVX2,
// AVX-512) and tile_kernels_aarch64.cpp (NEON). Every kernel gives the same bits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster_internal.h"
#include "ssao/core/simd_path.h"

namespace ssao::raster_detail {

using BandKernel = void (*)(const BandJob&);

// The kernel every CPU of the architecture runs: what SimdPath::scalar and count_coverage use
// (the rasterizer has no scalar kernel).
SimdPath baseline_tile_path();
// The kernel of a path resolve_raster_path gave.
BandKernel tile_kernel(SimdPath path);
// count_coverage's tile, in the baseline kernel.
void count_band_baseline(const BandJob& job, uint32_t* count, size_t stride);

} // namespace ssao::raster_detail
