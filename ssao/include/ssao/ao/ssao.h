// Screen-space ambient occlusion from a G-buffer, and the blurs that remove its grain.
#pragma once

#include <vector>

#include <glm/mat4x4.hpp>

#include "ssao/ao/params.h"
#include "ssao/core/simd_path.h"
#include "ssao/raster/rasterizer.h"

namespace ssao {

// The projection's inverse as the kernels use it (GL perspective matrix P, column-major glm):
// eye = vec3(ndc.x * inv_p00, ndc.y * inv_p11, -1) / (ndc.z * inv_p32 + p22_over_p32)
// which is P^-1 * (ndc, 1) with its zero entries dropped, followed by the divide by w.
struct Projection {
    float p00, p11, p22, p32; // P[0][0], P[1][1], P[2][2], P[3][2]
    float inv_p00, inv_p11, inv_p32, p22_over_p32;
};
Projection
make_projection(const glm::mat4& projection); // throws ssao::Error if not a GL perspective

// Raw AO in [0, 1] (1 = unoccluded, and for background pixels). Bit-identical for every path and
// thread count.
FloatPlane compute_ao(const GBuffer& gbuffer, const Projection& projection,
                      const SsaoParams& params, SimdPath path, int threads);

// The blur selected by params.blur (none returns a copy). Same guarantees as compute_ao.
FloatPlane blur_ao(const FloatPlane& ao, const GBuffer& gbuffer, const Projection& projection,
                   const SsaoParams& params, SimdPath path, int threads);

// Reusable memory for repeated frames: the outputs and scratch planes keep their allocation when
// the size does not change (fresh pages cost more than a blur pass here).
struct SsaoWorkspace {
    FloatPlane eye_inv_w, eye_distance, blur_tmp;
    std::vector<float> noise_rows;    // the noise tile repeated along a row (AoJob::noise_rows)
    std::vector<float> ndc_x_inv_p00; // per column (AoJob::ndc_x_inv_p00)
};
void compute_ao(const GBuffer& gbuffer, const Projection& projection, const SsaoParams& params,
                SimdPath path, int threads, FloatPlane& out, SsaoWorkspace& workspace);
void blur_ao(const FloatPlane& ao, const GBuffer& gbuffer, const Projection& projection,
             const SsaoParams& params, SimdPath path, int threads, FloatPlane& out,
             SsaoWorkspace& workspace);

} // namespace ssao
