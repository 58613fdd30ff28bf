// One scene rendered by both pipelines and compared: the unit of the docs table and the tests.
#pragma once

#include <string>

#include "ssao/glsl_twin/compare.h"
#include "ssao/glsl_twin/gl_renderer.h"

namespace ssao::glsl {

struct TwinMeasurement {
    size_t triangles = 0;
    int width = 0, height = 0;
    Equivalence full; // the whole frame: each side rasterizes its own G-buffer
    // The shaders on our own G-buffer (the SSAO pass) and on our own raw AO (the blur passes):
    // what the shaders contribute alone, without any rasterization difference.
    DiffStats ssao_on_our_gbuffer, blur_on_our_ao;
};

// Renders `mesh` with `camera` and `params` through ssao::render_frame (`threads` workers) and
// through `renderer` (its mesh is replaced), and compares.
TwinMeasurement measure_twin(GlRenderer& renderer, const Mesh& mesh, const Camera& camera,
                             const SsaoParams& params, int threads);

} // namespace ssao::glsl
