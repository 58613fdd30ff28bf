// Placing a mesh in a scene: scale, then rotate, then translate.
#pragma once

#include <glm/vec3.hpp>

#include "ssao/scenes/mesh.h"

namespace ssao::detail {

struct Transform {
    glm::dvec3 scale{1.0, 1.0, 1.0};
    glm::dvec3 axis{0.0, 1.0, 0.0}; // need not be unit length; nonzero
    double angle_deg = 0.0;         // right-handed about `axis`
    glm::dvec3 translate{0.0, 0.0, 0.0};
};

// Scale limits keep the inverse-transpose normal transform finite.
constexpr double kMinScale = 1e-6, kMaxScale = 1e6;

// sin and cos of an angle in degrees: reduced exactly to [-45, 45] degrees first, so multiples of
// 90 degrees give exact 0 and +-1.
void sincos_degrees(double degrees, double& s, double& c);

// p' = T + R (S p) in double, rounded to float; normals by the inverse transpose R S^-1,
// renormalized; a mirroring scale (negative determinant) reverses each triangle's winding so that
// the front side stays the side the normals point to. Throws ssao::Error if a result is not finite.
void apply_transform(Mesh& mesh, const Transform& t);

// Transforms `part` and appends it to `scene`.
void add_part(Mesh& scene, Mesh part, const Transform& t);

} // namespace ssao::detail
