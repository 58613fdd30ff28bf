// Loading meshes, view files and scene files.
#pragma once

#include <filesystem>
#include <string>

#include "ssao/scenes/camera.h"
#include "ssao/scenes/mesh.h"

namespace ssao {

struct LoadStats {
    size_t vertices = 0;         // the mesh's: OpenMesh's (after its non-manifold duplication)
                                 // plus split_vertices
    size_t triangles = 0;        // after triangulating polygons
    bool file_normals = false;   // the file carried vertex normals
    size_t normals_replaced = 0; // vertices whose file normal is zero, non-finite or missing
    size_t file_vertices = 0;    // vertices as parsed (STL: after merging equal corners)
    size_t faces_dropped = 0;    // faces that repeat a vertex, skipped as OpenMesh skips them
    size_t split_vertices = 0;   // copies of vertices whose corners have different file normals
};

// Loads OBJ, PLY, OFF or STL (by extension, case-insensitive) through OpenMesh, after validating
// the file so that hostile input gets a clear ssao::Error naming the file (and line or element
// where the format allows) and bounded memory. Polygons are triangulated. Normals come from the
// file when present: every triangle corner gets the normal of its file corner (normalized; zero,
// non-finite or missing ones replaced by the area-weighted normal), and a vertex whose corners
// have different normals is split into one vertex per normal (docs/scene-format.md, "Normals").
// Otherwise they are area-weighted vertex normals.
Mesh load_mesh(const std::filesystem::path& path, LoadStats* stats = nullptr);

// A built-in procedural mesh by name ("plane", "box", "sphere", ...; see docs/scene-format.md).
Mesh builtin_mesh(const std::string& name);

// Everything a render needs: world-space triangles and a camera.
struct Scene {
    std::string name; // file stem, for default output names
    Mesh mesh;
    Camera camera;
};

// Reads a `.view` file (format: ../shared/meshes/VIEW_FORMAT.md) or a `.scene` file
// (docs/scene-format.md), chosen by extension. Paths inside are relative to the file.
Scene load_scene(const std::filesystem::path& path);

// The bundled default scene that needs no file at all.
Scene default_scene();

} // namespace ssao
