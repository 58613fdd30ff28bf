#include "ssao/ao/ssao.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dispatch.h"
#include "methods.h"
#include "ssao/core/parallel.h"
#include "surface.h"

namespace ssao {

namespace {
// Rows per band of the blur (at least): its slab (band + halo rows) and its input rows stay in L2.
constexpr int kBlurBand = 32;

void check_gbuffer(const GBuffer& g, const char* who) {
    const int w = g.depth.width(), h = g.depth.height();
    if (w < 1 || h < 1) throw Error(std::string(who) + ": empty G-buffer");
    for (const FloatPlane* p : {&g.nx, &g.ny, &g.nz})
        if (p->width() != w || p->height() != h)
            throw Error(std::string(who) + ": normal planes do not match the depth plane's size");
}
} // namespace

Projection make_projection(const glm::mat4& m) {
    const bool perspective = m[0][1] == 0 && m[0][2] == 0 && m[0][3] == 0 && m[1][0] == 0 &&
                             m[1][2] == 0 && m[1][3] == 0 && m[2][0] == 0 && m[2][1] == 0 &&
                             m[2][3] == -1.0f && m[3][0] == 0 && m[3][1] == 0 && m[3][3] == 0;
    if (!perspective || !(m[0][0] != 0) || !(m[1][1] != 0) || !(m[3][2] != 0) ||
        !std::isfinite(m[0][0]) || !std::isfinite(m[1][1]) || !std::isfinite(m[2][2]) ||
        !std::isfinite(m[3][2]))
        throw Error("SSAO needs a symmetric GL perspective projection (glm::perspective form)");
    // 0 < near < far exactly when P22 < -1 and P32 < 0, since near = P32 / (P22 - 1) and
    // far = P32 / (P22 + 1); anything else puts the far plane behind the eye and the
    // reconstruction divides by zero.
    if (!(m[2][2] < -1.0f) || !(m[3][2] < 0.0f))
        throw Error("SSAO needs a projection with 0 < near < far (P[2][2] < -1 and P[3][2] < 0)");
    Projection p;
    p.p00 = m[0][0];
    p.p11 = m[1][1];
    p.p22 = m[2][2];
    p.p32 = m[3][2];
    p.inv_p00 = 1.0f / p.p00;
    p.inv_p11 = 1.0f / p.p11;
    p.inv_p32 = 1.0f / p.p32;
    p.p22_over_p32 = p.p22 / p.p32;
    return p;
}

FloatPlane compute_ao(const GBuffer& g, const Projection& proj, const SsaoParams& params,
                      SimdPath path, int threads) {
    FloatPlane out;
    SsaoWorkspace ws;
    compute_ao(g, proj, params, path, threads, out, ws);
    return out;
}

FloatPlane blur_ao(const FloatPlane& ao, const GBuffer& g, const Projection& proj,
                   const SsaoParams& params, SimdPath path, int threads) {
    FloatPlane out;
    SsaoWorkspace ws;
    blur_ao(ao, g, proj, params, path, threads, out, ws);
    return out;
}

float eye_distance(const Projection& p, float window_depth) {
    return detail::eye_w_at_ndc_depth(window_depth * 2.0f - 1.0f, p.inv_p32, p.p22_over_p32);
}

void prepare_view_space(const GBuffer& g, const Projection& proj, int threads, ViewSpace& view) {
    check_gbuffer(g, "prepare_view_space");
    FloatPlane& eye_inv_w = view.eye_inv_w;
    eye_inv_w.resize(g.width(), g.height());
    // Row padding included: the SIMD kernels may load (never use) lanes past the width.
    const size_t stride = eye_inv_w.stride();
    parallel_chunks(threads, g.height(), 16, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* d = g.depth.row(y);
            float* e = eye_inv_w.row(y);
            // Inline, so that the compiler vectorizes the loop (IEEE division per lane: the same
            // bits as eye_distance's).
            const float inv_p32 = proj.inv_p32, p22_over_p32 = proj.p22_over_p32;
            for (int x = 0; x < g.width(); ++x)
                e[x] = detail::eye_w_at_ndc_depth(d[x] * 2.0f - 1.0f, inv_p32, p22_over_p32);
            for (size_t x = size_t(g.width()); x < stride; ++x) e[x] = 1.0f;
        }
    });
    std::vector<float>& ndc_x_inv_p00 = view.ndc_x_inv_p00;
    ndc_x_inv_p00.resize(g.depth.stride());
    for (size_t x = 0; x < ndc_x_inv_p00.size(); ++x) {
        const float u = (float(x) + 0.5f) / float(g.width());
        ndc_x_inv_p00[x] = (u * 2.0f - 1.0f) * proj.inv_p00;
    }
}

