#version 430 core
// The plane-aware blur: ssao/src/blur_reference.cpp (plane_blur_pixel_reference), one fragment
// per pixel of a viewport the size of the G-buffer (draw with fullscreen.vert), in one pass over
// the square footprint.
//
// Footprint as blur_ao sets it up: size = blur_footprint(params), u_lo = -(size / 2),
// u_hi = u_lo + size - 1; taps outside the image are left out (not clamped). A tap is mixed when
// it is foreground and its inverse eye distance lies within u_tolerance * rd of the centre's
// screen-space plane extended to it, (rd + slope_x dx) + slope_y dy; the centre always is, so the
// weight is at least 1. Background pixels keep their value.
//
// Bindings: texture unit 0 u_ao (R32F input), texture unit 1 u_surface (horizon_surface.frag's
// output, RGBA32F (rd, slope_x, slope_y, 0): the planes blur_ao derives). Output R32F at
// location 0. texelFetch only, every float precise (see ssao.frag): the result is blur_ao's bits.

layout(binding = 0) uniform sampler2D u_ao;
layout(binding = 1) uniform sampler2D u_surface;

uniform int u_lo, u_hi;
uniform float u_tolerance;
uniform ivec2 u_size; // the image (the surface texture may be taller: its pyramid rows)

layout(location = 0) out float o_ao;

void main() {
    const ivec2 pix = ivec2(gl_FragCoord.xy);
    precise vec4 centre = texelFetch(u_surface, pix, 0);
    precise float rd = centre.x;
    if (!(rd > 0.0)) { // background
        o_ao = texelFetch(u_ao, pix, 0).r;
        return;
    }
    precise float limit = u_tolerance * rd;
    precise float sum = 0.0, weight = 0.0;
    for (int dy = u_lo; dy <= u_hi; ++dy) {
        const int ty = pix.y + dy;
        if (ty < 0 || ty >= u_size.y) continue;
        for (int dx = u_lo; dx <= u_hi; ++dx) {
            const int tx = pix.x + dx;
            if (tx < 0 || tx >= u_size.x) continue;
            precise float on_plane = (rd + centre.y * float(dx)) + centre.z * float(dy);
            precise float tap_rd = texelFetch(u_surface, ivec2(tx, ty), 0).x;
            const bool mixed = tap_rd > 0.0 && abs(tap_rd - on_plane) <= limit;
            sum = sum + (mixed ? texelFetch(u_ao, ivec2(tx, ty), 0).r : 0.0);
            weight = weight + (mixed ? 1.0 : 0.0);
        }
    }
    precise float r = sum / weight;
    o_ao = r;
}
