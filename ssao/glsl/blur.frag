#version 430 core
// One pass of the separable AO blur: ssao/src/blur_reference.cpp (blur_h_reference,
// blur_v_reference).
// Run it twice, horizontal (u_axis = (1, 0)) from the raw AO into a temporary R32F target, then
// vertical (u_axis = (0, 1)) from the temporary into the result, each with fullscreen.vert.
//
// Footprint as blur_ao sets it up: size = blur_footprint(params) (blur_size > 0 ? blur_size : the
// method's noise period, noise_size for the seed method, 4 for the horizon method),
// u_lo = -(size / 2), u_hi = u_lo + size - 1 (even sizes take one more tap on the negative side),
// taps clamped to the edge. Box: the mean of the taps. Depth-aware (u_depth_aware): only taps whose
// eye distance is within u_tolerance (relative) of the centre's are mixed; background pixels keep
// their value and are never mixed into others.
//
// Bindings: texture unit 0 u_ao (R32F input), texture unit 1 u_depth (the G-buffer depth, window
// depth, GL_TEXTURE_COMPARE_MODE = GL_NONE); output R32F at location 0.

layout(binding = 0) uniform sampler2D u_ao;
layout(binding = 1) uniform sampler2D u_depth;

uniform ivec2 u_axis;
uniform int u_lo, u_hi;
uniform bool u_depth_aware;
uniform float u_tolerance;
uniform float u_inv_p32, u_p22_over_p32; // as in ssao.frag

layout(location = 0) out float o_ao;

// Eye distance -z_eye of a non-background pixel, as blur_ao computes it.
float eye_distance(float depth) {
    precise float r = 1.0 / ((depth * 2.0 - 1.0) * u_inv_p32 + u_p22_over_p32);
    return r;
}

void main() {
    const ivec2 size = textureSize(u_ao, 0);
    const ivec2 pix = ivec2(gl_FragCoord.xy);
    const int along = u_axis.x != 0 ? pix.x : pix.y;
    const int extent = u_axis.x != 0 ? size.x : size.y;

    precise float centre = 0.0;
    if (u_depth_aware) {
        const float d = texelFetch(u_depth, pix, 0).r;
        if (!(d < 1.0)) { // background (eye distance +inf on the CPU): kept as it is
            o_ao = texelFetch(u_ao, pix, 0).r;
            return;
        }
        centre = eye_distance(d);
    }

    precise float sum = 0.0, weight = 0.0;
    for (int o = u_lo; o <= u_hi; ++o) {
        const int at = clamp(along + o, 0, extent - 1); // clamp to edge
        const ivec2 tap = u_axis.x != 0 ? ivec2(at, pix.y) : ivec2(pix.x, at);
        precise float w = 1.0;
        if (u_depth_aware) {
            // A background tap (+inf on the CPU) is never within the tolerance.
            const float d = texelFetch(u_depth, tap, 0).r;
            w = d < 1.0 && abs(eye_distance(d) - centre) <= u_tolerance * centre ? 1.0 : 0.0;
        }
        sum = sum + w * texelFetch(u_ao, tap, 0).r;
        weight = weight + w;
    }
    o_ao = sum / (u_depth_aware ? weight : float(u_hi - u_lo + 1));
}
