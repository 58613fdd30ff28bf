// Stanford PLY bodies, ascii and binary (both byte orders); the header was checked against the
// file size before (ply_header.cpp), so nothing here reserves more than the file can hold.
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh_parsers.h"
#include "ply_format.h"
#include "text_io.h"

namespace ssao::detail {

namespace {

using namespace ply;

// Values of one body, ascii or binary, read one at a time.
class BinaryBody {
  public:
    BinaryBody(const std::string& file, std::string_view b, size_t pos, bool big)
        : file_(file), b_(b), pos_(pos), big_(big) {}

    [[noreturn]] void error(const char* element, unsigned long long entry,
                            const std::string& m) const {
        fail(file_, std::string("PLY ") + element + " " + std::to_string(entry) + ": " + m);
    }

    double value(Type t, const char* element, unsigned long long entry) {
        const size_t n = type_size(t);
        if (b_.size() - pos_ < n) error(element, entry, "unexpected end of file (truncated?)");
        unsigned long long raw = 0;
        for (size_t i = 0; i < n; ++i) {
            const unsigned char c = static_cast<unsigned char>(b_[pos_ + (big_ ? i : n - 1 - i)]);
            raw = raw << 8 | c;
        }
        pos_ += n;
        switch (t) {
        case Type::i8:
            return static_cast<int8_t>(raw);
        case Type::u8:
            return static_cast<uint8_t>(raw);
        case Type::i16:
            return static_cast<int16_t>(raw);
        case Type::u16:
            return static_cast<uint16_t>(raw);
        case Type::i32:
            return static_cast<int32_t>(raw);
        case Type::u32:
            return static_cast<uint32_t>(raw);
        case Type::f32: {
            const uint32_t bits = static_cast<uint32_t>(raw);
            float f;
            std::memcpy(&f, &bits, 4);
            return f;
        }
        case Type::f64: {
            double d;
            std::memcpy(&d, &raw, 8);
            return d;
        }
        }
        return 0.0;
    }
    // Coordinates as OpenMesh converts them: the stored value rounded to float.
    float real(Type t, const char* element, unsigned long long entry) {
        return static_cast<float>(value(t, element, entry));
    }
    long long integer(Type t, const char* element, unsigned long long entry) {
        return static_cast<long long>(value(t, element, entry)); // integer types only: exact
    }
    bool list_fits(unsigned long long count, Type t) const {
        return count <= (b_.size() - pos_) / type_size(t);
    }
    void finish() const {
        if (pos_ != b_.size())
            fail(file_, "PLY: " + std::to_string(b_.size() - pos_) +
                            " unexpected bytes after the last element");
    }

  private:
    const std::string& file_;
    std::string_view b_;
    size_t pos_;
    bool big_;
};

class AsciiBody {
  public:
    AsciiBody(const std::string& file, std::string_view b, size_t pos, size_t line)
        : file_(file), b_(b), pos_(pos), line_(line), last_line_(line) {}

    std::string_view token(const char* element, unsigned long long entry) {
        while (pos_ < b_.size() && is_space(b_[pos_])) line_ += b_[pos_++] == '\n';
        if (pos_ >= b_.size()) {
            line_ = last_line_;
            error(element, entry, "unexpected end of file (truncated?)");
        }
        last_line_ = line_;
        const size_t start = pos_;
        while (pos_ < b_.size() && !is_space(b_[pos_])) ++pos_;
        return b_.substr(start, pos_ - start);
    }
    [[noreturn]] void error(const char* element, unsigned long long entry,
                            const std::string& m) const {
        fail_at_line(file_, line_,
                     std::string("PLY ") + element + " " + std::to_string(entry) + ": " + m);
    }
    double value(Type t, const char* element, unsigned long long entry) {
        const std::string_view tok = token(element, entry);
        if (is_integer(t)) {
            long long v;
            if (!parse_int64(tok, v))
                error(element, entry, quote_token(tok) + " is not an integer");
            return static_cast<double>(v);
        }
        double d;
        if (!parse_double(tok, d)) error(element, entry, quote_token(tok) + " is not a number");
        return d;
    }
    // Read straight into a float, as OpenMesh's `stream >> float` does (no double rounding).
    float real(Type, const char* element, unsigned long long entry) {
        const std::string_view tok = token(element, entry);
        float f;
        if (!parse_float(tok, f)) error(element, entry, quote_token(tok) + " is not a number");
        return f;
    }
    long long integer(Type, const char* element, unsigned long long entry) {
        const std::string_view tok = token(element, entry);
        long long v;
        if (!parse_int64(tok, v)) error(element, entry, quote_token(tok) + " is not an integer");
        return v;
    }
    bool list_fits(unsigned long long count, Type) const { return count <= b_.size() - pos_; }
    void finish() {
        while (pos_ < b_.size() && is_space(b_[pos_])) line_ += b_[pos_++] == '\n';
        if (pos_ != b_.size())
            fail_at_line(file_, line_, "PLY: unexpected data after the last element");
    }

