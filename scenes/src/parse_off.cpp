// Object File Format, ascii: [ST][C][N]OFF, counts, one vertex per line, one face per line.
// Binary OFF and the 4D/nD variants are refused.
#include <cmath>

#include "mesh_parsers.h"
#include "text_io.h"

namespace ssao::detail {

namespace {

class OffLines {
  public:
    OffLines(const std::string& file, std::string_view text) : file_(file), lines_(text) {}

    // The next line with content; '#' starts a comment (an extension OpenMesh lacks, harmless).
    bool next(std::string_view& line) {
        while (lines_.next(line)) {
            const size_t hash = line.find('#');
            if (hash != std::string_view::npos) line = line.substr(0, hash);
            line = trim(line);
            if (!line.empty()) return true;
        }
        return false;
    }
    void require(std::string_view& line, const std::string& what) {
        if (!next(line))
            fail(file_, "unexpected end of file while reading " + what + " (truncated?)");
    }
    [[noreturn]] void error(const std::string& m) const {
        fail_at_line(file_, lines_.line_number(), m);
    }
    size_t line_number() const { return lines_.line_number(); }
    size_t offset() const { return lines_.offset(); }

  private:
    const std::string& file_;
    LineReader lines_;
};

bool parse_magic(std::string_view magic, bool& normals) {
    if (magic.substr(0, 2) == "ST") magic.remove_prefix(2);
    if (magic.substr(0, 1) == "C") magic.remove_prefix(1);
    normals = magic.substr(0, 1) == "N";
    if (normals) magic.remove_prefix(1);
    return magic == "OFF";
}

} // namespace

ParsedMesh parse_off(const std::string& file, std::string_view text) {
    require_text(file, text, "OFF");
    OffLines lines(file, text);
    std::string_view line, token;
    lines.require(line, "the header");
    Tokens header(line);
    header.next(token);
    bool normals = false;
    if (!parse_magic(token, normals)) {
        if (token.find("OFF") != std::string_view::npos)
            lines.error("unsupported OFF variant " + quote_token(token) + " (only [ST][C][N]OFF)");
        lines.error("not an OFF file (the first word must be OFF)");
    }
    // Counts may follow the keyword on the same line.
    if (header.empty_rest()) lines.require(line, "the counts"), header = Tokens(line);
    unsigned long long counts[3] = {0, 0, 0};
    int n_counts = 0;
    while (header.next(token)) {
        if (token == "BINARY") lines.error("binary OFF files are not supported");
        if (n_counts == 3 || !parse_uint64(token, counts[n_counts++]))
            lines.error("expected '<vertices> <faces> [<edges>]' but found " + quote_token(token));
    }
    if (n_counts < 2) lines.error("expected '<vertices> <faces> [<edges>]'");
    const unsigned long long nv = counts[0], nf = counts[1];
    // A vertex line holds at least 3 numbers and a face line 4, each taking 2 bytes or more.
    const unsigned long long rest = text.size() - lines.offset() + 1;
    if (nv > kMaxVertices || nf > (1ull << 31) || nv > rest / 6 || nf > rest / 8 ||
        nv * 6 + nf * 8 > rest)
        lines.error("header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                    " faces, more than the " + std::to_string(rest) + " remaining bytes can hold");

    ParsedMesh out;
    out.positions.reserve(nv);
    if (normals) out.normals.reserve(nv);
    for (unsigned long long i = 0; i < nv; ++i) {
        lines.require(line, "vertex " + std::to_string(i));
        Tokens t(line);
        float v[6];
        const int need = normals ? 6 : 3;
        for (int k = 0; k < need; ++k) {
            if (!t.next(token))
                lines.error("vertex " + std::to_string(i) + " needs " + std::to_string(need) +
                            " numbers");
            if (!parse_float(token, v[k]))
                lines.error("vertex " + std::to_string(i) + ": " + quote_token(token) +
                            " is not a number");
            if (k < 3 && !std::isfinite(v[k]))
                lines.error("vertex " + std::to_string(i) + ": coordinate " + quote_token(token) +
                            " is not finite");
        }
        out.positions.emplace_back(v[0], v[1], v[2]);
        if (normals) out.normals.emplace_back(v[3], v[4], v[5]);
        // Colors and texture coordinates may follow; they are not used.
    }
    for (unsigned long long i = 0; i < nf; ++i) {
        lines.require(line, "face " + std::to_string(i));
        Tokens t(line);
        const std::string what = "face " + std::to_string(i);
        unsigned long long n = 0;
        if (!t.next(token) || !parse_uint64(token, n))
            lines.error(what + ": expected a vertex count, found " + quote_token(token));
        if (n < 3)
            lines.error(what + " has " + std::to_string(n) + " vertices; at least 3 are needed");
        if (n > line.size() / 2)
            lines.error(what + " claims " + std::to_string(n) +
                        " vertices but the line is too short");
        const size_t first = out.polygon_indices.size();
        for (unsigned long long k = 0; k < n; ++k) {
            unsigned long long idx;
            if (!t.next(token))
                lines.error(what + " lists fewer than " + std::to_string(n) + " vertices");
            if (!parse_uint64(token, idx))
                lines.error(what + ": vertex index " + quote_token(token) +
                            " is not a non-negative integer");
            if (idx >= nv)
                lines.error(what + ": vertex index " + std::to_string(idx) +
                            " is out of range (the file has " + std::to_string(nv) + " vertices)");
            out.polygon_indices.push_back(static_cast<uint32_t>(idx));
        }
        // Face colors may follow. Faces repeating a vertex are refused by OpenMesh's importer.
        if (has_repeated(out.polygon_indices.data() + first, n)) {
            out.polygon_indices.resize(first);
            ++out.faces_dropped;
        } else {
            out.end_polygon();
        }
    }
    if (lines.next(line))
        lines.error("unexpected data after the last face (the header's counts are too small?)");
    return out;
}

} // namespace ssao::detail
