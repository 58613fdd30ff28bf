// Every parameter of the SSAO estimator and its blur, in one place.
#pragma once

#include <cstdint>
#include <string>

namespace ssao {

enum class BlurMode { none, box, depth };
enum class KernelPath { automatic, scalar, sse, avx2, avx512 };

struct SsaoParams {
    int samples = 16;    // N kernel vectors per pixel, [1, 4096]
    float radius = 0.5f; // eye-space sampling radius R (scene units), > 0
    float bias = 0.02f;  // occluded only if the occluder is this far in front, as a fraction of R
    int falloff_power =
        1;              // occluder weight (1 - d/R)^p for d < R, 0 beyond; p in [0, 8], 0 = binary
    int noise_size = 4; // side of the tiled random-vector texture, [1, 64]
    uint64_t seed = 1;  // kernel and noise come from this through our own PRNG
    bool hemisphere = true; // kernel turned into the normal's hemisphere (else a sphere, reflected)
    BlurMode blur = BlurMode::box;
    int blur_size =
        0; // box: side of the box (0 = noise_size); depth: taps each side (0 = noise_size)
    float blur_depth_tolerance = 0.05f; // depth blur: max relative eye-depth difference still mixed
};

// Throws ssao::Error naming the first bad parameter and the accepted range.
void validate(const SsaoParams& params);

const char* to_string(BlurMode mode);
const char* to_string(KernelPath path);
BlurMode parse_blur_mode(const std::string& text);     // throws ssao::Error
KernelPath parse_kernel_path(const std::string& text); // throws ssao::Error

} // namespace ssao
