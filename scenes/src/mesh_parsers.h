// The per-format parsers: each turns a file's bytes into the exact sequence of vertices and
// polygons that OpenMesh's own reader for that format hands to its importer, having rejected
// anything malformed with a message naming the file and line or element.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace ssao::detail {

// Marks a corner that the file gives no normal (ParsedMesh::corner_normals).
constexpr uint32_t kNoNormal = 0xffffffffu;

struct ParsedMesh {
    std::vector<glm::vec3> positions; // file order; all finite
    // The file's normals, empty when it has none; values as read (any length, possibly
    // non-finite). Per vertex (PLY, OFF): one per position, and every corner of vertex v has
    // normals[v]. Per corner (OBJ): the vn lines in file order, and corner_normals[i] is the
    // index of the normal of corner polygon_indices[i], or kNoNormal.
    std::vector<glm::vec3> normals;
    bool normals_per_corner = false;
    std::vector<uint32_t> corner_normals; // per corner only: one per entry of polygon_indices
    // Polygons, in file order, as OpenMesh's reader would pass them to ImporterT::add_face:
    // at least 3 distinct in-range indices each.
    std::vector<uint32_t> polygon_indices;
    std::vector<size_t> polygon_starts; // polygon i is [starts[i], starts[i + 1])
    size_t faces_dropped = 0;           // faces the reader skips for repeated vertices

    ParsedMesh() { polygon_starts.push_back(0); }
    bool has_normals() const { return !normals.empty(); }
    size_t polygon_count() const { return polygon_starts.size() - 1; }
    void end_polygon() { polygon_starts.push_back(polygon_indices.size()); }
};

// Whether indices[0, n) repeat a value (OpenMesh's importer then refuses the face).
bool has_repeated(const uint32_t* indices, size_t n);
// Removes later repeats from polygon_indices[first, end), keeping first occurrences in order
// (OpenMesh's OBJReader does this before adding a face). `parallel`, when given, has one entry per
// entry of polygon_indices and loses the same entries.
void remove_repeated(std::vector<uint32_t>& polygon_indices, size_t first,
                     std::vector<uint32_t>* parallel = nullptr);

// `file` is only used in messages.
ParsedMesh parse_obj(const std::string& file, std::string_view text);
ParsedMesh parse_ply(const std::string& file, std::string_view bytes);
ParsedMesh parse_off(const std::string& file, std::string_view text);
ParsedMesh parse_stl(const std::string& file, std::string_view bytes);

// Largest vertex count accepted: OpenMesh's handles are int, and its non-manifold fix-up may add
// three vertices per triangle.
constexpr size_t kMaxVertices = size_t(1) << 29;

} // namespace ssao::detail
