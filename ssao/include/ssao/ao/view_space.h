// The view-space pre-pass that every AO method shares: the projection's inverse and, per pixel and
// per column, the factors of the eye-space reconstruction, computed once per frame.
#pragma once

#include <vector>

#include <glm/mat4x4.hpp>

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

// The eye distance -z_eye of a window depth d in [0, 1] (NDC z = 2 d - 1); finite for d = 1 (the
// far plane). The same bits as the pre-pass and the kernels.
float eye_distance(const Projection& projection, float window_depth);

struct ViewSpace {
    // eye_distance of every pixel's depth, background included; row padding holds 1. With it the
    // set-up of F is two multiplications: eye = (ndc_x / P00, ndc_y / P11, -1) * eye_inv_w.
    FloatPlane eye_inv_w;
    // ndc_x(x) / P00 per column, ndc_x(x) = ((x + 0.5) / width) 2 - 1, one entry per element of a
    // row's stride (padding included), evaluated in the references' order of operations.
    std::vector<float> ndc_x_inv_p00;
};

// Fills `view` for this G-buffer (reusing its memory when the size matches).
void prepare_view_space(const GBuffer& gbuffer, const Projection& projection, int threads,
                        ViewSpace& view);

} // namespace ssao
