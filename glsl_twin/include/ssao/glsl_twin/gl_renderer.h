// The pipeline of ssao::render_frame, on the GPU side: the shaders of ssao/glsl, run in the
// current GL context, with results read back into the CPU pipeline's buffer types (row 0 at the
// bottom, same conventions, same clear values).
#pragma once

#include <map>
#include <memory>

#include "ssao/ao/ssao.h"
#include "ssao/glsl_twin/context.h"
#include "ssao/scenes/camera.h"

namespace ssao::glsl {

// Each pass bounded by glFinish on both sides, so it is the time the work took, not its queueing.
struct GlTimings {
    double gbuffer_ms = 0, ssao_ms = 0, blur_ms = 0;
    double total() const { return gbuffer_ms + ssao_ms + blur_ms; }
};

struct GlFrame {
    GBuffer gbuffer;       // depth, normals, primitive IDs: as ssao::rasterize defines them
    FloatPlane ao_raw, ao; // as compute_ao and blur_ao define them
    GlTimings ms;
};

class GlRenderer {
  public:
    // Builds the programs that do not depend on the sample count. `context` must be current and
    // outlive the renderer.
    explicit GlRenderer(const GlContext& context);
    ~GlRenderer();
    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;

    // Uploads the mesh, validated as ssao::rasterize validates it (throws ssao::Error).
    void set_mesh(const Mesh& mesh);

    // G-buffer, SSAO and blur passes on the uploaded mesh, everything read back. Camera and
    // parameters are validated as render_frame validates them; sizes above the context's limit
    // are an error.
    GlFrame render(const Camera& camera, const SsaoParams& params);
    // The same passes without any read-back: what the race times.
    GlTimings render_timed(const Camera& camera, const SsaoParams& params);

    // The SSAO pass alone, on a G-buffer from elsewhere (ssao::rasterize), and the blur passes
    // alone, on AO from elsewhere: they compare the shaders with compute_ao / blur_ao on identical
    // input, free of any rasterization difference.
    FloatPlane compute_ao(const GBuffer& gbuffer, const Projection& projection,
                          const SsaoParams& params);
    FloatPlane blur_ao(const FloatPlane& ao, const GBuffer& gbuffer, const Projection& projection,
                       const SsaoParams& params);

  private:
    struct State;
    std::unique_ptr<State> s_;
};

} // namespace ssao::glsl
