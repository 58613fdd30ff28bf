// The procedural meshes behind builtin_mesh() ("builtin:NAME" in view and scene files) at any
// resolution, for programs that build scenes in code (the `ssao bench` workload). Built from
// + - * / and sqrt only, so their bits are the same on every machine.
#pragma once

#include "ssao/scenes/mesh.h"

namespace ssao {

// Square [-0.5, 0.5]^2 in xz at y = 0, n x n quads sharing vertices, facing +y; n in 1..4096
// ("plane" is n = 16).
Mesh grid_plane(int n);

// Icosahedron subdivided `levels` times onto the sphere of radius 0.5 (20 * 4^levels triangles),
// normals the unit directions, computed in double; levels in 0..8 ("sphere" is levels = 3).
Mesh icosphere(int levels);

} // namespace ssao
