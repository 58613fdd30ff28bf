#version 430 core
// One level of the horizon method's surface pyramid: ssao/src/horizon_method.cpp (build_level),
// one fragment per texel of level l (a viewport of ceil(W / 2^l) x H' / 2^l, H' the image height
// padded to a multiple of 32), reading level l - 1 from the surface texture. The host copies the
// result into the surface texture's rows of level l (a pass must not read the texture it writes).
//
// Each texel takes the plane of its nearest child (largest rd; the first in row order, bottom
// row first, on a tie; background children never) moved to the texel's centre, or 0 (background)
// when it has none or the moved plane leaves the view.
//
// Binding: texture unit 0 u_surface, RGBA32F (rd, slope_x, slope_y, 0) with level l - 1 from row
// u_child_base. Output RGBA32F at location 0. texelFetch only, every float precise.

layout(binding = 0) uniform sampler2D u_surface;

uniform int u_child_base;    // first row of level l - 1
uniform ivec2 u_child_size;  // ceil(W / 2^(l-1)), ceil(H / 2^(l-1)): the children that exist
uniform float u_half_child;  // 2^(l-1) / 2: parent centre minus child centre, per axis

layout(location = 0) out vec4 o_surface;

void main() {
    const ivec2 t = ivec2(gl_FragCoord.xy);
    bool found = false;
    precise vec4 best = vec4(0.0);
    precise float dx = 0.0, dy = 0.0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const int cx = 2 * t.x + i, cy = 2 * t.y + j;
            if (cx >= u_child_size.x || cy >= u_child_size.y) continue;
            precise vec4 c = texelFetch(u_surface, ivec2(cx, u_child_base + cy), 0);
            if (c.x > 0.0 && (!found || c.x > best.x)) {
                found = true;
                best = c;
                dx = i == 0 ? u_half_child : -u_half_child;
                dy = j == 0 ? u_half_child : -u_half_child;
            }
        }
    precise vec4 r = vec4(0.0);
    if (found) {
        precise float rd = (best.x + best.y * dx) + best.z * dy;
        if (rd > 0.0) r = vec4(rd, best.y, best.z, 0.0);
    }
    o_surface = r;
}
