#include "ssao/ao/params.h"

#include <cmath>
#include <string>

#include "ssao/core/error.h"

namespace ssao {

namespace {
[[noreturn]] void bad(const std::string& name, const std::string& value, const char* range) {
    throw Error("SSAO parameter " + name + " = " + value + " is out of range (" + range + ")");
}
} // namespace

void validate(const SsaoParams& p) {
    if (p.samples < 1 || p.samples > 4096) bad("samples", std::to_string(p.samples), "1..4096");
    if (!std::isfinite(p.radius) || !(p.radius > 0.0f) || p.radius > 1e30f)
        bad("radius", std::to_string(p.radius), "finite, > 0");
    if (!std::isfinite(p.bias) || p.bias < 0.0f || p.bias >= 1.0f)
        bad("bias", std::to_string(p.bias), "0 <= bias < 1, a fraction of the radius");
    if (p.falloff_power < 0 || p.falloff_power > 8)
        bad("falloff_power", std::to_string(p.falloff_power), "0..8");
    if (p.noise_size < 1 || p.noise_size > 64)
        bad("noise_size", std::to_string(p.noise_size), "1..64");
    if (p.blur_size < 0 || p.blur_size > 64) bad("blur_size", std::to_string(p.blur_size), "0..64");
    if (!std::isfinite(p.blur_depth_tolerance) || !(p.blur_depth_tolerance > 0.0f) ||
        p.blur_depth_tolerance > 1e6f)
        bad("blur_depth_tolerance", std::to_string(p.blur_depth_tolerance), "finite, > 0");
    if (p.blur != BlurMode::none && p.blur != BlurMode::box && p.blur != BlurMode::depth)
        bad("blur", std::to_string(int(p.blur)), "none, box or depth");
}

const char* to_string(BlurMode mode) {
    switch (mode) {
    case BlurMode::none:
        return "none";
    case BlurMode::box:
        return "box";
    case BlurMode::depth:
        return "depth";
    }
    return "?";
}

BlurMode parse_blur_mode(const std::string& text) {
    for (BlurMode m : {BlurMode::none, BlurMode::box, BlurMode::depth})
        if (text == to_string(m)) return m;
    throw Error("unknown blur '" + text + "' (expected none, box or depth)");
}

} // namespace ssao
