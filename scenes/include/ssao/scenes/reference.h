// OpenMesh's own reader, unvalidated: the oracle that pins load_mesh's vertex and face order to
// OpenMesh's. For tests and diagnostics only; never call it on untrusted files (OpenMesh reserves
// memory from header counts and reads malformed input silently).
#pragma once

#include <filesystem>

#include "ssao/scenes/mesh.h"

namespace ssao {

// OpenMesh::IO::read_mesh into TriMesh_ArrayKernelT<> with vertex normals requested: positions,
// indices, and the vertex normals exactly as OpenMesh stored them (not normalized) when the file
// has normals. Its log output is suppressed. Throws ssao::Error when read_mesh returns false.
Mesh read_mesh_with_openmesh(const std::filesystem::path& path);

} // namespace ssao
