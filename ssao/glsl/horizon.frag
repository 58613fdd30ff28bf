#version 430 core
// The horizon method's AO pass: ssao/src/horizon_reference.cpp (ambient_occlusion), line for
// line, one fragment per pixel of a viewport the size of the G-buffer (draw with fullscreen.vert),
// after horizon_surface.frag has written the surface texture. What the method estimates and why
// is said there; this file only mirrors its operations.
//
// Bindings:
//   texture unit 0  u_depth    the G-buffer's GL_DEPTH_COMPONENT32F texture (window depth,
//                              GL_TEXTURE_COMPARE_MODE = GL_NONE), row 0 at the bottom
//   texture unit 1  u_surface  horizon_surface.frag's output, RGBA32F (rd, slope_x, slope_y, 0),
//                              and with coarse fetches (u_lod_levels > 0) the pyramid levels of
//                              horizon_pyramid.frag in the rows above (level l from row
//                              u_lod_base_row[l])
// Output: the raw AO, R32F at location 0. Uniforms: the HorizonJob fields as run_horizon_method
// fills them, computed on the host in float (see the declarations).
//
// texelFetch only (the texel of a step is floor(q) as on the CPU), every float precise (no FMA
// contraction, no reassociation), and no GLSL built-in transcendental: acos, atan2, sin and cos
// are the ports of core/include/ssao/core/det_math_lanes.h below, in the same order of operations
// with the same constants. With IEEE division and square root (llvmpipe) the result is
// compute_ao's bits.

layout(binding = 0) uniform sampler2D u_depth;
layout(binding = 1) uniform sampler2D u_surface;

uniform float u_inv_p00, u_inv_p11;      // 1 / P[0][0], 1 / P[1][1]
uniform float u_inv_p32, u_p22_over_p32; // 1 / P[3][2], P[2][2] / P[3][2]
uniform vec2 u_half_size_p;              // W P00 / 2, H P11 / 2: half_width_p00, half_height_p11
uniform vec2 u_two_over_size;            // 2 / W, 2 / H
uniform float u_radius, u_inv_radius;    // R, 1 / R
uniform float u_bias_eye;                // bias * R
uniform float u_thickness_eye;           // thickness * R, 0 = solid
uniform int u_falloff_power;             // 0..8
uniform int u_slices, u_steps;           // 1..64 each
uniform float u_inv_steps;               // 1 / steps
uniform bool u_quadratic_spacing;        // spacing_power == 2
uniform uint u_seed;                     // uint32(seed) ^ uint32(seed >> 32)
uniform ivec2 u_size;                    // W, H (the surface texture is taller with a pyramid)
uniform int u_lod_levels;                // coarse levels built, 0 = full resolution only
uniform float u_inv_lod_pixels;          // 1 / lod_pixels
uniform float u_lod_base_row[6];         // first row of level l (HorizonJob::lod_base_row)

layout(location = 0) out float o_ao;

const float kPi = 3.14159265358979323846;
const float kPiLo = -8.742278e-8; // pi - kPi
const float kHalfPi = 1.57079632679489661923;

// ---- det_math_lanes.h, as L = ScalarLane instantiates it (core/src/det_math.cpp) -------------
// select(m, a, b) is m ? a : b; both sides of a select are computed there too, so the bits agree.

// acos(x) for x in [-1, 1] (clamped): det::acos.
float det_acos(float x) {
    precise float one = 1.0;
    precise float a = one < abs(x) ? one : abs(x);
    precise float p = -0.0012624911;
    p = p * a + 0.0066700901;
    p = p * a + -0.0170881256;
    p = p * a + 0.0308918810;
    p = p * a + -0.0501743046;
    p = p * a + 0.0889789874;
    p = p * a + -0.2145988016;
    p = p * a + 1.5707963050;
    precise float r = sqrt(one - a) * p;
    precise float reflected = (kPi - r) + kPiLo;
    precise float result = x < 0.0 ? reflected : r;
    return result;
}

// atan(t) for t in [0, 1]: det::atan_unit.
float det_atan_unit(float t) {
    precise float t2 = t * t;
    precise float p = 0.0028662257;
    p = p * t2 + -0.0161657367;
    p = p * t2 + 0.0429096138;
    p = p * t2 + -0.0752896400;
    p = p * t2 + 0.1065626393;
    p = p * t2 + -0.1420889944;
    p = p * t2 + 0.1999355085;
    p = p * t2 + -0.3333314528;
    p = p * t2 + 1.0;
    precise float result = t * p;
    return result;
}

