// Ambient occlusion from a G-buffer, and the blurs that remove its grain: validation, the
// view-space pre-pass, then the method that params.method selects on the SIMD path asked for.
#pragma once

#include <vector>

#include "ssao/ao/params.h"
#include "ssao/ao/view_space.h"
#include "ssao/core/simd_path.h"
#include "ssao/raster/rasterizer.h"

namespace ssao {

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
    ViewSpace view;                     // the pre-pass
    FloatPlane eye_distance, blur_tmp;  // the blurs'
    std::vector<float> seed_noise_rows; // the seed method's noise tile repeated along a row
    // The horizon method's surface texels (inverse eye distance and its slopes per grid pixel, 4
    // floats each: a plane 4 w wide), the inverse eye distances they are made from, and the NDC
    // of the grid's rows; at half resolution also the grid's eye distances, its NDC per column
    // and its AO. Allocated only when the method runs.
    struct HorizonPlanes {
        FloatPlane surface, rd;
        std::vector<float> ndc_y_inv_p11;
        FloatPlane grid_eye_distance, grid_ao;
        std::vector<float> ndc_x_inv_p00;
    } horizon;
    // The plane-aware blur's inverse eye distance and its slopes per pixel.
    struct PlaneBlurPlanes {
        FloatPlane rd, slope_x, slope_y;
    } plane_blur;
};
void compute_ao(const GBuffer& gbuffer, const Projection& projection, const SsaoParams& params,
                SimdPath path, int threads, FloatPlane& out, SsaoWorkspace& workspace);
void blur_ao(const FloatPlane& ao, const GBuffer& gbuffer, const Projection& projection,
             const SsaoParams& params, SimdPath path, int threads, FloatPlane& out,
             SsaoWorkspace& workspace);

} // namespace ssao
