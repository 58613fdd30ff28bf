// load_mesh: read the file once, parse it strictly, build it through OpenMesh's importer, then
// settle the normals.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "mesh_parsers.h"
#include "openmesh_import.h"
#include "ssao/core/random.h"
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

// The bits of a normal: corners of one vertex share it when these are equal.
struct NormalKey {
    uint32_t x, y, z;
    bool operator==(const NormalKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

uint32_t float_bits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

NormalKey key_of(const glm::vec3& n) {
    return {float_bits(n.x), float_bits(n.y), float_bits(n.z)};
}

// The file's normal of polygon corner `corner` (an index into polygon_indices); NaN for none.
glm::vec3 corner_normal(const detail::ParsedMesh& parsed, size_t corner) {
    if (!parsed.normals_per_corner) return parsed.normals[parsed.polygon_indices[corner]];
    const uint32_t n = parsed.corner_normals[corner];
    return n == detail::kNoNormal ? glm::vec3(std::numeric_limits<float>::quiet_NaN())
                                  : parsed.normals[n];
}

struct CopyKey {
    uint32_t vertex;
    NormalKey normal;
    bool operator==(const CopyKey& o) const { return vertex == o.vertex && normal == o.normal; }
};

struct CopyKeyHash {
    size_t operator()(const CopyKey& k) const {
        const uint64_t a = (uint64_t(k.vertex) << 32) | k.normal.x;
        const uint64_t b = (uint64_t(k.normal.y) << 32) | k.normal.z;
        return static_cast<size_t>(mix64(a ^ mix64(b)));
    }
};

struct SettledNormals {
    size_t replaced = 0; // vertices made for corners without a usable file normal
    size_t copies = 0;   // vertices appended for corners whose normal differs
};

// Gives every triangle corner the normal of the file corner it comes from, normalized; a corner
// without a usable one (missing, zero or non-finite) gets the repair normal, the area-weighted
// normal of its vertex in OpenMesh's mesh. A vertex whose corners' normals differ (bit for bit) is
// split: OpenMesh's vertex keeps the normal of its first corner in index order, and each further
// distinct normal gets a copy of the vertex, appended in the order in which their first corners
// come. A vertex that no triangle uses keeps its own file normal (PLY, OFF) or gets the repair
// normal.
SettledNormals settle_file_normals(const std::string& name, const detail::ParsedMesh& parsed,
                                   const detail::Imported& imported, Mesh& mesh) {
    const size_t n = mesh.positions.size();
    std::vector<glm::vec3> fallback; // computed on the mesh before any copy is added
    const auto repair = [&](size_t v) {
        if (fallback.empty()) fallback = area_weighted_normals(mesh);
        return fallback[v];
    };
    SettledNormals out;
    std::vector<glm::vec3> normals(n);
    std::vector<char> used(n, 0);
    std::vector<uint32_t> indices(mesh.indices.size());
    std::vector<uint32_t> copy_of; // the vertex each copy repeats
    std::vector<glm::vec3> copy_normals;
    std::unordered_map<CopyKey, uint32_t, CopyKeyHash> copies;
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
        const uint32_t v = mesh.indices[i];
        glm::vec3 normal;
        const bool repaired =
            !detail::normalized(corner_normal(parsed, imported.corners[i]), normal);
        if (repaired) normal = repair(v);
        indices[i] = v;
        if (!used[v]) {
            used[v] = 1;
            normals[v] = normal;
            out.replaced += repaired;
            continue;
        }
        const NormalKey key = key_of(normal);
        if (key == key_of(normals[v])) continue;
        const size_t next = n + copy_of.size();
        const auto found = copies.try_emplace(CopyKey{v, key}, static_cast<uint32_t>(next));
        if (found.second) {
            if (next >= std::numeric_limits<uint32_t>::max())
                detail::fail(name, "more than 2^32 - 1 vertices after splitting vertices whose "
                                   "corners have different normals");
            copy_of.push_back(v);
            copy_normals.push_back(normal);
            out.replaced += repaired;
        }
        indices[i] = found.first->second;
    }
    for (size_t v = 0; v < n; ++v) {
        if (used[v]) continue;
        const bool own = !parsed.normals_per_corner && v < imported.file_vertices &&
                         detail::normalized(parsed.normals[v], normals[v]);
        if (!own) normals[v] = repair(v);
        out.replaced += !own;
    }
    out.copies = copy_of.size();
    mesh.positions.resize(n + copy_of.size());
    for (size_t c = 0; c < copy_of.size(); ++c) mesh.positions[n + c] = mesh.positions[copy_of[c]];
    normals.insert(normals.end(), copy_normals.begin(), copy_normals.end());
    mesh.normals = std::move(normals);
    mesh.indices = std::move(indices);
    return out;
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
    detail::Imported imported = detail::import_with_openmesh(name, parsed);
    Mesh& mesh = imported.mesh;
    if (mesh.indices.empty()) // not expected after validation; OpenMesh's log may say why
        detail::fail(name, "OpenMesh kept no triangles: " + first_line(imported.openmesh_log));

    SettledNormals settled;
    if (parsed.has_normals())
        settled = settle_file_normals(name, parsed, imported, mesh);
    else
        mesh.normals = area_weighted_normals(mesh);

    if (stats) {
        stats->vertices = mesh.positions.size();
        stats->triangles = mesh.triangle_count();
        stats->file_normals = parsed.has_normals();
        stats->normals_replaced = settled.replaced;
        stats->split_vertices = settled.copies;
        stats->file_vertices = imported.file_vertices;
        stats->faces_dropped = parsed.faces_dropped;
    }
    return std::move(imported.mesh);
}

} // namespace ssao
