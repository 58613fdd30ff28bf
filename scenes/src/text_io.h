// Internal helpers shared by the file readers: bounded file reading, error messages that name the
// file and line, and strict, locale-independent number parsing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace ssao::detail {

// Larger inputs are refused before anything is allocated for them.
constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t(1) << 30;
constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t(1) << 20;

// Reads a whole regular, non-empty file of at most `max_bytes`; anything else is an ssao::Error
// naming the file.
std::string read_file_bytes(const std::filesystem::path& path, std::uintmax_t max_bytes);

// The name used in messages: the path as the caller gave it.
std::string display_name(const std::filesystem::path& path);

[[noreturn]] void fail(const std::string& file, const std::string& message);
[[noreturn]] void fail_at_line(const std::string& file, size_t line, const std::string& message);

// Text formats must not contain NUL bytes; catches binary garbage early with a useful offset.
void require_text(const std::string& file, std::string_view text, const char* format);

// C-locale isspace.
inline bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

std::string_view trim(std::string_view s);

// Splits `text` into lines ('\n', an optional '\r' before it is dropped), numbered from 1.
class LineReader {
  public:
    explicit LineReader(std::string_view text) : text_(text) {}
    bool next(std::string_view& line);
    size_t line_number() const { return line_; }
    size_t offset() const { return pos_; } // byte offset after the current line

  private:
    std::string_view text_;
    size_t pos_ = 0;
    size_t line_ = 0;
};

// Whitespace-separated tokens of one line.
class Tokens {
  public:
    explicit Tokens(std::string_view s) : s_(s) {}
    bool next(std::string_view& token);
    bool empty_rest(); // only whitespace left

  private:
    std::string_view s_;
    size_t pos_ = 0;
};

// Whole-token parsers. Numbers are decimal with an optional sign and exponent; "inf" and "nan"
// parse to non-finite values, and magnitudes beyond the type's range give +-inf (below it, +-0),
// as strtof/strtod would, so callers decide what a non-finite value means.
bool parse_float(std::string_view token, float& out);
bool parse_double(std::string_view token, double& out);
bool parse_int64(std::string_view token, long long& out);
bool parse_uint64(std::string_view token, unsigned long long& out);

// Quotes a token for a message, shortened when long.
std::string quote_token(std::string_view token);

} // namespace ssao::detail
