// The tools' JSON output (`ssao render --json`, `ssao bench --json`) through nlohmann-json: keys in
// the order they are set, and numbers whose text reads back as the value the tool means.
#pragma once

#include <charconv>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace ssao::cli {

using Json = nlohmann::ordered_json;

// A float as the JSON carries it: the double of its shortest decimal form (0.45, not
// 0.44999998807907104), which reads back as the same float.
inline double json_float(float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    double d = 0;
    std::from_chars(buf, r.ptr, d);
    return d;
}

// `v` rounded to `decimals` decimals as printf's %.*f rounds it, read back: the value a reader of
// a text with that many decimals gets (the JSON then prints it without trailing zeros).
inline double json_fixed(double v, int decimals) {
    char buf[64];
    const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    double d = 0;
    std::from_chars(buf, buf + n, d);
    return d;
}

// The text of `j`: two-space indentation; bytes that are not UTF-8 (in a file name) replaced by
// U+FFFD instead of failing.
inline std::string json_text(const Json& j) {
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

} // namespace ssao::cli
