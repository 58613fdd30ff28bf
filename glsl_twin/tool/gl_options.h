// The options ssao_gl shares with `ssao render` (image size and every AO parameter, from the one
// table of ssao/options/ao_options.h), so one command line means the same frame on both sides.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "ssao/options/ao_options.h"
#include "ssao/scenes/scene.h"

namespace ssao::glsl::cli {

struct FrameOptions {
    int width = 0, height = 0; // 0: from the file
    options::AoOptions ao;
};

// Registers --width, --height and the AO options.
void add_frame_options(CLI::App& app, FrameOptions& o);

// The scene's camera with the size override, and the parameters with the default radius of
// `ssao render` (3% of the bounding-box diagonal) unless one was given; both validated.
Camera frame_camera(const Scene& scene, const FrameOptions& o);
SsaoParams frame_params(const Scene& scene, const FrameOptions& o);

// The method and its sampling in words: "seed, 16 samples", "horizon, 2 slices x 8 steps,
// quadratic spacing".
std::string sampling_text(const SsaoParams& params);

} // namespace ssao::glsl::cli
