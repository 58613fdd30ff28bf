// Triangle meshes as flat arrays: what every later stage consumes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "ssao/core/error.h"

#if defined(GLM_FORCE_INTRINSICS) || defined(GLM_FORCE_SSE2) || defined(GLM_FORCE_AVX)
#error "GLM's SIMD mode changes rounding; this project needs GLM's plain scalar code"
#endif

namespace ssao {

// A triangle list in world space. `normals` is either empty (the rasterizer then writes face
// normals) or holds one unit normal per position.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<uint32_t> indices; // 3 per triangle, each < positions.size()

    size_t triangle_count() const { return indices.size() / 3; }
};

struct Bounds {
    glm::vec3 lo{0.0f}, hi{0.0f};
    bool empty = true;
    float diagonal() const; // length of hi - lo, 0 when empty
};

// Bounds of the referenced vertices.
Bounds mesh_bounds(const Mesh& mesh);

// Area-weighted vertex normals (the cross product of two edges is the area-weighted face normal).
// Vertices that touch only degenerate faces get (0, 0, 1).
std::vector<glm::vec3> area_weighted_normals(const Mesh& mesh);

// Appends `src` to `dst` (indices rebased). Both must agree on having normals, or the result drops
// them and recomputes later.
void append_mesh(Mesh& dst, const Mesh& src);

} // namespace ssao
