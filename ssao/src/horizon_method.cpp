// The horizon method's set-up: each pixel's surface as a screen-space plane of inverse eye distance
// (the plane fetch of the steps, the centre's normal), then rows of raw AO in parallel.
#include "methods.h"
#include "ssao/core/parallel.h"
#include "surface.h"

namespace ssao::detail {

namespace {
constexpr int kRowGrain = 4;
} // namespace

void run_horizon_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& ws) {
    const GBuffer& g = in.gbuffer;
    const Projection& proj = in.projection;
    const int W = g.width(), H = g.height();
    FloatPlane& surface = ws.horizon.surface;
    surface.resize(4 * W, H);
    inverse_eye_distance_plane(g, proj, in.threads, ws.horizon.rd);
    for_each_slope_row(ws.horizon.rd, in.threads, [&](int y, const float* dx, const float* dy) {
        const float* rd = ws.horizon.rd.row(y);
        float* texel = surface.row(y);
        for (int x = 0; x < W; ++x, texel += 4) {
            texel[0] = rd[x];
            texel[1] = dx[x];
            texel[2] = dy[x];
            texel[3] = 0.0f;
        }
    });

    const OcclusionParams& op = in.params.occlusion;
    const HorizonSampling& hp = in.params.horizon;
    out.resize(W, H);
    HorizonJob j;
    j.stride = g.depth.stride();
    j.width = W;
    j.height = H;
    j.eye_inv_w = in.view.eye_inv_w.data();
    j.ndc_x_inv_p00 = in.view.ndc_x_inv_p00.data();
    j.surface = surface.data();
    j.surface_stride = surface.stride() / 4;
    j.out = out.data();
    j.slices = hp.slices;
    j.steps = hp.steps;
    j.inv_steps = 1.0f / float(hp.steps);
    j.quadratic_spacing = hp.spacing_power == 2;
    j.seed = uint32_t(hp.seed) ^ uint32_t(hp.seed >> 32);
    j.inv_p00 = proj.inv_p00;
    j.inv_p11 = proj.inv_p11;
    j.half_width_p00 = float(W) * proj.p00 * 0.5f;
    j.half_height_p11 = float(H) * proj.p11 * 0.5f;
    j.two_over_width = 2.0f / float(W);
    j.two_over_height = 2.0f / float(H);
    j.radius = op.radius;
    j.inv_radius = 1.0f / op.radius;
    j.bias_eye = op.bias * op.radius;
    j.thickness_eye = hp.thickness * op.radius;
    j.falloff_power = op.falloff_power;
    const HorizonRowsFn rows = in.path.horizon_rows;
    parallel_chunks(in.threads, H, kRowGrain, [&](int y0, int y1) { rows(j, y0, y1); });
}

} // namespace ssao::detail
