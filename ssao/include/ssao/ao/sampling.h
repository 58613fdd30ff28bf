// The sample kernel and the tiled random-vector texture, from a seed through our own PRNG.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "ssao/core/random.h"

namespace ssao {

// N vectors in the unit hemisphere z > 0 (or the whole ball), denser near the centre: point i is
// drawn uniformly in the unit ball by rejection, then scaled by lerp(0.1, 1, (i/N)^2).
std::vector<glm::vec3> make_sample_kernel(int samples, bool hemisphere, uint64_t seed);

// noise_size^2 random unit vectors, row-major, row 0 at the bottom. Hemisphere mode: in the xy
// plane (rotation of the kernel about the normal); sphere mode: on the unit sphere (reflection
// plane).
std::vector<glm::vec3> make_noise_texture(int noise_size, bool hemisphere, uint64_t seed);

} // namespace ssao
