// The seed method's scalar reference: the seed's shader, step by step, one pixel at a time. It is
// the oracle the SIMD twin (seed_simd.inl) is tested against bit for bit, so every expression here
// fixes an order of operations that they mirror. No FMA (-ffp-contract=off), no approximate
// reciprocals.
#include <cmath>

#include <glm/vec3.hpp>

#include "path_abi.h"

namespace ssao::detail {

namespace {

// Left-to-right sums: the order the SIMD kernels use.
inline float dot3(const glm::vec3& a, const glm::vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline glm::vec3 cross3(const glm::vec3& a, const glm::vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline glm::vec3 scale3(const glm::vec3& v, float s) {
    return {v.x * s, v.y * s, v.z * s};
}

// Step 1 (and step 5): eye-space position from NDC through the inverse projection,
// P^-1 (x, y, z, 1) = (x / P00, y / P11, -1, (z + P22) / P32), then the divide by w.
inline glm::vec3 reconstruct_eye_position(const SeedJob& j, float ndc_x, float ndc_y, float ndc_z) {
    const float inv_w = eye_w_at_ndc_depth(ndc_z, j.inv_p32, j.p22_over_p32);
    return {ndc_x * j.inv_p00 * inv_w, ndc_y * j.inv_p11 * inv_w, -inv_w};
}

// (1 - d/R)^p inside the radius, 0 beyond: near occluders count more, far ones not at all.
inline float occlusion_falloff(const SeedJob& j, float distance) {
    const float t = distance * j.inv_radius;
    if (!(t < 1.0f)) return 0.0f;
    const float base = 1.0f - t;
    float w = 1.0f;
    for (int i = 0; i < j.falloff_power; ++i) w = w * base;
    return w;
}

float ambient_occlusion(const SeedJob& j, int x, int y) {
    const float depth = j.depth[size_t(y) * j.stride + size_t(x)];
    if (!(depth < 1.0f)) return 1.0f; // background: nothing to occlude

    // Step 1: F in eye space, from its pixel centre and depth.
    const float u = (float(x) + 0.5f) / float(j.width);
    const float v = (float(y) + 0.5f) / float(j.height);
    const glm::vec3 p =
        reconstruct_eye_position(j, u * 2.0f - 1.0f, v * 2.0f - 1.0f, depth * 2.0f - 1.0f);

    // The random vector of this pixel: the noise texture tiled over the screen.
    const int noise_index = (y % j.noise_size) * j.noise_size + (x % j.noise_size);
    const glm::vec3 rvec(j.rx[noise_index], j.ry[noise_index], j.rz[noise_index]);

    // Hemisphere frame: normal facing the viewer (both sides of a surface are rendered), tangent
    // from the random vector by Gram-Schmidt (rotation of the kernel about the normal).
    glm::vec3 n, t, b;
    if (j.hemisphere) {
        const size_t at = size_t(y) * j.stride + size_t(x);
        n = glm::vec3(j.nx[at], j.ny[at], j.nz[at]);
        if (dot3(n, p) > 0.0f) n = -n;
        t = rvec - scale3(n, dot3(rvec, n));
        float t2 = dot3(t, t);
        if (!(t2 > 1e-6f)) { // random vector parallel to the normal: any perpendicular will do
            t = std::fabs(n.x) > 0.5f ? glm::vec3(-n.y, n.x, 0.0f) : glm::vec3(0.0f, -n.z, n.y);
            t2 = dot3(t, t);
        }
        t = scale3(t, 1.0f / std::sqrt(t2));
        b = cross3(n, t);
    }

    float occlusion = 0.0f;
    for (int i = 0; i < j.samples; ++i) {
        // Step 2: the sample's eye-space position; its depth A is s.z.
        const glm::vec3 k(j.kx[i], j.ky[i], j.kz[i]);
        glm::vec3 dir;
        if (j.hemisphere) {
            dir = glm::vec3(t.x * k.x + b.x * k.y + n.x * k.z, t.y * k.x + b.y * k.y + n.y * k.z,
                            t.z * k.x + b.z * k.y + n.z * k.z);
        } else { // reflect the kernel vector in the plane orthogonal to the random vector
            const float d2 = 2.0f * dot3(k, rvec);
            dir = k - scale3(rvec, d2);
        }
        const glm::vec3 s(p.x + dir.x * j.radius, p.y + dir.y * j.radius, p.z + dir.z * j.radius);

        // ... projected to clip space, then to texture coordinates.
        const float clip_w = -s.z;
        if (!(clip_w > 0.0f)) continue; // behind the eye: off screen, unoccluded
        const float inv_clip_w = 1.0f / clip_w;
        const float sx = j.p00 * s.x * inv_clip_w, sy = j.p11 * s.y * inv_clip_w;
        const float tex_x = std::floor((sx * 0.5f + 0.5f) * float(j.width));
        const float tex_y = std::floor((sy * 0.5f + 0.5f) * float(j.height));
        if (!(tex_x >= 0.0f && tex_x < float(j.width) && tex_y >= 0.0f && tex_y < float(j.height)))
            continue; // off screen: unoccluded, so borders do not darken

        // Step 3: nearest fetch of the occluder depth B.
        const float occluder_depth = j.depth[size_t(tex_y) * j.stride + size_t(tex_x)];

        // Step 5's reconstruction: the occluder's eye position from B and its own texel centre, so
        // that on a plane it lies exactly on the plane (the sample's coordinates would put it up
        // to half a texel's depth slope off, which is most of R at grazing angles).
        const float ox = (tex_x + 0.5f) * j.two_over_width - 1.0f;
        const float oy = (tex_y + 0.5f) * j.two_over_height - 1.0f;
        const glm::vec3 o = reconstruct_eye_position(j, ox, oy, occluder_depth * 2.0f - 1.0f);
        const glm::vec3 d = o - p;

        // Step 4: B in front of A (eye z grows towards the camera), by more than the bias; with
        // normals, the occluder must also rise above F's tangent plane by the bias, or a surface
        // seen at a grazing angle would occlude itself through depth-buffer quantization.
        bool occluded = o.z >= s.z + j.bias_eye;
        if (j.hemisphere) occluded = occluded && dot3(d, n) > j.bias_eye;

        // Step 5: weight by the occluder's distance from F.
        const float distance = std::sqrt(dot3(d, d));
        const float weight = occlusion_falloff(j, distance);
        occlusion = occlusion + (occluded ? weight : 0.0f);
    }
    return 1.0f - occlusion / float(j.samples);
}

} // namespace

void seed_rows_reference(const SeedJob& j, int x0, int x1, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
        float* out = j.out + size_t(y) * j.stride;
        for (int x = x0; x < x1; ++x) out[x] = ambient_occlusion(j, x, y);
    }
}

} // namespace ssao::detail
