// The PLY header: elements, properties, and a size check of the counts before any allocation.
#include "mesh_parsers.h"
#include "ply_format.h"
#include "text_io.h"

namespace ssao::detail::ply {

namespace {

bool parse_type(std::string_view name, Type& t) {
    static const struct {
        const char* name;
        Type type;
    } kNames[] = {{"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},
                  {"uint8", Type::u8},   {"short", Type::i16},   {"int16", Type::i16},
                  {"ushort", Type::u16}, {"uint16", Type::u16},  {"int", Type::i32},
                  {"int32", Type::i32},  {"uint", Type::u32},    {"uint32", Type::u32},
                  {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64},
                  {"float64", Type::f64}};
    for (const auto& n : kNames)
        if (name == n.name) return t = n.type, true;
    return false;
}

} // namespace

Header parse_header(const std::string& file, std::string_view bytes) {
    Header h;
    LineReader lines(bytes);
    std::string_view line;
    if (!lines.next(line) || trim(line) != "ply")
        fail(file, "not a PLY file (the first line must be 'ply')");
    bool have_format = false, ended = false;
    while (!ended && lines.next(line)) {
        const size_t ln = lines.line_number();
        const auto error = [&](const std::string& m) {
            fail_at_line(file, ln, "PLY header: " + m);
        };
        if (line.find('\0') != std::string_view::npos) error("NUL byte in the header");
        Tokens tokens(line);
        std::string_view kw;
        if (!tokens.next(kw)) continue;
        if (kw == "comment" || kw == "obj_info") continue;
        if (kw == "end_header") {
            ended = true;
        } else if (kw == "format") {
            std::string_view f, version;
            if (have_format) error("second 'format' line");
            if (!tokens.next(f) || !tokens.next(version) || !tokens.empty_rest())
                error("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
            if (f == "ascii")
                h.format = Format::ascii;
            else if (f == "binary_little_endian")
                h.format = Format::little;
            else if (f == "binary_big_endian")
                h.format = Format::big;
            else
                error("unknown format " + quote_token(f));
            if (version != "1.0") error("unsupported version " + quote_token(version));
            have_format = true;
        } else if (kw == "element") {
            std::string_view name, count;
            Element e;
            if (!tokens.next(name) || !tokens.next(count) || !tokens.empty_rest())
                error("expected 'element <name> <count>'");
            if (!parse_uint64(count, e.count))
                error("element count " + quote_token(count) + " is not a non-negative integer");
            for (const Element& other : h.elements)
                if (other.name == name) error("second element named " + quote_token(name));
            e.name = std::string(name);
            e.line = ln;
            if (name == "vertex") h.vertex = static_cast<int>(h.elements.size());
            if (name == "face") h.face = static_cast<int>(h.elements.size());
            h.elements.push_back(std::move(e));
        } else if (kw == "property") {
            if (h.elements.empty()) error("'property' before any 'element'");
            Property p;
            std::string_view t1, t2, name;
            if (!tokens.next(t1)) error("expected a property type");
            if (t1 == "list") {
                p.is_list = true;
                if (!tokens.next(t2) || !tokens.next(t1))
                    error("expected 'property list <count type> <item type> <name>'");
                if (!parse_type(t2, p.count_type) || !is_integer(p.count_type))
                    error("list count type " + quote_token(t2) + " is not an integer type");
            }
            if (!parse_type(t1, p.type)) error("unknown property type " + quote_token(t1));
            if (!tokens.next(name) || !tokens.empty_rest())
                error("expected 'property <type> <name>'");
            p.name = std::string(name);
            for (const Property& other : h.elements.back().properties)
                if (other.name == name) error("second property named " + quote_token(name));
            h.elements.back().properties.push_back(std::move(p));
        } else {
            error("unknown keyword " + quote_token(kw));
        }
    }
    if (!ended) fail(file, "PLY header has no 'end_header' line (truncated?)");
    if (!have_format) fail(file, "PLY header has no 'format' line");
    if (h.vertex < 0) fail(file, "PLY header declares no 'vertex' element");
    h.body_offset = lines.offset();

    int normals = 0;
    Element& v = h.elements[h.vertex];
    bool xyz[3] = {false, false, false};
    for (Property& p : v.properties) {
        static const char* kNames[] = {"x", "y", "z", "nx", "ny", "nz"};
        for (int i = 0; i < 6; ++i)
            if (p.name == kNames[i]) {
                if (p.is_list)
                    fail_at_line(file, v.line,
                                 "PLY vertex property " + p.name + " must not be a list");
                p.role = static_cast<Role>(static_cast<int>(Role::x) + i);
                if (i < 3)
                    xyz[i] = true;
                else
                    ++normals;
            }
    }
    if (!xyz[0] || !xyz[1] || !xyz[2])
        fail_at_line(file, v.line, "PLY vertex element needs properties x, y and z");
    if (normals != 0 && normals != 3)
        fail_at_line(file, v.line, "PLY vertex element has only some of nx, ny, nz");
    h.has_normals = normals == 3;
    if (v.count > kMaxVertices)
        fail_at_line(file, v.line,
                     "PLY header claims " + std::to_string(v.count) + " vertices; the limit is " +
                         std::to_string(kMaxVertices));

    if (h.face >= 0) {
        Element& f = h.elements[h.face];
        int found = 0;
        for (Property& p : f.properties)
            if (p.name == "vertex_indices" || p.name == "vertex_index") {
                if (!p.is_list || !is_integer(p.type))
                    fail_at_line(file, f.line,
                                 "PLY face property " + p.name + " must be a list of integers");
                p.role = Role::indices;
                ++found;
            }
        if (found != 1 && f.count > 0)
            fail_at_line(file, f.line, "PLY face element needs exactly one 'vertex_indices' list");
        if (f.count > (1ull << 31))
            fail_at_line(file, f.line, "PLY header claims " + std::to_string(f.count) + " faces");
    }

    // Each entry needs at least its fixed-size part in binary, and at least one digit plus a
    // separator per value in ascii: a bound checked before any allocation.
    const unsigned long long body = bytes.size() - h.body_offset;
    unsigned long long needed = 0;
    for (const Element& e : h.elements) {
        unsigned long long min_bytes = 0;
        for (const Property& p : e.properties)
            min_bytes +=
                h.format == Format::ascii ? 2 : type_size(p.is_list ? p.count_type : p.type);
        if (min_bytes == 0 || e.count == 0) continue;
        if (e.count > (body - needed) / min_bytes)
            fail_at_line(file, e.line,
                         "PLY header claims " + std::to_string(e.count) + " " + e.name +
                             " entries (at least " + std::to_string(min_bytes) +
                             " bytes each) but only " + std::to_string(body) +
                             " bytes follow the header (truncated or corrupt)");
        needed += e.count * min_bytes;
    }
    return h;
}

} // namespace ssao::detail::ply
