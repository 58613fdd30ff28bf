// The only place OpenMesh is used: its importer builds the halfedge mesh (so vertex order,
// non-manifold vertex duplication and polygon triangulation are OpenMesh's), with its log
// streams captured instead of flooding stderr.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mesh_parsers.h"
#include "ssao/scenes/mesh.h"

namespace ssao::detail {

struct Imported {
    Mesh mesh;                // positions and indices; no normals
    size_t file_vertices = 0; // vertices [0, file_vertices) are the parsed ones, in order
    // One per entry of mesh.indices: the polygon corner it comes from, as an index into
    // ParsedMesh::polygon_indices (a vertex OpenMesh duplicated stands for the corner it copies).
    std::vector<size_t> corners;
    std::string openmesh_log; // what OpenMesh printed while importing
};

// Feeds `parsed` to OpenMesh's ImporterT in the order OpenMesh's readers do: all vertices, then
// each polygon with ImporterT::add_face, noting which polygon corner each new face's corners are.
// `file` is only used in messages.
Imported import_with_openmesh(const std::string& file, const ParsedMesh& parsed);

} // namespace ssao::detail
