// Small exact-order vector helpers shared by the scenes sources.
#pragma once

#include <cmath>

#include <glm/vec3.hpp>

namespace ssao::detail {

// (x, y, z) / |(x, y, z)| evaluated in double, rounded to float. False for zero or non-finite
// vectors. Float inputs can neither overflow nor underflow here.
inline bool normalized(double x, double y, double z, glm::vec3& out) {
    const double len2 = x * x + y * y + z * z;
    if (!(len2 > 0.0) || !std::isfinite(len2)) return false;
    const double len = std::sqrt(len2);
    out = glm::vec3(static_cast<float>(x / len), static_cast<float>(y / len),
                    static_cast<float>(z / len));
    return true;
}

inline bool normalized(const glm::vec3& v, glm::vec3& out) {
    return normalized(v.x, v.y, v.z, out);
}

} // namespace ssao::detail
