#include "text_io.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>

#include "ssao/scenes/mesh.h"

namespace ssao::detail {

namespace fs = std::filesystem;

std::string display_name(const fs::path& path) {
    return path.string();
}

void fail(const std::string& file, const std::string& message) {
    throw Error(file + ": " + message);
}

void fail_at_line(const std::string& file, size_t line, const std::string& message) {
    throw Error(file + ":" + std::to_string(line) + ": " + message);
}

std::string read_file_bytes(const fs::path& path, std::uintmax_t max_bytes) {
    const std::string name = display_name(path);
    if (path.empty()) throw Error("empty file name");
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) fail(name, "no such file");
    if (ec) fail(name, "cannot access: " + ec.message());
    if (st.type() == fs::file_type::directory) fail(name, "is a directory, not a file");
    // FIFOs and devices could block forever or never end.
    if (st.type() != fs::file_type::regular) fail(name, "is not a regular file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) fail(name, "cannot get the file size: " + ec.message());
    if (size == 0) fail(name, "file is empty");
    if (size > max_bytes)
        fail(name, "file is too large (" + std::to_string(size) + " bytes; the limit is " +
                       std::to_string(max_bytes) + ")");

    std::ifstream in(path, std::ios::binary);
    if (!in) fail(name, std::string("cannot be opened for reading: ") + std::strerror(errno));
    std::string data(static_cast<size_t>(size), '\0');
    in.read(data.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uintmax_t>(in.gcount()) != size ||
        in.peek() != std::ifstream::traits_type::eof())
        fail(name, "could not read the whole file (did it change while being read?)");
    return data;
}

void require_text(const std::string& file, std::string_view text, const char* format) {
    const void* nul = std::memchr(text.data(), 0, text.size());
    if (nul) {
        const size_t offset = static_cast<size_t>(static_cast<const char*>(nul) - text.data());
        fail(file,
             "NUL byte at offset " + std::to_string(offset) + ": not a text " + format + " file");
    }
}

std::string_view trim(std::string_view s) {
    size_t b = 0, e = s.size();
    while (b < e && is_space(s[b])) ++b;
    while (e > b && is_space(s[e - 1])) --e;
    return s.substr(b, e - b);
}

bool LineReader::next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    const size_t next = end == std::string_view::npos ? text_.size() : end + 1;
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = next;
    ++line_;
    return true;
}

bool Tokens::next(std::string_view& token) {
    while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
    if (pos_ >= s_.size()) return false;
    const size_t start = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
    token = s_.substr(start, pos_ - start);
    return true;
}

bool Tokens::empty_rest() {
    while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
    return pos_ >= s_.size();
}

namespace {

bool is_digit(char c) {
    return c >= '0' && c <= '9';
}

// Strips one leading '+', which from_chars does not accept but strtod does.
bool strip_plus(std::string_view& token) {
    if (token.empty()) return false;
    if (token[0] == '+') {
        token.remove_prefix(1);
        if (token.empty() || token[0] == '+' || token[0] == '-') return false;
    }
    return true;
}

// Decimal exponent of the leading significant digit of a decimal number that from_chars
// accepted but found out of range: negative means it underflowed.
bool below_one(std::string_view s) {
    size_t i = 0;
    if (i < s.size() && s[i] == '-') ++i;
    long long int_digits = 0, frac_zeros = 0;
    bool nonzero = false;
    for (; i < s.size() && is_digit(s[i]); ++i)
        if (nonzero || s[i] != '0') nonzero = true, ++int_digits;
    if (i < s.size() && s[i] == '.')
        for (++i; i < s.size() && is_digit(s[i]); ++i)
            if (!nonzero) {
                if (s[i] == '0')
                    ++frac_zeros;
                else
                    nonzero = true;
            }
    long long exp = 0;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        bool neg = false;
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
        for (; i < s.size() && is_digit(s[i]); ++i)
            if (exp < 1000000000) exp = exp * 10 + (s[i] - '0');
        if (neg) exp = -exp;
    }
    const long long lead = int_digits > 0 ? int_digits - 1 + exp : exp - (frac_zeros + 1);
    return lead < 0;
}

template <class T> bool parse_real(std::string_view token, T& out) {
    if (!strip_plus(token)) return false;
    T value{};
    const char* first = token.data();
    const char* last = first + token.size();
    const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
    if (ptr != last) return false;
    if (ec == std::errc::result_out_of_range) {
        const bool neg = token[0] == '-';
        if (below_one(token))
            value = neg ? -T(0) : T(0);
        else
            value = neg ? -std::numeric_limits<T>::infinity() : std::numeric_limits<T>::infinity();
    } else if (ec != std::errc()) {
        return false;
    }
    out = value;
    return true;
}

template <class T> bool parse_integer(std::string_view token, T& out) {
    if (!strip_plus(token)) return false;
    T value{};
    const char* first = token.data();
    const char* last = first + token.size();
    const auto [ptr, ec] = std::from_chars(first, last, value, 10);
    if (ec != std::errc() || ptr != last) return false;
    out = value;
    return true;
}

} // namespace

bool parse_float(std::string_view token, float& out) {
    return parse_real(token, out);
}
bool parse_double(std::string_view token, double& out) {
    return parse_real(token, out);
}
bool parse_int64(std::string_view token, long long& out) {
    return parse_integer(token, out);
}
bool parse_uint64(std::string_view token, unsigned long long& out) {
    if (!token.empty() && token[0] == '-') return false; // from_chars would reject it anyway
    return parse_integer(token, out);
}

std::string quote_token(std::string_view token) {
    constexpr size_t kMax = 40;
    std::string out = "'";
    for (size_t i = 0; i < token.size() && i < kMax; ++i) {
        const unsigned char c = static_cast<unsigned char>(token[i]);
        out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    }
    if (token.size() > kMax) out += "...";
    return out + "'";
}

} // namespace ssao::detail
