// What the GLSL twin's tests share: one GL context per test process, the shared meshes, and a
// G-buffer rendered by our rasterizer.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "ssao/ao/pipeline.h"
#include "ssao/glsl_twin/gl_renderer.h"
#include "ssao/scenes/scene.h"

namespace ssao::glsl::test {

// ../shared beside the checkout (CI lays it there); SSAO_SHARED_DIR in the environment overrides.
inline std::filesystem::path shared_view(const std::string& stem) {
    const char* env = std::getenv("SSAO_SHARED_DIR");
    return std::filesystem::path(env ? env : SSAO_SHARED_DIR) / "meshes" / (stem + ".view");
}

// Created on first use and kept for the process: contexts are slow to make, and ctest runs each
// test case in a process of its own anyway.
inline GlContext& context() {
    static GlContext c;
    return c;
}
inline GlRenderer& renderer() {
    static GlRenderer r(context());
    return r;
}

struct OurGBuffer {
    GBuffer g;
    Projection proj;
};
inline OurGBuffer our_gbuffer(const Mesh& mesh, const Camera& cam) {
    RasterParams rp;
    rp.width = cam.width;
    rp.height = cam.height;
    rp.threads = 2;
    const glm::mat4 p = projection_matrix(cam);
    return {rasterize(mesh, view_matrix(cam), p, rp), make_projection(p)};
}

inline Camera sized(Camera c, int w, int h) {
    c.width = w;
    c.height = h;
    return c;
}

} // namespace ssao::glsl::test
