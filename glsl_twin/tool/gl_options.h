// The options ssao_gl shares with `ssao render` (image size and every SSAO parameter), parsed the
// same way, so one command line means the same frame on both sides.
#pragma once

#include <string>

#include "cli_args.h"
#include "ssao/ao/params.h"
#include "ssao/scenes/scene.h"

namespace ssao::glsl::cli {

struct FrameOptions {
    int width = 0, height = 0; // 0: from the file
    bool radius_set = false;
    SsaoParams params;
};

// Consumes `arg` (and its value from `a`) if it is one of the shared options; false otherwise.
bool parse_frame_option(ssao::cli::Args& a, const std::string& arg, FrameOptions& o);
void print_frame_options();

// The scene's camera with the size override, and the parameters with the default radius of
// `ssao render` (3% of the bounding-box diagonal) unless one was given; both validated.
Camera frame_camera(const Scene& scene, const FrameOptions& o);
SsaoParams frame_params(const Scene& scene, const FrameOptions& o);

} // namespace ssao::glsl::cli
