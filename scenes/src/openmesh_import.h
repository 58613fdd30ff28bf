// The only place OpenMesh is used: its importer builds the halfedge mesh (so vertex order,
// non-manifold vertex duplication and polygon triangulation are OpenMesh's), with its log
// streams captured instead of flooding stderr.
#pragma once

#include <filesystem>
#include <string>

#include "mesh_parsers.h"
#include "ssao/scenes/mesh.h"

namespace ssao::detail {

struct Imported {
    Mesh mesh;                // positions and indices; no normals
    size_t file_vertices = 0; // vertices [0, file_vertices) are the parsed ones, in order
    std::string openmesh_log; // what OpenMesh printed while importing
};

// Feeds `parsed` to OpenMesh's ImporterT in the order OpenMesh's readers do: all vertices, then
// each polygon with ImporterT::add_face.
Imported import_with_openmesh(const ParsedMesh& parsed);

} // namespace ssao::detail