void compute_ao(const GBuffer& g, const Projection& proj, const SsaoParams& params, SimdPath path,
                int threads, FloatPlane& out, SsaoWorkspace& ws) {
    validate(params);
    check_gbuffer(g, "compute_ao");
    const detail::PathFunctions& functions = detail::path_functions(path);
    prepare_view_space(g, proj, threads, ws.view);
    const detail::MethodInputs in{g, proj, ws.view, params, functions, threads};
    switch (params.method) {
    case AoMethod::seed:
        detail::run_seed_method(in, out, ws);
        return;
    case AoMethod::horizon:
        detail::run_horizon_method(in, out, ws);
        return;
    }
}

void blur_ao(const FloatPlane& ao, const GBuffer& g, const Projection& proj,
             const SsaoParams& params, SimdPath path, int threads, FloatPlane& out,
             SsaoWorkspace& ws) {
    validate(params);
    check_gbuffer(g, "blur_ao");
    if (ao.width() != g.width() || ao.height() != g.height())
        throw Error("blur_ao: AO and G-buffer sizes differ");
    if (&ao == &out) throw Error("blur_ao: the output must be another plane than the input");
    const int W = g.width(), H = g.height();
    out.resize(W, H);
    if (params.blur.mode == BlurMode::none) {
        for (int y = 0; y < H; ++y) std::copy(ao.row(y), ao.row(y) + ao.stride(), out.row(y));
        return;
    }
    const detail::PathFunctions& k = detail::path_functions(path);
    const int size = blur_footprint(params);
    // Even sizes take one more tap on the negative side: offsets -2..1 for the 4x4 noise tile.
    const int lo = -(size / 2), hi = lo + size - 1;
    if (params.blur.mode == BlurMode::plane) {
        SsaoWorkspace::PlaneBlurPlanes& pp = ws.plane_blur;
        detail::inverse_eye_distance_plane(g, proj, threads, pp.rd);
        pp.slope_x.resize(W, H);
        pp.slope_y.resize(W, H);
        const size_t stride = pp.rd.stride();
        detail::for_each_slope_row(pp.rd, threads, [&](int y, const float* dx, const float* dy) {
            std::copy(dx, dx + W, pp.slope_x.row(y));
            std::copy(dy, dy + W, pp.slope_y.row(y));
        });
        detail::PlaneBlurJob j{};
        j.in = ao.data();
        j.out = out.data();
        j.stride = stride;
        j.width = W;
        j.height = H;
        j.rd = pp.rd.data();
        j.slope_x = pp.slope_x.data();
        j.slope_y = pp.slope_y.data();
        j.lo = lo;
        j.hi = hi;
        j.tolerance = params.blur.plane_tolerance;
        parallel_chunks(threads, H, 8, [&](int y0, int y1) { k.blur_plane(j, y0, y1); });
        return;
    }

    // Eye distance -z_eye for the depth test of the depth-aware blur; +inf marks background.
    FloatPlane& distance = ws.eye_distance;
    distance.resize(W, H);
    const bool depth_aware = params.blur.mode == BlurMode::depth;
    const size_t stride = distance.stride();
    if (depth_aware) {
        parallel_chunks(threads, H, 16, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* d = g.depth.row(y);
                float* e = distance.row(y);
                for (int x = 0; x < W; ++x)
                    e[x] = d[x] < 1.0f ? eye_distance(proj, d[x]) : __builtin_inff();
                for (size_t x = size_t(W); x < stride; ++x) e[x] = __builtin_inff();
            }
        });
    }
    detail::BlurJob j{};
    j.depth = distance.data();
    j.stride = ao.stride();
    j.width = W;
    j.height = H;
    j.lo = lo;
    j.hi = hi;
    j.depth_aware = depth_aware;
    j.tolerance = params.blur.depth_tolerance;
    // Both passes band by band: the horizontal pass writes the rows a band's vertical pass reads
    // (the band plus hi - lo halo rows) into the band's own slab of `tmp`, where the vertical pass
    // finds them still in cache; the whole-image intermediate never goes through memory. Halo rows
    // are blurred twice, by both neighbours, with the same bits.
    // Wide footprints get taller bands, so that halo rows add at most half to the horizontal pass.
    const int halo = hi - lo, band = std::max(kBlurBand, 2 * halo);
    const int bands = (H + band - 1) / band;
    FloatPlane& tmp = ws.blur_tmp;
    tmp.resize(W, bands * (band + halo));
    parallel_chunks(threads, bands, 1, [&](int b0, int b1) {
        for (int b = b0; b < b1; ++b) {
            const int y0 = b * band, y1 = std::min(H, y0 + band);
            const int r0 = std::max(0, y0 + lo), r1 = std::min(H, y1 + hi);
            detail::BlurJob h = j;
            h.in = ao.data();
            h.in_row0 = 0;
            h.out = tmp.row(b * (band + halo));
            h.out_row0 = r0;
            k.blur_h(h, r0, r1);
            detail::BlurJob v = j;
            v.in = h.out;
            v.in_row0 = r0;
            v.out = out.data();
            v.out_row0 = 0;
            k.blur_v(v, y0, y1);
        }
    });
}

} // namespace ssao
