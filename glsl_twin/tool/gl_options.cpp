#include "gl_options.h"

#include "ssao/options/cli.h"

namespace ssao::glsl::cli {

void add_frame_options(CLI::App& app, FrameOptions& o) {
    options::add_size_options(app, o.width, o.height);
    options::add_ao_options(app, o.ao);
}

Camera frame_camera(const Scene& scene, const FrameOptions& o) {
    Camera c = scene.camera;
    if (o.width) c.width = o.width;
    if (o.height) c.height = o.height;
    validate_camera(c);
    return c;
}

SsaoParams frame_params(const Scene& scene, const FrameOptions& o) {
    return o.ao.for_scene(scene.mesh);
}

std::string sampling_text(const SsaoParams& p) {
    if (p.method == AoMethod::seed)
        return std::string("seed, ") + std::to_string(p.sampling.samples) + " samples";
    return std::string("horizon, ") + std::to_string(p.horizon.slices) + " slices x " +
           std::to_string(p.horizon.steps) + " steps, " +
           (p.horizon.spacing_power == 2 ? "quadratic" : "linear") + " spacing";
}

} // namespace ssao::glsl::cli
