#version 430 core
// The horizon method's surface pre-pass: ssao/src/horizon_method.cpp (run_horizon_method, the
// loop that fills the surface texture), one fragment per pixel of a viewport the size of the
// G-buffer (draw with fullscreen.vert). horizon.frag reads what it writes.
//
// Each pixel's surface as a screen-space plane of inverse eye distance: rd =
// inv_eye_distance_at_ndc_depth(depth * 2 - 1) (0 for background), and its steps per pixel in x
// and y, each the one-sided difference of smaller magnitude towards a foreground neighbour
// (pick_slope), 0 without one. Output RGBA32F at location 0: (rd, slope_x, slope_y, 0).
//
// Binding: texture unit 0 u_depth, the G-buffer's GL_DEPTH_COMPONENT32F texture (window depth,
// GL_TEXTURE_COMPARE_MODE = GL_NONE), row 0 at the bottom. Uniforms as in ssao.frag. texelFetch
// only, every float precise (see ssao.frag): the texel holds compute_ao's bits.

layout(binding = 0) uniform sampler2D u_depth;

uniform float u_inv_p32, u_p22_over_p32; // 1 / P[3][2], P[2][2] / P[3][2]

layout(location = 0) out vec4 o_surface;

// rd of one pixel, as rd_row computes it: path_abi.h's inv_eye_distance_at_ndc_depth.
float rd_at(ivec2 q) {
    precise float d = texelFetch(u_depth, q, 0).r;
    precise float r = 0.0;
    if (d < 1.0) r = (d * 2.0 - 1.0) * u_inv_p32 + u_p22_over_p32;
    return r;
}

// The one-sided difference of smaller magnitude (the other one may cross a depth edge), 0 with
// no foreground neighbour.
float pick_slope(bool has_lo, float lo, bool has_hi, float hi) {
    precise float r = 0.0;
    if (has_lo && has_hi)
        r = abs(lo) <= abs(hi) ? lo : hi;
    else
        r = has_lo ? lo : has_hi ? hi : 0.0;
    return r;
}

void main() {
    const ivec2 size = textureSize(u_depth, 0);
    const int x = int(gl_FragCoord.x), y = int(gl_FragCoord.y); // centres at +0.5: truncation
    precise float r = rd_at(ivec2(x, y));
    if (!(r > 0.0)) { // background
        o_surface = vec4(r, 0.0, 0.0, 0.0);
        return;
    }
    // Neighbours outside the image are never fetched (texelFetch there is undefined).
    precise float r_left = x > 0 ? rd_at(ivec2(x - 1, y)) : 0.0;
    precise float r_right = x + 1 < size.x ? rd_at(ivec2(x + 1, y)) : 0.0;
    precise float r_below = y > 0 ? rd_at(ivec2(x, y - 1)) : 0.0;
    precise float r_above = y + 1 < size.y ? rd_at(ivec2(x, y + 1)) : 0.0;
    const bool left = x > 0 && r_left > 0.0, right = x + 1 < size.x && r_right > 0.0;
    precise float slope_x =
        pick_slope(left, left ? r - r_left : 0.0, right, right ? r_right - r : 0.0);
    const bool down = y > 0 && r_below > 0.0, up = y + 1 < size.y && r_above > 0.0;
    precise float slope_y =
        pick_slope(down, down ? r - r_below : 0.0, up, up ? r_above - r : 0.0);
    o_surface = vec4(r, slope_x, slope_y, 0.0);
}
