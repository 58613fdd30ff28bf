#include "ssao/ao/pipeline.h"

#include <chrono>

namespace ssao {

namespace {
double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}
} // namespace

bool FrameHashes::operator==(const FrameHashes& o) const {
    return depth == o.depth && normal == o.normal && prim_id == o.prim_id && ao_raw == o.ao_raw &&
           ao == o.ao;
}

Frame render_frame(const Mesh& mesh, const Camera& camera, const SsaoParams& params, SimdPath path,
                   int threads) {
    Frame f;
    SsaoWorkspace ws;
    render_frame(mesh, camera, params, path, threads, f, ws);
    return f;
}

void render_frame(const Mesh& mesh, const Camera& camera, const SsaoParams& params, SimdPath path,
                  int threads, Frame& f, SsaoWorkspace& ws) {
    validate_camera(camera);
    validate(params);
    f.path = resolve_simd_path(path);
    const glm::mat4 view = view_matrix(camera), proj = projection_matrix(camera);
    RasterParams rp;
    rp.width = camera.width;
    rp.height = camera.height;
    rp.threads = threads;
    rp.path = f.path; // one ISA for the whole frame (scalar: the rasterizer's SSE4.1 baseline)
    const double t0 = now_ms();
    rasterize(mesh, view, proj, rp, f.gbuffer);
    const double t1 = now_ms();
    const Projection p = make_projection(proj);
    compute_ao(f.gbuffer, p, params, f.path, threads, f.ao_raw, ws);
    const double t2 = now_ms();
    blur_ao(f.ao_raw, f.gbuffer, p, params, f.path, threads, f.ao, ws);
    const double t3 = now_ms();
    f.raster_ms = t1 - t0;
    f.ssao_ms = t2 - t1;
    f.blur_ms = t3 - t2;
}

FrameHashes hash_frame(const Frame& f) {
    FrameHashes h;
    h.depth = hash_plane(f.gbuffer.depth);
    const FloatPlane* n[3] = {&f.gbuffer.nx, &f.gbuffer.ny, &f.gbuffer.nz};
    h.normal = hash_planes(n, 3);
    h.prim_id = hash_plane(f.gbuffer.prim_id);
    h.ao_raw = hash_plane(f.ao_raw);
    h.ao = hash_plane(f.ao);
    return h;
}

float default_radius(const Mesh& mesh) {
    return 0.03f * mesh_bounds(mesh).diagonal();
}

} // namespace ssao
