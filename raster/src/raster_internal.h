// Data shared by the rasterizer's front end and its per-instruction-set tile kernels
// (band_kernel.inl, compiled once per ISA). Plain structs and constants only: the kernel
// translation units are built with their own -m flags, so nothing here may define an inline
// function that the linker could merge across them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ssao::raster_detail {

constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixel = int64_t(1) << kSubpixelBits;
constexpr uint32_t kNoRecord = 0xffffffffu;
// Triangles whose snapped vertices span at most this many pixels in x and in y may take the small-
// triangle path: their edge functions over a 64-pixel window stay below 2^30, exact in int32.
constexpr int kSmallExtent = 64;
// The most rows a tile may have: the kernel computes the span bounds of all of a triangle's rows in
// a tile at once, into arrays of this size.
constexpr int kMaxRows = 16;

// What scan conversion needs of a triangle (88 bytes): snapped counter-clockwise vertices, the fill
// rule, the pixel bounding box and the depth plane. Window depth is a plane through the unsnapped
// vertices, z = z0 + dzdx (x - x0) + dzdy (y - y0): snapping moves a vertex by up to 1/512 pixel,
// which on a steep plane near the horizon would shift depth by several float ulps.
struct ScanTri {
    int32_t x[3], y[3];         // window position in 1/256 pixel (|v| < 2^25 inside the guard band)
    int32_t bx0, bx1, by0, by1; // pixel bounding box, inclusive, clamped to the viewport
    uint32_t bias;              // bit i: edge i (opposite vertex i) is not top-left, so exclusive
    uint32_t small;             // 1: vertex extent at most kSmallExtent pixels (band_scan.inl)
    double z0, x0, y0, dzdx, dzdy;
};

// What the normal resolve needs of a triangle (48 bytes): the eye normal divided by clip w is
// affine in window space (perspective-correct interpolation), q(x, y) = q0 + dqdx (x - x0) + dqdy
// (y - y0), and the common factor 1 / sum(l_i / w_i) cancels when the result is normalized.
struct NormalPlane {
    float x0, y0;
    float q0[3], dqdx[3], dqdy[3];
    uint32_t prim; // input triangle
};

// One set-up chunk's triangles binned to tiles, in submission order. An entry below `ntri` is an
// input triangle index (its ScanTri is BandJob::tris[entry], its record the entry itself); an entry
// e >= ntri is overflow[e - ntri], a piece of a clipped triangle, with record e + overflow_base.
struct ChunkBins {
    const uint32_t* start; // ntiles + 1 offsets into entries
    const uint32_t* entries;
    const ScanTri* overflow;
    uint32_t overflow_base;
};

// One tile: clear it, scan-convert its triangles into depth and the visibility buffer (records in
// prim_id), then resolve records into eye normals and input triangle indices.
struct BandJob {
    int width, height;
    size_t stride; // elements per row, a multiple of 16, the same for every plane
    int tile, tx0, ty0, tx1, ty1;
    const ChunkBins* chunks;
    int nchunks;
    const ScanTri* tris; // indexed by input triangle; only the binned ones are initialized
    uint32_t ntri;
    const NormalPlane* normals;          // by record < ntri
    const NormalPlane* overflow_normals; // by record - ntri
    float* depth;
    uint32_t* prim;
    float *nx, *ny, *nz;
    // Profiling (RasterParams::profile): when not null, the nanoseconds the tile spent clearing,
    // scan-converting and resolving are added to [0], [1], [2].
    int64_t* phase_ns;
};

// The profile's clock (monotonic, ns), defined in rasterizer.cpp: one function for every kernel.
int64_t profile_clock_ns();

// The tile kernel per instruction set: band_sse41.cpp, band_avx2.cpp, band_avx512.cpp in x86-64
// builds, band_neon.cpp in aarch64 builds (tile_kernels.h picks among those of the build).
void band_sse41(const BandJob& job);
void band_avx2(const BandJob& job);
void band_avx512(const BandJob& job);
void band_neon(const BandJob& job);
// count_coverage's tile: adds 1 to count[y * stride + x] for each triangle covering pixel (x, y)
// of the tile in front of the far plane (the same spans as band_*, no depth test). One per
// architecture, in its baseline kernel's file.
void count_band_sse41(const BandJob& job, uint32_t* count, size_t stride);
void count_band_neon(const BandJob& job, uint32_t* count, size_t stride);

} // namespace ssao::raster_detail
