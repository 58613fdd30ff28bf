// Wavefront OBJ: v, vn, vt and f lines; everything else (groups, materials, smoothing, lines,
// points) is ignored, as OpenMesh's OBJReader does.
#include <cmath>

#include "mesh_parsers.h"
#include "text_io.h"

namespace ssao::detail {

namespace {

struct Corner {
    int32_t v, t, n; // 0-based; t and n are -1 when absent
};

struct ObjState {
    explicit ObjState(const std::string& f) : file(f) {}

    const std::string& file;
    size_t line = 0;
    ParsedMesh out;
    size_t texcoord_count = 0;
    std::vector<Corner> corners;
    std::vector<size_t> face_starts{0};
    std::vector<size_t> face_lines;

    [[noreturn]] void error(const std::string& message) const { fail_at_line(file, line, message); }

    float number(Tokens& tokens, const char* what, bool need_finite) {
        std::string_view token;
        if (!tokens.next(token)) error(std::string(what) + " needs 3 numbers");
        float value;
        if (!parse_float(token, value))
            error(std::string(what) + ": " + quote_token(token) + " is not a number");
        if (need_finite && !std::isfinite(value))
            error(std::string(what) + ": " + quote_token(token) + " is not a finite float");
        return value;
    }

    // Resolves one index component: 1-based, or negative = relative to the elements defined so
    // far (OpenMesh's rule too). Positive indices are range-checked once the whole file is read.
    int32_t index(std::string_view part, size_t defined_so_far, const char* what) {
        long long value;
        if (!parse_int64(part, value))
            error(std::string(what) + " index " + quote_token(part) + " is not an integer");
        if (value == 0) error(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
        if (value < 0) {
            if (-value > static_cast<long long>(defined_so_far))
                error(std::string("relative ") + what + " index " + std::to_string(value) +
                      " refers before the first one (" + std::to_string(defined_so_far) +
                      " defined so far)");
            return static_cast<int32_t>(static_cast<long long>(defined_so_far) + value);
        }
        if (value > static_cast<long long>(kMaxVertices))
            error(std::string(what) + " index " + std::to_string(value) + " is out of range");
        return static_cast<int32_t>(value - 1);
    }

    void vertex(Tokens& tokens) {
        glm::vec3 p;
        p.x = number(tokens, "vertex", true);
        p.y = number(tokens, "vertex", true);
        p.z = number(tokens, "vertex", true);
        // Further numbers (w, or r g b) are ignored, as OpenMesh ignores them.
        if (out.positions.size() >= kMaxVertices) error("too many vertices");
        out.positions.push_back(p);
    }

    void normal(Tokens& tokens) {
        glm::vec3 n;
        n.x = number(tokens, "normal", false);
        n.y = number(tokens, "normal", false);
        n.z = number(tokens, "normal", false);
        out.normals.push_back(n); // non-finite ones are replaced later, not dropped
    }

    void face(Tokens& tokens) {
        std::string_view token;
        size_t count = 0;
        while (tokens.next(token)) {
            std::string_view parts[3];
            size_t n_parts = 0;
            size_t start = 0;
            for (;;) {
                const size_t slash = token.find('/', start);
                if (n_parts == 3)
                    error("face corner " + quote_token(token) + " has more than 3 parts");
                parts[n_parts++] =
                    token.substr(start, slash == std::string_view::npos ? std::string_view::npos
                                                                        : slash - start);
                if (slash == std::string_view::npos) break;
                start = slash + 1;
            }
            if (parts[0].empty())
                error("face corner " + quote_token(token) + " has no vertex index");
            Corner c{index(parts[0], out.positions.size(), "vertex"), -1, -1};
            if (n_parts > 1 && !parts[1].empty())
                c.t = index(parts[1], texcoord_count, "texture coordinate");
            if (n_parts > 2 && !parts[2].empty())
                c.n = index(parts[2], out.normals.size(), "normal");
            corners.push_back(c);
            ++count;
        }
        if (count < 3)
            error("face has " + std::to_string(count) + " vertices; at least 3 are needed");
        face_starts.push_back(corners.size());
        face_lines.push_back(line);
    }

    void check_ranges() {
        const auto check = [&](int32_t value, size_t defined, const char* what) {
            if (value >= 0 && static_cast<size_t>(value) >= defined)
                error(std::string(what) + " index " + std::to_string(value + 1) +
                      " is out of range: the file has " + std::to_string(defined));
        };
        for (size_t f = 0; f + 1 < face_starts.size(); ++f) {
            line = face_lines[f];
            for (size_t i = face_starts[f]; i < face_starts[f + 1]; ++i) {
                check(corners[i].v, out.positions.size(), "vertex");
                check(corners[i].t, texcoord_count, "texture coordinate");
                check(corners[i].n, out.normals.size(), "normal");
            }
        }
    }

    // Polygons as OpenMesh's OBJReader forms them: repeated vertices are removed from the face
    // (the first corner of a vertex stays) and it is added when 3 or more remain. Unlike that
    // reader, which assigns each corner's normal to its vertex (the last corner wins), every
    // kept corner keeps its own normal index; load_mesh gives each distinct normal of a vertex
    // its own copy of the vertex.
    void build_polygons() {
        const bool with_normals = !out.normals.empty();
        out.normals_per_corner = with_normals;
        for (size_t f = 0; f + 1 < face_starts.size(); ++f) {
            const size_t first = out.polygon_indices.size();
            for (size_t i = face_starts[f]; i < face_starts[f + 1]; ++i) {
                const Corner& c = corners[i];
                out.polygon_indices.push_back(static_cast<uint32_t>(c.v));
                if (with_normals)
                    out.corner_normals.push_back(c.n >= 0 ? static_cast<uint32_t>(c.n) : kNoNormal);
            }
            remove_repeated(out.polygon_indices, first,
                            with_normals ? &out.corner_normals : nullptr);
            if (out.polygon_indices.size() - first >= 3) {
                out.end_polygon();
            } else {
                out.polygon_indices.resize(first);
                if (with_normals) out.corner_normals.resize(first);
                ++out.faces_dropped;
            }
        }
    }
};

} // namespace

ParsedMesh parse_obj(const std::string& file, std::string_view text) {
    require_text(file, text, "OBJ");
    ObjState s(file);
    LineReader lines(text);
    std::string_view line;
    while (lines.next(line)) {
        s.line = lines.line_number();
        line = trim(line);
        if (line.empty() || line[0] == '#') continue;
        Tokens tokens(line);
        std::string_view keyword;
        tokens.next(keyword);
        if (keyword == "v")
            s.vertex(tokens);
        else if (keyword == "vn")
            s.normal(tokens);
        else if (keyword == "vt")
            ++s.texcoord_count; // texture coordinates are not used
        else if (keyword == "f")
            s.face(tokens);
    }
    s.check_ranges();
    s.build_polygons();
    return std::move(s.out);
}

} // namespace ssao::detail
