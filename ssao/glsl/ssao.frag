#version 430 core
// The seed method's AO pass: ssao/src/seed_reference.cpp (ambient_occlusion), step by step, one
// fragment per pixel of a viewport the size of the G-buffer (draw with fullscreen.vert).
//
// The host defines SSAO_SAMPLES (the kernel length, 1..4096) after the #version line, and binds:
//   texture unit 0  u_depth   the G-buffer's GL_DEPTH_COMPONENT32F texture (window depth,
//                             GL_TEXTURE_COMPARE_MODE = GL_NONE), row 0 at the bottom
//   texture unit 1  u_normal  eye-space unit normals, RGBA32F (xyz used)
//   texture unit 2  u_noise   make_noise_texture(), RGBA32F, noise_size x noise_size, row 0 first
//   uniform block 0 SsaoKernel make_sample_kernel(), std140: one vec4 (xyz, 0) per sample
// and writes the raw AO to an R32F target at location 0. Uniforms: ssao::Projection's fields and
// the ssao::SsaoParams values as compute_ao passes them (inv_radius = 1 / radius,
// bias_eye = bias * radius, two_over_size = 2 / size, computed on the host in float).
//
// Textures are read with texelFetch only: no filtering, no normalized-coordinate rounding, and the
// texel of a sample is floor(uv * size) as on the CPU. Every float is precise: no FMA contraction
// and no reassociation, so a compiler with IEEE division and square root (llvmpipe has both)
// reproduces the CPU's bits; a GPU whose division or sqrt is approximate lands within its ulps.

#ifndef SSAO_SAMPLES
#error "define SSAO_SAMPLES (the number of kernel vectors) after #version"
#endif

layout(binding = 0) uniform sampler2D u_depth;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_noise;

layout(std140, binding = 0) uniform SsaoKernel {
    vec4 u_kernel[SSAO_SAMPLES];
};

uniform float u_p00, u_p11;                // P[0][0], P[1][1]
uniform float u_inv_p00, u_inv_p11;        // 1 / P[0][0], 1 / P[1][1]
uniform float u_inv_p32, u_p22_over_p32;   // 1 / P[3][2], P[2][2] / P[3][2]
uniform vec2 u_two_over_size;             // 2 / width, 2 / height: texel centre -> NDC
uniform float u_radius, u_inv_radius, u_bias_eye;
uniform int u_falloff_power;               // 0..8
uniform int u_noise_size;                  // 1..64
uniform bool u_hemisphere;

layout(location = 0) out float o_ao;

// Left-to-right sums, the order of the CPU's dot3 / cross3 / scale3.
float dot3(vec3 a, vec3 b) {
    precise float r = a.x * b.x + a.y * b.y + a.z * b.z;
    return r;
}
vec3 cross3(vec3 a, vec3 b) {
    precise vec3 r = vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
    return r;
}

// Eye-space position from NDC through the inverse projection, then the divide by w.
vec3 reconstruct_eye_position(float ndc_x, float ndc_y, float ndc_z) {
    precise float inv_w = 1.0 / (ndc_z * u_inv_p32 + u_p22_over_p32);
    precise vec3 r = vec3(ndc_x * u_inv_p00 * inv_w, ndc_y * u_inv_p11 * inv_w, -inv_w);
    return r;
}

// (1 - d/R)^p inside the radius, 0 beyond.
float occlusion_falloff(float distance) {
    precise float t = distance * u_inv_radius;
    if (!(t < 1.0)) return 0.0;
    precise float base = 1.0 - t;
    precise float w = 1.0;
    for (int i = 0; i < u_falloff_power; ++i) w = w * base;
    return w;
}

