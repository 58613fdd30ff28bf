#include "cli_args.h"

#include <charconv>
#include <cmath>

#include "ssao/scenes/mesh.h"

namespace ssao::cli {

int parse_int(const std::string& option, const std::string& text, int lo, int hi) {
    long long v = 0;
    const char* end = text.data() + text.size();
    auto r = std::from_chars(text.data(), end, v);
    if (text.empty() || r.ec != std::errc() || r.ptr != end)
        throw Error(option + ": '" + text + "' is not an integer");
    if (v < lo || v > hi)
        throw Error(option + ": " + text + " is out of range " + std::to_string(lo) + ".." +
                    std::to_string(hi));
    return int(v);
}

float parse_float(const std::string& option, const std::string& text, float lo, float hi) {
    float v = 0;
    const char* end = text.data() + text.size();
    auto r = std::from_chars(text.data(), end, v);
    if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        throw Error(option + ": '" + text + "' is not a finite number");
    if (v < lo || v > hi)
        throw Error(option + ": " + text + " is out of range " + std::to_string(lo) + ".." +
                    std::to_string(hi));
    return v;
}

Args::Args(int argc, char** argv, int first) {
    for (int k = first; k < argc; ++k) args_.emplace_back(argv[k]);
}

const std::string& Args::value(const std::string& option) {
    if (done()) throw Error(option + " needs a value");
    return next();
}

} // namespace ssao::cli
