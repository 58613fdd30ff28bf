#include "ssao/ao/params.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "ssao/core/error.h"

namespace ssao {

namespace {
[[noreturn]] void bad(const char* name, const std::string& value, const char* range) {
    throw Error(std::string("SSAO parameter ") + name + " = " + value + " is out of range (" +
                range + ")");
}

std::string text(float v) { // shortest form that reads back as the same float
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    return buf;
}
std::string text(int v) {
    return std::to_string(v);
}
} // namespace

void validate(const SsaoParams& p) {
    if (p.method != AoMethod::seed && p.method != AoMethod::horizon)
        bad("method", text(int(p.method)), "seed or horizon");
    const OcclusionParams& o = p.occlusion;
    if (!std::isfinite(o.radius) || !(o.radius > 0.0f) || o.radius > 1e30f)
        bad("radius", text(o.radius), "finite, 0 < radius <= 1e30");
    if (!std::isfinite(o.bias) || o.bias < 0.0f || o.bias >= 1.0f)
        bad("bias", text(o.bias), "0 <= bias < 1, a fraction of the radius");
    if (o.falloff_power < 0 || o.falloff_power > 8)
        bad("falloff_power", text(o.falloff_power), "0..8");
    const SeedSampling& s = p.sampling;
    if (s.samples < 1 || s.samples > 4096) bad("samples", text(s.samples), "1..4096");
    if (s.noise_size < 1 || s.noise_size > 64) bad("noise_size", text(s.noise_size), "1..64");
    const HorizonSampling& h = p.horizon;
    if (h.slices < 1 || h.slices > 64) bad("horizon_slices", text(h.slices), "1..64");
    if (h.steps < 1 || h.steps > 64) bad("horizon_steps", text(h.steps), "1..64");
    if (h.spacing_power < 1 || h.spacing_power > 2)
        bad("horizon_spacing_power", text(h.spacing_power), "1..2");
    if (!std::isfinite(h.thickness) || h.thickness < 0.0f || h.thickness > 100.0f)
        bad("horizon_thickness", text(h.thickness), "0..100");
    if (!std::isfinite(h.lod_pixels) ||
        !(h.lod_pixels == 0.0f || (h.lod_pixels >= 1.0f && h.lod_pixels <= 4096.0f)))
        bad("horizon_lod_pixels", text(h.lod_pixels), "0 or 1..4096");
    if (h.resolution < 1 || h.resolution > 2)
        bad("horizon_resolution", text(h.resolution), "1 (every pixel) or 2 (2x2 blocks)");
    const BlurParams& b = p.blur;
    if (b.mode != BlurMode::none && b.mode != BlurMode::box && b.mode != BlurMode::depth &&
        b.mode != BlurMode::plane)
        bad("blur", text(int(b.mode)), "none, box, depth or plane");
    if (b.size < 0 || b.size > 64) bad("blur_size", text(b.size), "0..64");
    if (!std::isfinite(b.depth_tolerance) || !(b.depth_tolerance > 0.0f) ||
        b.depth_tolerance > 1e6f)
        bad("blur_depth_tolerance", text(b.depth_tolerance), "finite, 0 < tolerance <= 1e6");
    if (!std::isfinite(b.plane_tolerance) || !(b.plane_tolerance > 0.0f) ||
        b.plane_tolerance > 1e6f)
        bad("blur_plane_tolerance", text(b.plane_tolerance), "finite, 0 < tolerance <= 1e6");
}

int blur_footprint(const SsaoParams& p) {
    if (p.blur.size > 0) return p.blur.size;
    // The horizon method stratifies over 2 x 2 blocks: 3 x 3, the smallest centred footprint
    // that holds a whole block.
    return p.method == AoMethod::seed ? p.sampling.noise_size : 3;
}

const char* to_string(AoMethod method) {
    switch (method) {
    case AoMethod::seed:
        return "seed";
    case AoMethod::horizon:
        return "horizon";
    }
    return "?";
}

const char* to_string(BlurMode mode) {
    switch (mode) {
    case BlurMode::none:
        return "none";
    case BlurMode::box:
        return "box";
    case BlurMode::depth:
        return "depth";
    case BlurMode::plane:
        return "plane";
    }
    return "?";
}

AoMethod parse_ao_method(const std::string& text) {
    for (AoMethod m : {AoMethod::seed, AoMethod::horizon})
        if (text == to_string(m)) return m;
    throw Error("unknown method '" + text + "' (expected seed or horizon)");
}

BlurMode parse_blur_mode(const std::string& text) {
    for (BlurMode m : {BlurMode::none, BlurMode::box, BlurMode::depth, BlurMode::plane})
        if (text == to_string(m)) return m;
    throw Error("unknown blur '" + text + "' (expected none, box, depth or plane)");
}

} // namespace ssao
