// Every parameter of the AO methods and their blur, grouped by meaning: what every method shares,
// what one method alone reads, the blur, and the method selector.
#pragma once

#include <cstdint>
#include <string>

namespace ssao {

// The estimators. `seed`: the GLSL shader of the seed text, reproduced exactly. `horizon`: a
// horizon-based estimator (GTAO family) of the integral the ray-traced reference computes.
enum class AoMethod { seed, horizon };
enum class BlurMode { none, box, depth, plane };

// Defaults are documented here and in README.md ("The algorithm"). Golden tests and benchmarks set
// every field explicitly, so a change of default never changes their expectations.

// What every method shares: the occlusion it estimates.
struct OcclusionParams {
    // Eye-space sampling radius R in scene units, > 0 (the tool's default: ssao::default_radius).
    float radius = 0.5f;
    // Occluded only if the occluder is in front of the sample, and (with normals) above the
    // tangent plane, by bias * R; 0 <= bias < 1.
    float bias = 0.02f;
    // Occluder weight (1 - d / R)^p for d < R, 0 beyond; p in 0..8 (0 = binary).
    int falloff_power = 1;
};

// The seed method's sampling: a kernel of points around F, randomised by a tiled noise texture.
struct SeedSampling {
    // N kernel vectors per pixel, 1..4096. The default preset (8 samples, box blur, radius 3% of
    // the bounding-box diagonal) is the point of the measured speed/error front chosen for
    // interactive use: bench/results/README.md.
    int samples = 8;
    // Side of the tiled random-vector texture, 1..64.
    int noise_size = 4;
    // Kernel and noise come from this seed through our own PRNG (PCG32).
    uint64_t seed = 1;
    // Kernel rotated into the normal's hemisphere; false: a ball kernel reflected by the noise.
    bool hemisphere = true;
};

// The horizon method's sampling: slices about the view direction, steps along each side of a slice.
struct HorizonSampling {
    int slices = 2; // 1..64 directions per pixel (each a slice with two sides)
    int steps = 8;  // 1..64 depth fetches per side, spread over the radius projected to the screen
    // Step k of K lies at R ((k + jitter) / K)^spacing_power from the pixel, 1..2: 2 puts more
    // steps near F, where the falloff weighs occluders most.
    int spacing_power = 2;
    // Per-pixel slice rotation and step jitter come from an integer hash of the pixel and this
    // seed.
    uint64_t seed = 1;
    // Thickness of what the depth buffer shows, a fraction of R (0..100): a step's surface hides
    // only the directions that pass within this depth behind it, so rays can pass behind thin
    // objects. 0: everything behind the depth buffer is solid.
    float thickness = 0.0f;
    // Coarse fetches, 0 or 1..4096 pixels: a step this many pixels or more from the pixel fetches
    // level 1 of a pyramid of the surface planes (2x2 pixels a texel), twice as far level 2, and so
    // on up to level 5 (32x32), which keeps a large radius's fetches in cache. Each coarse texel
    // carries the plane of the nearest of its four children, so planes are fetched exactly at any
    // level. 0: every step fetches the full-resolution surface.
    float lod_pixels = 0.0f;
    // The grid the slices are marched on, 1 or 2: 2 runs them once per 2x2 block of pixels, at the
    // block's centre on the surface of its nearest pixel, and spreads the result to the block's
    // pixels by their planes (a quarter of the steps). 1: once per pixel.
    int resolution = 1;
};

struct BlurParams {
    BlurMode mode = BlurMode::box;
    // Side n of the footprint for both blurs, offsets -(n/2) .. n - 1 - n/2 (0 = the method's
    // noise period: noise_size for the seed method).
    int size = 0;
    // Depth-aware blur: taps whose eye distance differs from the centre's by more than this
    // fraction of it are not mixed.
    float depth_tolerance = 0.05f;
    // Plane-aware blur: a tap is mixed only if its inverse eye distance lies within this fraction
    // of the centre's on the centre's screen-space plane, extended to the tap (so neither depth
    // edges nor creases are crossed).
    float plane_tolerance = 0.003f;
};

struct SsaoParams {
    AoMethod method = AoMethod::seed;
    OcclusionParams occlusion;
    SeedSampling sampling;   // read by the seed method only
    HorizonSampling horizon; // read by the horizon method only
    BlurParams blur;
};

// Throws ssao::Error naming the first bad parameter (as the option tables spell it) and its range.
void validate(const SsaoParams& params);

// The footprint side the blur uses: blur.size, or the method's noise period when that is 0.
int blur_footprint(const SsaoParams& params);

const char* to_string(AoMethod method);
const char* to_string(BlurMode mode);
AoMethod parse_ao_method(const std::string& text); // throws ssao::Error
BlurMode parse_blur_mode(const std::string& text); // throws ssao::Error

} // namespace ssao