// atan2(y, x) in [-pi, pi]: det::atan2.
float det_atan2(float y, float x) {
    precise float zero = 0.0;
    precise float ax = abs(x), ay = abs(y);
    const bool steep = ax < ay;
    precise float hi = steep ? ay : ax, lo = steep ? ax : ay;
    precise float t = zero < hi ? lo / hi : zero;
    precise float a = det_atan_unit(t);
    a = steep ? kHalfPi - a : a;
    a = x < zero ? kPi - a : a;
    precise float result = y < zero ? zero - a : a;
    return result;
}

// sin and cos of |x| <= 64 pi: det::sincos.
void det_sincos(float x, out float sin_x, out float cos_x) {
    precise float half_ = 0.5, zero = 0.0;
    precise float k = floor(x * 0.636619772 + half_);
    precise float r = (x - k * 1.5703125) - k * 4.83826794897e-4;
    precise float r2 = r * r;
    precise float s = -2.5052108e-8;
    s = s * r2 + 2.7557319e-6;
    s = s * r2 + -1.9841270e-4;
    s = s * r2 + 8.3333333e-3;
    s = s * r2 + -1.6666667e-1;
    s = (s * r2) * r + r;
    precise float c = 2.0876757e-9;
    c = c * r2 + -2.7557319e-7;
    c = c * r2 + 2.4801587e-5;
    c = c * r2 + -1.3888889e-3;
    c = c * r2 + 4.1666667e-2;
    c = c * r2 + -0.5;
    c = c * r2 + 1.0;
    precise float q = k - 4.0 * floor(k * 0.25);
    const bool odd = q - 2.0 * floor(q * half_) >= half_;
    precise float sr = odd ? c : s, cr = odd ? s : c;
    const bool sin_neg = q >= 1.5;
    const bool cos_neg = q >= half_ && q < 2.5;
    precise float sin_r = sin_neg ? zero - sr : sr;
    precise float cos_r = cos_neg ? zero - cr : cr;
    sin_x = sin_r;
    cos_x = cos_r;
}

// ---- Per-pixel slice directions and step jitter ------------------------------------------------
// The one place that decides them: path_abi.h's pixel_hash and the cell / block_slice /
// block_step / xi_slice / xi_step / phi lines of horizon_reference.cpp. A change there is a
// change here.