void main() {
    const ivec2 size = textureSize(u_depth, 0);
    const int x = int(gl_FragCoord.x), y = int(gl_FragCoord.y); // centres at +0.5: truncation
    precise float depth = texelFetch(u_depth, ivec2(x, y), 0).r;
    if (!(depth < 1.0)) { // background: nothing to occlude
        o_ao = 1.0;
        return;
    }

    // Step 1: F in eye space, from its pixel centre and depth.
    precise float u = (float(x) + 0.5) / float(size.x);
    precise float v = (float(y) + 0.5) / float(size.y);
    precise vec3 p = reconstruct_eye_position(u * 2.0 - 1.0, v * 2.0 - 1.0, depth * 2.0 - 1.0);

    // The random vector of this pixel: the noise texture tiled over the screen.
    precise vec3 rvec = texelFetch(u_noise, ivec2(x % u_noise_size, y % u_noise_size), 0).xyz;

    // Hemisphere frame: normal facing the viewer, tangent by Gram-Schmidt from the random vector.
    precise vec3 n = vec3(0.0), t = vec3(0.0), b = vec3(0.0);
    if (u_hemisphere) {
        n = texelFetch(u_normal, ivec2(x, y), 0).xyz;
        if (dot3(n, p) > 0.0) n = -n;
        t = rvec - n * dot3(rvec, n);
        precise float t2 = dot3(t, t);
        if (!(t2 > 1e-6)) { // random vector parallel to the normal: any perpendicular will do
            t = abs(n.x) > 0.5 ? vec3(-n.y, n.x, 0.0) : vec3(0.0, -n.z, n.y);
            t2 = dot3(t, t);
        }
        t = t * (1.0 / sqrt(t2));
        b = cross3(n, t);
    }

    precise float occlusion = 0.0;
    for (int i = 0; i < SSAO_SAMPLES; ++i) {
        // Step 2: the sample's eye-space position; its depth A is s.z.
        precise vec3 k = u_kernel[i].xyz;
        precise vec3 dir;
        if (u_hemisphere) {
            dir = t * k.x + b * k.y + n * k.z;
        } else { // reflect the kernel vector in the plane orthogonal to the random vector
            precise float d2 = 2.0 * dot3(k, rvec);
            dir = k - rvec * d2;
        }
        precise vec3 s = p + dir * u_radius;

        // ... projected to clip space, then to texel coordinates.
        precise float clip_w = -s.z;
        if (!(clip_w > 0.0)) continue; // behind the eye: off screen, unoccluded
        precise float inv_clip_w = 1.0 / clip_w;
        precise float sx = u_p00 * s.x * inv_clip_w;
        precise float sy = u_p11 * s.y * inv_clip_w;
        precise float tex_x = floor((sx * 0.5 + 0.5) * float(size.x));
        precise float tex_y = floor((sy * 0.5 + 0.5) * float(size.y));
        if (!(tex_x >= 0.0 && tex_x < float(size.x) && tex_y >= 0.0 && tex_y < float(size.y)))
            continue; // off screen: unoccluded, so borders do not darken

        // Step 3: nearest fetch of the occluder depth B.
        precise float occluder_depth = texelFetch(u_depth, ivec2(tex_x, tex_y), 0).r;

        // Step 5's reconstruction: the occluder's eye position from B and its own texel centre, so
        // that on a plane it lies exactly on the plane.
        precise float ox = (tex_x + 0.5) * u_two_over_size.x - 1.0;
        precise float oy = (tex_y + 0.5) * u_two_over_size.y - 1.0;
        precise vec3 o = reconstruct_eye_position(ox, oy, occluder_depth * 2.0 - 1.0);
        precise vec3 d = o - p;

        // Step 4: B in front of A (eye z grows towards the camera), by more than the bias; with
        // normals, the occluder must also rise above F's tangent plane by the bias.
        precise float threshold = s.z + u_bias_eye;
        bool occluded = o.z >= threshold;
        if (u_hemisphere) occluded = occluded && dot3(d, n) > u_bias_eye;

        // Step 5: weight by the occluder's distance from F.
        precise float distance = sqrt(dot3(d, d));
        precise float weight = occlusion_falloff(distance);
        occlusion = occlusion + (occluded ? weight : 0.0);
    }
    o_ao = 1.0 - occlusion / float(SSAO_SAMPLES);
}
