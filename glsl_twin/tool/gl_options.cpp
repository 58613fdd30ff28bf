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

} // namespace ssao::glsl::cli