// Wellons' lowbias32 of the pixel and the seed in 32-bit uint arithmetic (wraps as on the CPU).
uint pixel_hash(uint x, uint y, uint seed) {
    uint h = (x * 0x9e3779b1u) ^ (y * 0x85ebca77u) ^ seed;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

// The pixel's slice rotation (x) and step jitter (y) in [0, 1), each stratified over 2x2 blocks:
// the block's hash picks a jitter (its top 24 bits, exact in float) and a permutation of the four
// cells, and the pixel takes its cell's stratum.
float stratum(uint cell, uint block) {
    precise float jitter = float(block >> 8) * 5.9604644775390625e-8; // 2^-24
    precise float xi = (float(cell ^ (block & 3u)) + jitter) * 0.25;
    return xi;
}
vec2 pixel_jitter(int x, int y) {
    const uint cell = uint(x & 1) + 2u * uint(y & 1);
    const uint block_slice = pixel_hash(uint(x) >> 1, uint(y) >> 1, u_seed);
    const uint block_step = pixel_hash(uint(x) >> 1, uint(y) >> 1, u_seed ^ 0x5bd1e995u);
    precise vec2 xi = vec2(stratum(cell, block_slice), stratum(cell, block_step));
    return xi;
}

// The screen angle of slice s of a pixel rotated by xi_slice.
float slice_angle(int s, float xi_slice) {
    precise float phi = (float(s) + xi_slice) * (kPi / float(u_slices));
    return phi;
}

// ---- horizon_reference.cpp ----------------------------------------------------------------------

// Left-to-right sums, the order of the CPU's dot3.
float dot3(vec3 a, vec3 b) {
    precise float r = a.x * b.x + a.y * b.y + a.z * b.z;
    return r;
}

// a(h), with cos(2h - gamma) = cos 2h cos gamma + sin 2h sin gamma from cos h and sin h.
float arc_measure(float h, float cos_h, float sin_h, float cos_g, float sin_g) {
    precise float cos_2h = 2.0 * cos_h * cos_h - 1.0;
    precise float sin_2h = 2.0 * sin_h * cos_h;
    precise float cos_2h_g = cos_2h * cos_g + sin_2h * sin_g;
    precise float a = 0.25 * ((cos_g - cos_2h_g) + 2.0 * h * sin_g);
    return a;
}

// (1 - t/R)^p; the caller has t < R.
float occlusion_falloff(float distance) {
    precise float base = 1.0 - distance * u_inv_radius;
    precise float w = 1.0;
    for (int i = 0; i < u_falloff_power; ++i) w = w * base;
    return w;
}

// coarse_texel: the pyramid texel that holds pixel (tx, ty) at the level for a step `offset`
// pixels out, its row offset by its level's base row, and its centre in pixels.
void coarse_texel(float offset, float tx, float ty, out float column, out float row,
                  out float centre_x, out float centre_y) {
    if (u_lod_levels == 0) {
        column = tx;
        row = ty;
        centre_x = tx + 0.5;
        centre_y = ty + 0.5;
        return;
    }
    precise float ratio = offset * u_inv_lod_pixels;
    precise float size = 1.0, inv_size = 1.0, base = 0.0, threshold = 1.0;
    for (int l = 1; l <= u_lod_levels; ++l) {
        const bool coarser = ratio >= threshold;
        size = coarser ? size * 2.0 : size;
        inv_size = coarser ? inv_size * 0.5 : inv_size;
        base = coarser ? u_lod_base_row[l] : base;
        threshold = threshold * 2.0;
    }
    precise float c = floor(tx * inv_size), r = floor(ty * inv_size);
    column = c;
    row = base + r;
    centre_x = (c + 0.5) * size;
    centre_y = (r + 0.5) * size;
}

void main() {
    const ivec2 size = u_size;
    const int x = int(gl_FragCoord.x), y = int(gl_FragCoord.y); // centres at +0.5: truncation
    precise vec4 centre = texelFetch(u_surface, ivec2(x, y), 0);
    if (!(centre.x > 0.0)) { // background: nothing to occlude
        o_ao = 1.0;
        return;
    }

    // F in eye space. dist is the view-space pre-pass's eye_inv_w (eye_distance of the depth),
    // ndc_x_inv_p00 its per-column factor, both as prepare_view_space evaluates them.
    precise float depth = texelFetch(u_depth, ivec2(x, y), 0).r;
    precise float dist = 1.0 / ((depth * 2.0 - 1.0) * u_inv_p32 + u_p22_over_p32);
    precise float u_tex = (float(x) + 0.5) / float(size.x);
    precise float ndc_x_inv_p00 = (u_tex * 2.0 - 1.0) * u_inv_p00;
    precise float v_tex = (float(y) + 0.5) / float(size.y);
    precise float ndc_y_inv_p11 = (v_tex * 2.0 - 1.0) * u_inv_p11;
    precise vec3 p = vec3(ndc_x_inv_p00 * dist, ndc_y_inv_p11 * dist, -dist);
    precise vec3 n;
    n.x = centre.y * u_half_size_p.x;
    n.y = centre.z * u_half_size_p.y;
    n.z = (n.x * ndc_x_inv_p00 + n.y * ndc_y_inv_p11) - centre.x;
    n = n * (1.0 / sqrt(dot3(n, n)));
    if (dot3(n, p) > 0.0) n = -n; // face the viewer
    precise vec3 v = p * (-1.0 / sqrt(dot3(p, p)));

    // The radius projected to the screen at F's distance, in pixels.
    precise float radius_px = u_radius * u_half_size_p.y / dist;
    precise vec2 xi = pixel_jitter(x, y);
    precise float xi_step = xi.y;
    precise float cx = float(x) + 0.5, cy = float(y) + 0.5;

    precise float occluded = 0.0, total = 0.0;
    for (int s = 0; s < u_slices; ++s) {
        precise float phi = slice_angle(s, xi.x);
        precise float cos_phi, sin_phi;
        det_sincos(phi, sin_phi, cos_phi);
        precise float dir_v = cos_phi * v.x + sin_phi * v.y;
        precise vec3 u = vec3(cos_phi - dir_v * v.x, sin_phi - dir_v * v.y, 0.0 - dir_v * v.z);
        u = u * (1.0 / sqrt(dot3(u, u)));
        precise float n_u = dot3(n, u), n_v = dot3(n, v);
        precise float projected = sqrt(n_u * n_u + n_v * n_v);
        if (!(projected > 0.0)) continue; // the normal is the slice's axis: the slice weighs 0
        precise float cos_g = n_v / projected, sin_g = n_u / projected;
        precise float gamma = det_atan2(n_u, n_v);

        precise float side_occluded[2] = float[2](0.0, 0.0), side_total[2] = float[2](0.0, 0.0);
        for (int side = 0; side < 2; ++side) {
            const bool positive = side == 0; // towards +(cos phi, sin phi): h > 0
            precise float h_lim = positive ? gamma + kHalfPi : gamma - kHalfPi;
            precise float cos_lim = positive ? -sin_g : sin_g;
            precise float sin_lim = positive ? cos_g : -cos_g;
            precise float cos_cur = cos_lim;
            precise float a_cur = arc_measure(h_lim, cos_lim, sin_lim, cos_g, sin_g);
            side_total[side] = a_cur;
            precise float t_prev = 0.0;
            for (int k = 0; k < u_steps; ++k) {
                precise float fraction = (float(k) + xi_step) * u_inv_steps;
                if (u_quadratic_spacing) fraction = fraction * fraction;
                precise float offset = fraction * radius_px;
                precise float signed_offset = positive ? offset : -offset;
                precise float qx = cx + signed_offset * cos_phi, qy = cy + signed_offset * sin_phi;
                // Off screen: no depth to test, unoccluded.
                if (!(qx >= 0.0 && qx < float(size.x) && qy >= 0.0 && qy < float(size.y)))
                    continue;
                // Plane fetch: the texel's surface plane intersected with q's view ray.
                precise float tx = floor(qx), ty = floor(qy);
                precise float column, row, centre_x, centre_y;
                coarse_texel(offset, tx, ty, column, row, centre_x, centre_y);
                precise vec4 texel = texelFetch(u_surface, ivec2(int(column), int(row)), 0);
                if (!(texel.x > 0.0)) continue; // background
                precise float rd =
                    (texel.x + texel.y * (qx - centre_x)) + texel.z * (qy - centre_y);
                if (!(rd > 0.0)) continue;
                // e = r(q) - F rd = rd (sample - F): one square root and one division.
                precise float ndc_x = qx * u_two_over_size.x - 1.0;
                precise float ndc_y = qy * u_two_over_size.y - 1.0;
                precise vec3 ray = vec3(ndc_x * u_inv_p00, ndc_y * u_inv_p11, -1.0);
                precise vec3 e = vec3(ray.x - p.x * rd, ray.y - p.y * rd, ray.z - p.z * rd);
                precise float e2 = dot3(e, e);
                precise float e_len = sqrt(e2);
                precise float inv_e_rd = 1.0 / (e_len * rd);
                precise float t = e_len > 0.0 ? e2 * inv_e_rd : 0.0;
                precise float t_before = t_prev < t ? t_prev : t;
                t_prev = t;
                // Within R, and above F's tangent plane by the bias (no self-occlusion).
                if (!(t < u_radius) || !(dot3(e, n) > u_bias_eye * rd)) continue;
                precise float inv_e = rd * inv_e_rd;
                precise float cos_h = dot3(e, v) * inv_e;
                cos_h = cos_h > 1.0 ? 1.0 : cos_h < -1.0 ? -1.0 : cos_h;
                if (!(cos_h > cos_cur)) continue; // not above the horizon so far
                precise float sin_h = dot3(e, u) * inv_e;
                precise float h_abs = det_acos(cos_h);
                precise float h = positive ? h_abs : -h_abs;
                precise float a = arc_measure(h, cos_h, sin_h, cos_g, sin_g);
                // Thickness: only the directions between the slab's back and front are hidden
                // where its back lies above the horizon so far.
                precise float a_low = a_cur;
                if (u_thickness_eye > 0.0) {
                    precise float sample_dist = 1.0 / rd;
                    precise vec3 smp = vec3(ray.x * sample_dist, ray.y * sample_dist,
                                            ray.z * sample_dist);
                    precise float back = 1.0 + u_thickness_eye / sqrt(dot3(smp, smp));
                    precise vec3 db =
                        vec3(smp.x * back - p.x, smp.y * back - p.y, smp.z * back - p.z);
                    precise float inv_db = 1.0 / sqrt(dot3(db, db));
                    precise float cos_b = dot3(db, v) * inv_db;
                    cos_b = cos_b > 1.0 ? 1.0 : cos_b < -1.0 ? -1.0 : cos_b;
                    precise float sin_b = dot3(db, u) * inv_db;
                    precise float hb_abs = det_acos(cos_b);
                    precise float a_back =
                        arc_measure(positive ? hb_abs : -hb_abs, cos_b, sin_b, cos_g, sin_g);
                    if (cos_b > cos_cur) a_low = cos_b < cos_h ? a_back : a;
                }
                // w at the hidden arc's mean distance between the two steps.
                precise float t_hit = 0.5 * (t_before + t);
                side_occluded[side] =
                    side_occluded[side] + occlusion_falloff(t_hit) * (a_low - a);
                cos_cur = cos_h;
                a_cur = a;
            }
        }
        precise float slice_occluded = side_occluded[0] + side_occluded[1];
        precise float slice_total = side_total[0] + side_total[1];
        occluded = occluded + projected * slice_occluded;
        total = total + projected * slice_total;
    }
    precise float ao = total > 0.0 ? 1.0 - occluded / total : 1.0;
    o_ao = ao;
}
