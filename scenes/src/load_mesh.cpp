// load_mesh: read the file once, parse it strictly, build it through OpenMesh's importer, then
// settle the normals.
#include <algorithm>
#include <cctype>
#include <limits>

#include "mesh_parsers.h"
#include "openmesh_import.h"
#include "ssao/scenes/scene.h"
#include "text_io.h"
#include "vector_math.h"

namespace ssao {

namespace {

using Parser = detail::ParsedMesh (*)(const std::string&, std::string_view);

Parser parser_for(const std::filesystem::path& path, const std::string& name) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".obj") return detail::parse_obj;
    if (ext == ".ply") return detail::parse_ply;
    if (ext == ".off") return detail::parse_off;
    if (ext == ".stl") return detail::parse_stl;
    detail::fail(name, "unsupported mesh format " + detail::quote_token(ext) +
                           " (expected .obj, .ply, .off or .stl)");
}

std::string first_line(const std::string& s) {
    const size_t nl = s.find('\n');
    return s.substr(0, nl == std::string::npos ? s.size() : nl);
}

} // namespace

Mesh load_mesh(const std::filesystem::path& path, LoadStats* stats) {
    const std::string name = detail::display_name(path);
    const Parser parse = parser_for(path, name);
    const std::string bytes = detail::read_file_bytes(path, detail::kMaxMeshFileBytes);
    const detail::ParsedMesh parsed = parse(name, bytes);
    if (parsed.polygon_count() == 0)
        detail::fail(name, parsed.faces_dropped > 0
                               ? "no usable faces (all " + std::to_string(parsed.faces_dropped) +
                                     " repeat a vertex)"
                               : "no faces: the mesh is empty");
    detail::Imported imported = detail::import_with_openmesh(parsed);
    Mesh& mesh = imported.mesh;
    if (mesh.indices.empty()) // not expected after validation; OpenMesh's log may say why
        detail::fail(name, "OpenMesh kept no triangles: " + first_line(imported.openmesh_log));

    size_t replaced = 0;
    if (!parsed.normals.empty()) {
        std::vector<glm::vec3> fallback;
        mesh.normals.resize(mesh.positions.size());
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            // OpenMesh's duplicates of non-manifold vertices carry no file normal.
            const bool from_file = v < imported.file_vertices &&
                                   detail::normalized(parsed.normals[v], mesh.normals[v]);
            if (from_file) continue;
            if (fallback.empty()) fallback = area_weighted_normals(mesh);
            mesh.normals[v] = fallback[v];
            ++replaced;
        }
    } else {
        mesh.normals = area_weighted_normals(mesh);
    }

    if (stats) {
        stats->vertices = mesh.positions.size();
        stats->triangles = mesh.triangle_count();
        stats->file_normals = !parsed.normals.empty();
        stats->normals_replaced = replaced;
        stats->file_vertices = imported.file_vertices;
        stats->faces_dropped = parsed.faces_dropped;
    }
    return std::move(imported.mesh);
}

} // namespace ssao
