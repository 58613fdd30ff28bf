#include "ssao/ao/sampling.h"

#include <cmath>

#include "ssao/core/error.h"

namespace ssao {

namespace {
constexpr uint64_t kKernelStream = 1, kNoiseStream = 2;

// Uniform in the unit ball (or the upper half ball) by rejection; never the centre itself.
glm::vec3 random_in_ball(Pcg32& rng, bool upper_half) {
    for (;;) {
        const float x = rng.next_unit() * 2.0f - 1.0f;
        const float y = rng.next_unit() * 2.0f - 1.0f;
        const float z = upper_half ? rng.next_unit() : rng.next_unit() * 2.0f - 1.0f;
        const float len2 = x * x + y * y + z * z;
        if (len2 <= 1.0f && len2 > 1e-6f) return {x, y, z};
    }
}
} // namespace

std::vector<glm::vec3> make_sample_kernel(int samples, bool hemisphere, uint64_t seed) {
    if (samples < 1 || samples > 65536) throw Error("sample kernel size must be in 1..65536");
    Pcg32 rng(seed, kKernelStream);
    std::vector<glm::vec3> kernel(static_cast<size_t>(samples));
    for (int i = 0; i < samples; ++i) {
        // Scale lerp(0.1, 1, t^2): more samples close to the pixel, where occluders matter most.
        const float t = float(i) / float(samples);
        const float scale = 0.1f + 0.9f * (t * t);
        kernel[size_t(i)] = random_in_ball(rng, hemisphere) * scale;
    }
    return kernel;
}

std::vector<glm::vec3> make_noise_texture(int noise_size, bool hemisphere, uint64_t seed) {
    if (noise_size < 1 || noise_size > 64) throw Error("noise texture size must be in 1..64");
    Pcg32 rng(seed, kNoiseStream);
    std::vector<glm::vec3> noise(static_cast<size_t>(noise_size * noise_size));
    for (glm::vec3& v : noise) {
        for (;;) {
            const float x = rng.next_unit() * 2.0f - 1.0f;
            const float y = rng.next_unit() * 2.0f - 1.0f;
            const float z = hemisphere ? 0.0f : rng.next_unit() * 2.0f - 1.0f;
            const float len2 = x * x + y * y + z * z;
            // Rejection keeps the direction uniform; the lower bound keeps the normalization exact
            // enough.
            if (len2 <= 1.0f && len2 > 1e-4f) {
                const float inv_len = 1.0f / std::sqrt(len2);
                v = glm::vec3(x * inv_len, y * inv_len, z * inv_len);
                break;
            }
        }
    }
    return noise;
}

} // namespace ssao
