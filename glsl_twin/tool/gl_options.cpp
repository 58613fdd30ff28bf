#include "gl_options.h"

#include <cstdio>

#include "ssao/ao/pipeline.h"

namespace ssao::glsl::cli {

using ssao::cli::parse_float;
using ssao::cli::parse_int;

bool parse_frame_option(ssao::cli::Args& a, const std::string& arg, FrameOptions& o) {
    // Ranges as in tool/render_command.cpp.
    if (arg == "--width")
        o.width = parse_int(arg, a.value(arg), 1, 65536);
    else if (arg == "--height")
        o.height = parse_int(arg, a.value(arg), 1, 65536);
    else if (arg == "--samples")
        o.params.sampling.samples = parse_int(arg, a.value(arg), 1, 4096);
    else if (arg == "--radius") {
        o.params.occlusion.radius = parse_float(arg, a.value(arg), 1e-30f, 1e30f);
        o.radius_set = true;
    } else if (arg == "--bias")
        o.params.occlusion.bias = parse_float(arg, a.value(arg), 0.0f, 0.999f);
    else if (arg == "--falloff")
        o.params.occlusion.falloff_power = parse_int(arg, a.value(arg), 0, 8);
    else if (arg == "--noise")
        o.params.sampling.noise_size = parse_int(arg, a.value(arg), 1, 64);
    else if (arg == "--seed")
        o.params.sampling.seed = uint64_t(parse_int(arg, a.value(arg), 0, 2147483647));
    else if (arg == "--no-hemisphere")
        o.params.sampling.hemisphere = false;
    else if (arg == "--blur")
        o.params.blur.mode = parse_blur_mode(a.value(arg));
    else if (arg == "--blur-size")
        o.params.blur.size = parse_int(arg, a.value(arg), 0, 64);
    else
        return false;
    return true;
}

void print_frame_options() {
    std::printf(
        "  --width W, --height H   override the file's image size\n"
        "  --samples N             SSAO samples per pixel, 1..4096 (default 16)\n"
        "  --radius R              eye-space radius (default: 3%% of the scene's bounding-box "
        "diagonal)\n"
        "  --bias B                depth bias as a fraction of R (default 0.02)\n"
        "  --falloff P             occluder weight (1 - d/R)^P, 0 = binary (default 1)\n"
        "  --noise N               random-vector tile size (default 4)\n"
        "  --seed S                kernel and noise seed (default 1)\n"
        "  --no-hemisphere         sphere kernel reflected by the random vector (no normals)\n"
        "  --blur none|box|depth   blur after SSAO (default box)\n"
        "  --blur-size N           blur box side (default: the noise size)\n");
}

Camera frame_camera(const Scene& scene, const FrameOptions& o) {
    Camera c = scene.camera;
    if (o.width) c.width = o.width;
    if (o.height) c.height = o.height;
    validate_camera(c);
    return c;
}

SsaoParams frame_params(const Scene& scene, const FrameOptions& o) {
    SsaoParams p = o.params;
    if (!o.radius_set) p.occlusion.radius = default_radius(scene.mesh);
    validate(p);
    return p;
}

} // namespace ssao::glsl::cli
