#include "ssao/glsl_twin/measure.h"

#include "ssao/ao/pipeline.h"

namespace ssao::glsl {

TwinMeasurement measure_twin(GlRenderer& renderer, const Mesh& mesh, const Camera& camera,
                             const SsaoParams& params, int threads) {
    TwinMeasurement m;
    m.triangles = mesh.triangle_count();
    m.width = camera.width;
    m.height = camera.height;
    const Frame ours = render_frame(mesh, camera, params, SimdPath::automatic, threads);
    renderer.set_mesh(mesh);
    const GlFrame gl = renderer.render(camera, params);
    m.full = compare_frames(ours.gbuffer, ours.ao_raw, ours.ao, gl.gbuffer, gl.ao_raw, gl.ao);
    const Projection p = make_projection(projection_matrix(camera));
    m.ssao_on_our_gbuffer = diff_stats(ours.ao_raw, renderer.compute_ao(ours.gbuffer, p, params));
    m.blur_on_our_ao = diff_stats(ours.ao, renderer.blur_ao(ours.ao_raw, ours.gbuffer, p, params));
    return m;
}

} // namespace ssao::glsl
