// What the SIMD paths export and receive: one table of row functions per path (PathFunctions), and
// the jobs they run on, plain pointers and numbers only. The ISA translation units (path_*.cpp) are
// compiled with -msse4.1 / -mavx2 / -mavx512f, so they must not instantiate inline code shared with
// the rest of the program (STL, glm): the linker could keep their copy for everyone.
//
// Adding a method: its job struct and row-function type here, one entry in PathFunctions, its
// reference (METHOD_reference.cpp) and SIMD twin (METHOD_simd.inl, included by every path_*.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ssao::detail {

// The seed method (seed_reference.cpp, seed_simd.inl).
struct SeedJob {
    // G-buffer, row 0 at the bottom, `stride` floats per row.
    const float* depth;
    const float *nx, *ny, *nz;
    size_t stride;
    int width, height;
    // 1 / (ndc_z inv_p32 + p22_over_p32) of every pixel, background included: exactly the value
    // reconstruct_eye_position computes from its depth (the eye distance -z).
    const float* eye_inv_w;
    float* out; // raw AO, same stride
    // Sample kernel, structure of arrays.
    const float *kx, *ky, *kz;
    int samples;
    // Noise texture, row-major, noise_size^2 entries.
    const float *rx, *ry, *rz;
    int noise_size;
    // The same texture repeated along the image's rows, so that a group of pixels loads its noise
    // vectors instead of looking them up lane by lane: for each noise row r, three rows of `stride`
    // floats (x, y, z) at noise_rows + 3 r stride, entry x = texture[r][x % noise_size].
    const float* noise_rows;
    // Step 1's per-column factor of the eye position, ndc_x(x) inv_p00 with ndc_x(x) =
    // ((x + 0.5) / width) 2 - 1, evaluated as the reference does (same bits), `stride` entries:
    // with eye_inv_w it turns the kernels' set-up of F into two multiplications, no division.
    const float* ndc_x_inv_p00;
    bool hemisphere;
    // Projection (see Projection in ssao.h).
    float p00, p11, inv_p00, inv_p11, inv_p32, p22_over_p32;
    float two_over_width, two_over_height; // texel centre -> NDC
    float radius, inv_radius, bias_eye;
    int falloff_power;
};

// The horizon method (horizon_reference.cpp, horizon_simd.inl).
struct HorizonJob {
    size_t stride; // floats per row of eye_inv_w and out
    int width, height;
    const float* eye_inv_w;     // eye distance -z per pixel (ViewSpace::eye_inv_w)
    const float* ndc_x_inv_p00; // per column (ViewSpace::ndc_x_inv_p00)
    const float* ndc_y_inv_p11; // per row, the same for rows
    // Each pixel's surface as a screen-space plane, one 16-byte texel per pixel at
    // surface + 4 (y surface_stride + x): rd = 1 / eye distance at the texel centre
    // (inv_eye_distance_at_ndc_depth of its depth, 0 for background), its steps per pixel in x
    // and y (the one-sided differences of smaller magnitude), and 0. rd is affine in screen space
    // on a planar surface, so this plane gives the steps' plane fetch and the centre's normal; one
    // texel is one load where three planes would be three.
    const float* surface;
    size_t surface_stride; // texels per row
    float* out;            // raw AO, `stride` floats per row
    int slices, steps;
    float inv_steps;        // 1 / steps
    bool quadratic_spacing; // steps at ((k + jitter) / K)^2 of the radius, else linear
    uint32_t seed;
    float inv_p00, inv_p11;
    float half_width_p00, half_height_p11; // W P00 / 2, H P11 / 2: pixels per unit at distance 1
    float two_over_width, two_over_height;
    float radius, inv_radius, bias_eye;
    float thickness_eye; // HorizonSampling::thickness * R, 0 = solid
    int falloff_power;
    // The surface pyramid (HorizonSampling::lod_pixels): levels 1..lod_levels follow level 0 in
    // `surface`, level l's first row at lod_base_row[l]; 0 levels = full resolution only.
    static constexpr int kMaxLod = 5;
    int lod_levels;
    float inv_lod_pixels;
    float lod_base_row[kMaxLod + 1];
    float lod_pyramid_rows; // 2 H' (padded_rows): lod_base_row[l] = 2 H' - 2 H' / 2^l, exact
};

struct BlurJob {
    // AO input and output. They may hold a band of rows only: image row y of `in` is at
    // in + (y - in_row0) stride, of `out` at out + (y - out_row0) stride.
    const float* in;
    float* out;
    int in_row0, out_row0;
    const float* depth; // eye distance -z (+inf for background), same stride
    size_t stride;
    int width, height;
    int lo, hi; // tap offsets lo..hi (lo <= 0 <= hi)
    bool depth_aware;
    float tolerance; // relative eye-distance difference still mixed
};

