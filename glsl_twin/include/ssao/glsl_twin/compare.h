// How far the GLSL twin's frame is from ours: coverage (which triangle each pixel shows), depth,
// normals and AO, as numbers a test can bound and a table can print.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ssao/raster/rasterizer.h"

namespace ssao::glsl {

// |a - b| over a set of pixels.
struct DiffStats {
    size_t count = 0;   // pixels compared
    size_t nonzero = 0; // pixels whose values differ at all (bit patterns, so -0 != +0)
    double max = 0, p999 = 0, mean = 0; // p999: the 99.9th percentile (nearest rank)
};

struct CoverageStats {
    size_t pixels = 0;
    // Pixels where the two disagree on the visible triangle (or background), split by where they
    // are: on an edge (a prim-id change between the pixel and one of its 4 neighbours, in either
    // image) or in the interior of a triangle in both images.
    size_t mismatched = 0, edge = 0, interior = 0;
    size_t background_ours_only = 0, background_gl_only = 0; // of `mismatched`
    double fraction() const { return pixels ? double(mismatched) / double(pixels) : 0.0; }
};

struct Equivalence {
    CoverageStats coverage;
    DiffStats depth;             // where both show the same triangle
    uint32_t depth_max_ulps = 0; // the same, in units in the last place of float
    DiffStats normal;            // largest component difference, where both show the same triangle
    DiffStats ao_raw, ao;        // every pixel
};

// Statistics of |a - b| over the pixels where `mask` (if given) is non-zero.
DiffStats diff_stats(const FloatPlane& a, const FloatPlane& b,
                     const Plane<uint32_t>* mask = nullptr);

CoverageStats compare_coverage(const Plane<uint32_t>& ours, const Plane<uint32_t>& gl);

// Everything, ours first. Sizes must match (throws ssao::Error).
Equivalence compare_frames(const GBuffer& ours, const FloatPlane& ours_ao_raw,
                           const FloatPlane& ours_ao, const GBuffer& gl,
                           const FloatPlane& gl_ao_raw, const FloatPlane& gl_ao);

} // namespace ssao::glsl