  private:
    const std::string& file_;
    std::string_view b_;
    size_t pos_;
    size_t line_;
    size_t last_line_ = 0; // of the last token, for end-of-file messages
};

template <class Body> ParsedMesh read_body(const Header& h, Body& body) {
    ParsedMesh out;
    const Element& ve = h.elements[h.vertex];
    out.positions.reserve(ve.count);
    if (h.has_normals) out.normals.reserve(ve.count);
    if (h.face >= 0) out.polygon_starts.reserve(h.elements[h.face].count + 1);
    for (size_t ei = 0; ei < h.elements.size(); ++ei) {
        const Element& e = h.elements[ei];
        const bool is_vertex = static_cast<int>(ei) == h.vertex;
        const bool is_face = static_cast<int>(ei) == h.face;
        const char* what = e.name.c_str();
        for (unsigned long long i = 0; i < e.count; ++i) {
            glm::vec3 p(0.0f), n(0.0f);
            for (const Property& prop : e.properties) {
                if (prop.is_list) {
                    const long long count = body.integer(prop.count_type, what, i);
                    if (count < 0 ||
                        !body.list_fits(static_cast<unsigned long long>(count), prop.type))
                        body.error(what, i,
                                   "list length " + std::to_string(count) +
                                       " is impossible here (truncated or corrupt)");
                    if (prop.role != Role::indices || !is_face) {
                        for (long long k = 0; k < count; ++k) body.value(prop.type, what, i);
                        continue;
                    }
                    if (count < 3)
                        body.error(what, i,
                                   "has " + std::to_string(count) +
                                       " vertices; at least 3 are needed");
                    const size_t first = out.polygon_indices.size();
                    for (long long k = 0; k < count; ++k) {
                        const long long idx = body.integer(prop.type, what, i);
                        if (idx < 0 || static_cast<unsigned long long>(idx) >= ve.count)
                            body.error(what, i,
                                       "vertex index " + std::to_string(idx) +
                                           " is out of range (the file has " +
                                           std::to_string(ve.count) + " vertices)");
                        out.polygon_indices.push_back(static_cast<uint32_t>(idx));
                    }
                    // OpenMesh's importer refuses faces that repeat a vertex.
                    if (has_repeated(out.polygon_indices.data() + first,
                                     out.polygon_indices.size() - first)) {
                        out.polygon_indices.resize(first);
                        ++out.faces_dropped;
                    } else {
                        out.end_polygon();
                    }
                    continue;
                }
                if (!is_vertex || prop.role == Role::other) {
                    body.value(prop.type, what, i);
                    continue;
                }
                const float f = body.real(prop.type, what, i);
                switch (prop.role) {
                case Role::x:
                    p.x = f;
                    break;
                case Role::y:
                    p.y = f;
                    break;
                case Role::z:
                    p.z = f;
                    break;
                case Role::nx:
                    n.x = f;
                    break;
                case Role::ny:
                    n.y = f;
                    break;
                case Role::nz:
                    n.z = f;
                    break;
                default:
                    break;
                }
            }
            if (is_vertex) {
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                    body.error(what, i, "position is not finite");
                out.positions.push_back(p);
                if (h.has_normals) out.normals.push_back(n);
            }
        }
    }
    body.finish();
    return out;
}

} // namespace

ParsedMesh parse_ply(const std::string& file, std::string_view bytes) {
    const Header h = parse_header(file, bytes);
    if (h.format == Format::ascii) {
        require_text(file, bytes, "ascii PLY");
        size_t header_lines = 0;
        for (size_t i = 0; i < h.body_offset; ++i) header_lines += bytes[i] == '\n';
        AsciiBody body(file, bytes, h.body_offset, header_lines + 1);
        return read_body(h, body);
    }
    BinaryBody body(file, bytes, h.body_offset, h.format == Format::big);
    return read_body(h, body);
}

} // namespace ssao::detail
