// STL, binary and ascii. Binary when the size is exactly 84 + 50 * (the header's triangle count),
// as OpenMesh decides; otherwise it must be ascii. Facet normals are not used.
#include <cfloat>
#include <cmath>
#include <cstring>
#include <map>

#include "mesh_parsers.h"
#include "text_io.h"

namespace ssao::detail {

namespace {

// OpenMesh's STLReader merges equal corners through a map with this comparison (its CmpVec with
// eps = FLT_MIN); using the same one gives the same shared vertices in the same order.
struct CmpVec {
    bool operator()(const glm::vec3& a, const glm::vec3& b) const {
        const float eps = FLT_MIN;
        if (std::fabs(a.x - b.x) <= eps) {
            if (std::fabs(a.y - b.y) <= eps) return a.z < b.z - eps;
            return a.y < b.y - eps;
        }
        return a.x < b.x - eps;
    }
};

class Merger {
  public:
    explicit Merger(ParsedMesh& out) : out_(out) {}
    void triangle(const glm::vec3 (&v)[3]) {
        uint32_t idx[3];
        for (int i = 0; i < 3; ++i) {
            const auto it = map_.find(v[i]);
            if (it != map_.end()) {
                idx[i] = it->second;
            } else {
                idx[i] = static_cast<uint32_t>(out_.positions.size());
                out_.positions.push_back(v[i]);
                map_.emplace(v[i], idx[i]);
            }
        }
        // OpenMesh skips triangles whose corners merged.
        if (idx[0] == idx[1] || idx[0] == idx[2] || idx[1] == idx[2]) {
            ++out_.faces_dropped;
            return;
        }
        out_.polygon_indices.insert(out_.polygon_indices.end(), idx, idx + 3);
        out_.end_polygon();
    }

  private:
    ParsedMesh& out_;
    std::map<glm::vec3, uint32_t, CmpVec> map_;
};

uint32_t read_u32_le(const char* p) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(p[i]);
    return v;
}

float read_f32_le(const char* p) {
    const uint32_t bits = read_u32_le(p);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

ParsedMesh parse_binary(const std::string& file, std::string_view b, size_t n) {
    ParsedMesh out;
    out.polygon_indices.reserve(3 * n);
    out.polygon_starts.reserve(n + 1);
    Merger merger(out);
    for (size_t t = 0; t < n; ++t) {
        const char* p = b.data() + 84 + 50 * t + 12; // after the facet normal
        glm::vec3 v[3];
        for (int i = 0; i < 3; ++i) {
            v[i] = glm::vec3(read_f32_le(p), read_f32_le(p + 4), read_f32_le(p + 8));
            p += 12;
            if (!std::isfinite(v[i].x) || !std::isfinite(v[i].y) || !std::isfinite(v[i].z))
                fail(file, "binary STL triangle " + std::to_string(t) + ": vertex " +
                               std::to_string(i) + " is not finite");
        }
        merger.triangle(v);
    }
    return out;
}

bool iequals(std::string_view a, const char* b) {
    const size_t n = std::strlen(b);
    if (a.size() != n) return false;
    for (size_t i = 0; i < n; ++i) {
        char c = a[i];
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        if (c != b[i]) return false;
    }
    return true;
}

class AsciiStl {
  public:
    AsciiStl(const std::string& file, std::string_view text) : file_(file), s_(text) {}

    ParsedMesh parse() {
        ParsedMesh out;
        Merger merger(out);
        skip_space();
        while (pos_ < s_.size()) {
            expect("solid");
            skip_line(); // the solid's name
            size_t facets = 0;
            for (;;) {
                const std::string_view kw = token("'facet' or 'endsolid'");
                if (iequals(kw, "endsolid")) break;
                if (!iequals(kw, "facet"))
                    error("expected 'facet' or 'endsolid', found " + quote_token(kw));
                expect("normal");
                for (int i = 0; i < 3; ++i) number(false); // facet normals are not used
                expect("outer");
                expect("loop");
                glm::vec3 v[3];
                for (auto& p : v) {
                    expect("vertex");
                    p.x = number(true);
                    p.y = number(true);
                    p.z = number(true);
                }
                expect("endloop");
                expect("endfacet");
                merger.triangle(v);
                ++facets;
            }
            skip_line(); // the name after endsolid
            skip_space();
        }
        return out;
    }

  private:
    [[noreturn]] void error(const std::string& m) const {
        fail_at_line(file_, line_, "ascii STL: " + m);
    }
    void skip_space() {
        while (pos_ < s_.size() && is_space(s_[pos_])) line_ += s_[pos_++] == '\n';
    }
    void skip_line() {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    }
    std::string_view token(const char* expected) {
        skip_space();
        if (pos_ >= s_.size()) {
            line_ = last_line_;
            error(std::string("unexpected end of file, expected ") + expected + " (truncated?)");
        }
        last_line_ = line_;
        const size_t start = pos_;
        while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
        return s_.substr(start, pos_ - start);
    }
    void expect(const char* keyword) {
        const std::string_view t = token(keyword);
        if (!iequals(t, keyword))
            error(std::string("expected '") + keyword + "', found " + quote_token(t));
    }
    float number(bool need_finite) {
        const std::string_view t = token("a number");
        float f;
        if (!parse_float(t, f)) error(quote_token(t) + " is not a number");
        if (need_finite && !std::isfinite(f))
            error("vertex coordinate " + quote_token(t) + " is not finite");
        return f;
    }

    const std::string& file_;
    std::string_view s_;
    size_t pos_ = 0;
    size_t line_ = 1;
    size_t last_line_ = 1; // of the last token, for end-of-file messages
};

} // namespace

ParsedMesh parse_stl(const std::string& file, std::string_view bytes) {
    if (bytes.size() >= 84) {
        const size_t n = read_u32_le(bytes.data() + 80);
        if (84 + 50 * static_cast<unsigned long long>(n) == bytes.size())
            return parse_binary(file, bytes, n);
    }
    const std::string_view start = trim(bytes.substr(0, 512));
    if (start.size() < 5 || !iequals(start.substr(0, 5), "solid")) {
        if (bytes.size() < 84)
            fail(file, "not an STL file: too short for binary STL and not ascii (no 'solid')");
        const unsigned long long n = read_u32_le(bytes.data() + 80);
        fail(file, "not an STL file: as binary STL its header claims " + std::to_string(n) +
                       " triangles (" + std::to_string(84 + 50 * n) + " bytes) but the file has " +
                       std::to_string(bytes.size()) +
                       " bytes (truncated?), and it does not start with 'solid' (ascii)");
    }
    require_text(file, bytes, "ascii STL");
    return AsciiStl(file, bytes).parse();
}

} // namespace ssao::detail