// The plane-aware blur, one 2D pass: a tap (dx, dy) in lo..hi of the centre is mixed if it is
// inside the image, foreground, and its rd is within tolerance * rd of the centre's plane
// rd + slope_x dx + slope_y dy. Background centres are copied.
struct PlaneBlurJob {
    const float* in; // raw AO
    float* out;
    size_t stride; // of every plane here
    int width, height;
    // rd = 1 / eye distance (0 for background, also in the row padding) and its slopes per pixel
    // (surface.h).
    const float *rd, *slope_x, *slope_y;
    int lo, hi;
    float tolerance;
};

// The horizon method's spread of a 2x2-block grid's AO to the image's pixels (spread_reference.cpp,
// spread_simd.inl): a foreground pixel mixes the four grid pixels around its centre with bilinear
// weights, keeping those whose plane predicts its rd within tolerance * rd; where none does, it
// takes the one that predicts it best. Background pixels and the row padding get 1.
struct SpreadJob {
    const float* rd; // the image's 1 / eye distance (0 for background, also in the row padding)
    float* out;      // AO, the same stride
    size_t stride;
    int width, height;
    // The grid (grid_width x grid_height): its AO, and its surface texels (rd, slope_x, slope_y
    // per grid pixel, 0; HorizonJob::surface's level 0), each with its own row stride in floats.
    const float* grid_ao;
    size_t grid_ao_stride;
    const float* grid_surface;
    size_t grid_surface_stride;
    int grid_width, grid_height;
    float tolerance;
};

// Rows [y0, y1) of raw AO.
// Columns [x0, x1) of rows [y0, y1): x0 and x1 multiples of kSeedColumnBlock or x1 the width, so
// that no SIMD group straddles two blocks (interleaved groups x lanes: at most 8 x 16).
constexpr int kSeedColumnBlock = 128;
using SeedRowsFn = void (*)(const SeedJob&, int x0, int x1, int y0, int y1);
// Columns [x0, x1) of rows [y0, y1), x0 and x1 as for SeedRowsFn.
using HorizonRowsFn = void (*)(const HorizonJob&, int x0, int x1, int y0, int y1);
// Horizontal pass over rows [y0, y1) from job.in to job.out, vertical pass likewise.
using BlurRowsFn = void (*)(const BlurJob&, int y0, int y1);
// Rows [y0, y1) of the plane-aware blur, job.in to job.out (whole images).
using PlaneBlurRowsFn = void (*)(const PlaneBlurJob&, int y0, int y1);
// Rows [y0, y1) of the image.
using SpreadRowsFn = void (*)(const SpreadJob&, int y0, int y1);

// Everything one SIMD path runs. Every path's table gives the scalar reference's bits.
struct PathFunctions {
    SeedRowsFn seed_rows;
    HorizonRowsFn horizon_rows;
    BlurRowsFn blur_h, blur_v;
    PlaneBlurRowsFn blur_plane;
    SpreadRowsFn spread_rows;
};
extern const PathFunctions kScalarFunctions; // path_scalar.cpp: the references
extern const PathFunctions kSse41Functions;  // path_sse41.cpp
extern const PathFunctions kAvx2Functions;   // path_avx2.cpp
extern const PathFunctions kAvx512Functions; // path_avx512.cpp
extern const PathFunctions kNeonFunctions;   // path_neon.cpp (aarch64; the three above: x86-64)

// The scalar references, the oracles of the SIMD twins.
void seed_rows_reference(const SeedJob&, int x0, int x1, int y0, int y1);
void horizon_rows_reference(const HorizonJob&, int x0, int x1, int y0, int y1);
void spread_rows_reference(const SpreadJob&, int y0, int y1);
void blur_h_reference(const BlurJob&, int y0, int y1);
void blur_v_reference(const BlurJob&, int y0, int y1);
void blur_plane_reference(const PlaneBlurJob&, int y0, int y1);
// One pixel of it: what the SIMD twins call where a footprint leaves the image on the left.
float plane_blur_pixel_reference(const PlaneBlurJob&, int x, int y);

// The eye distance -z_eye at NDC depth z: the w of P^-1 (x, y, z, 1) = (., ., -1, (z + P22) / P32)
// (Projection in view_space.h), as 1 / (z inv_p32 + p22_over_p32). The one place the formula is
// written: the view-space pre-pass evaluates it for every pixel, the references for each occluder.
// Its denominator, the inverse eye distance, is affine in NDC z and so in screen space on a plane.
static inline float inv_eye_distance_at_ndc_depth(float ndc_z, float inv_p32, float p22_over_p32) {
    return ndc_z * inv_p32 + p22_over_p32;
}
static inline float eye_w_at_ndc_depth(float ndc_z, float inv_p32, float p22_over_p32) {
    return 1.0f / inv_eye_distance_at_ndc_depth(ndc_z, inv_p32, p22_over_p32);
}

// The horizon method's per-pixel random numbers: a 32-bit integer hash (Wellons' lowbias32) of the
// pixel and the seed, in operations every SIMD path has (xor, logical shift, 32-bit multiply).
static inline uint32_t pixel_hash(uint32_t x, uint32_t y, uint32_t seed) {
    uint32_t h = (x * 0x9e3779b1u) ^ (y * 0x85ebca77u) ^ seed;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

} // namespace ssao::detail
