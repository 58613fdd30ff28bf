// The horizon method's set-up: each pixel's surface as a screen-space plane of inverse eye distance
// (the plane fetch of the steps, the centre's normal), then rows of raw AO in parallel.
#include <cmath>
#include <vector>

#include "methods.h"
#include "ssao/core/parallel.h"

namespace ssao::detail {

namespace {
constexpr int kRowGrain = 4;

// The step of rd across a pixel from its neighbours: the one-sided difference of smaller magnitude
// (the other one may cross a depth edge), 0 with no foreground neighbour.
inline float pick_slope(bool has_lo, float lo, bool has_hi, float hi) {
    if (has_lo && has_hi) return std::fabs(lo) <= std::fabs(hi) ? lo : hi;
    return has_lo ? lo : has_hi ? hi : 0.0f;
}
} // namespace

void run_horizon_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& ws) {
    const GBuffer& g = in.gbuffer;
    const Projection& proj = in.projection;
    const int W = g.width(), H = g.height();
    FloatPlane& surface = ws.horizon.surface;
    surface.resize(4 * W, H);
    // rd of a pixel, computed once per row here; the texel keeps it beside its slopes, so the
    // centre, the fetches and the slopes agree bit for bit.
    const auto rd_row = [&](int y, float* r) {
        const float* d = g.depth.row(y);
        for (int x = 0; x < W; ++x)
            r[x] = d[x] < 1.0f ? inv_eye_distance_at_ndc_depth(d[x] * 2.0f - 1.0f, proj.inv_p32,
                                                               proj.p22_over_p32)
                               : 0.0f;
    };
    parallel_chunks(in.threads, H, 16, [&](int y0, int y1) {
        std::vector<float> rows(3 * size_t(W));
        float *below = rows.data(), *r = below + W, *above = r + W;
        for (int y = y0; y < y1; ++y) {
            rd_row(y, r);
            if (y > 0) rd_row(y - 1, below);
            if (y + 1 < H) rd_row(y + 1, above);
            float* texel = surface.row(y);
            for (int x = 0; x < W; ++x, texel += 4) {
                texel[0] = r[x];
                texel[3] = 0.0f;
                if (!(r[x] > 0.0f)) {
                    texel[1] = texel[2] = 0.0f;
                    continue;
                }
                const bool left = x > 0 && r[x - 1] > 0.0f, right = x + 1 < W && r[x + 1] > 0.0f;
                texel[1] = pick_slope(left, left ? r[x] - r[x - 1] : 0.0f, right,
                                      right ? r[x + 1] - r[x] : 0.0f);
                const bool down = y > 0 && below[x] > 0.0f, up = y + 1 < H && above[x] > 0.0f;
                texel[2] = pick_slope(down, down ? r[x] - below[x] : 0.0f, up,
                                      up ? above[x] - r[x] : 0.0f);
            }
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
    j.radius2 = op.radius * op.radius;
    j.bias_eye = op.bias * op.radius;
    j.falloff_power = op.falloff_power;
    const HorizonRowsFn rows = in.path.horizon_rows;
    parallel_chunks(in.threads, H, kRowGrain, [&](int y0, int y1) { rows(j, y0, y1); });
}

} // namespace ssao::detail
