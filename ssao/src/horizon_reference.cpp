// The horizon method's scalar reference, one pixel at a time: the oracle its SIMD twin
// (horizon_simd.inl) is tested against bit for bit, so every expression fixes an order of
// operations. No FMA (-ffp-contract=off), no approximate reciprocals, no libm: acos, atan2, sin and
// cos are the project's own (ssao/core/det_math.h).
//
// It estimates the integral the ray-traced reference computes (reference/README.md):
//   AO = 1 - (1/pi) * integral over the hemisphere about n of w(t) cos(theta),
// with w(t) = (1 - t/R)^p for the first hit at t < R. As in GTAO (Jimenez et al. 2016), the
// hemisphere is cut into slices through the view vector v; in a slice a direction is its angle h
// from v, the projected normal makes the angle gamma with v, and the cosine-weighted measure of the
// directions between 0 and h is (their eq. 10)
//   a(h) = (-cos(2h - gamma) + cos(gamma) + 2 h sin(gamma)) / 4,
// so a whole unoccluded slice weighs a(gamma + pi/2) + a(gamma - pi/2) = cos(gamma) + gamma
// sin(gamma) times the projected normal's length. Marching each side of the slice outwards, every
// depth sample that rises above the horizon found so far hides the arc between the two horizons;
// that arc's first hit is the sample, so it is weighted by w at the sample's distance (not a lerp
// of the horizon cosine), which is the reference's (1 - t/R)^p.
#include "path_abi.h"
#include "ssao/core/det_math.h"

namespace ssao::detail {

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kHalfPi = 1.57079632679489661923f;

struct Vec3 {
    float x, y, z;
};
// Left-to-right sums: the order the SIMD twin uses.
inline float dot3(const Vec3& a, const Vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 scale3(const Vec3& v, float s) {
    return {v.x * s, v.y * s, v.z * s};
}

// a(h) above, with cos(2h - gamma) = cos 2h cos gamma + sin 2h sin gamma from cos h and sin h.
inline float arc_measure(float h, float cos_h, float sin_h, float cos_g, float sin_g) {
    const float cos_2h = 2.0f * cos_h * cos_h - 1.0f;
    const float sin_2h = 2.0f * sin_h * cos_h;
    const float cos_2h_g = cos_2h * cos_g + sin_2h * sin_g;
    return 0.25f * ((cos_g - cos_2h_g) + 2.0f * h * sin_g);
}

// (1 - t/R)^p; the caller has t < R.
inline float occlusion_falloff(const HorizonJob& j, float distance) {
    const float base = 1.0f - distance * j.inv_radius;
    float w = 1.0f;
    for (int i = 0; i < j.falloff_power; ++i) w = w * base;
    return w;
}

// The pyramid texel that holds pixel (tx, ty) at the level for a step `offset` pixels out: level
// l >= 1 from lod_pixels 2^(l-1) on. Powers of two throughout, so every product is exact, and
// level 0 gives the pixel itself and its centre (tx + 1/2, ty + 1/2).
struct CoarseTexel {
    float column, row, centre_x, centre_y;
};
inline CoarseTexel coarse_texel(const HorizonJob& j, float offset, float tx, float ty) {
    if (j.lod_levels == 0) return {tx, ty, tx + 0.5f, ty + 0.5f};
    const float ratio = offset * j.inv_lod_pixels;
    float size = 1.0f, inv_size = 1.0f, base = 0.0f, threshold = 1.0f;
    for (int l = 1; l <= j.lod_levels; ++l) {
        const bool coarser = ratio >= threshold;
        size = coarser ? size * 2.0f : size;
        inv_size = coarser ? inv_size * 0.5f : inv_size;
        base = coarser ? j.lod_base_row[l] : base;
        threshold = threshold * 2.0f;
    }
    const float column = __builtin_floorf(tx * inv_size), row = __builtin_floorf(ty * inv_size);
    return {column, base + row, (column + 0.5f) * size, (row + 0.5f) * size};
}

float ambient_occlusion(const HorizonJob& j, int x, int y) {
    const size_t at = size_t(y) * j.stride + size_t(x);
    const float* centre = j.surface + 4 * (size_t(y) * j.surface_stride + size_t(x));
    if (!(centre[0] > 0.0f)) return 1.0f; // background: nothing to occlude

    // F in eye space (the seed method's set-up, same bits), and its geometric normal from the
    // pixel's screen-space plane: with rd = 1 / distance = n . r(q) / c along the view ray r(q) of
    // window point q, the steps of rd per pixel are n_x 2 / (W P00) and n_y 2 / (H P11) over c.
    const float dist = j.eye_inv_w[at];
    const float ndc_y_inv_p11 = j.ndc_y_inv_p11[y];
    const float ndc_x_inv_p00 = j.ndc_x_inv_p00[x];
    const Vec3 p = {ndc_x_inv_p00 * dist, ndc_y_inv_p11 * dist, -dist};
    Vec3 n;
    n.x = centre[1] * j.half_width_p00;
    n.y = centre[2] * j.half_height_p11;
    n.z = (n.x * ndc_x_inv_p00 + n.y * ndc_y_inv_p11) - centre[0];
    n = scale3(n, 1.0f / __builtin_sqrtf(dot3(n, n)));
    if (dot3(n, p) > 0.0f) n = {-n.x, -n.y, -n.z}; // face the viewer
    const Vec3 v = scale3(p, -1.0f / __builtin_sqrtf(dot3(p, p)));

    // The radius projected to the screen at F's distance, in pixels.
    const float radius_px = j.radius * j.half_height_p11 / dist;
    // The slice rotation and the step jitter, each stratified over 2x2 pixel blocks: the block's
    // hash picks a jitter and a permutation of its four cells, and the pixel takes the stratum of
    // its cell, so any 2x2 block (and so any 3x3 blur footprint) holds four evenly spread rotations
    // and jitters. Hashed per block, so no tile repeats (no rings).
    const uint32_t cell = uint32_t(x & 1) + 2u * uint32_t(y & 1);
    const uint32_t block_slice = pixel_hash(uint32_t(x) >> 1, uint32_t(y) >> 1, j.seed);
    const uint32_t block_step =
        pixel_hash(uint32_t(x) >> 1, uint32_t(y) >> 1, j.seed ^ 0x5bd1e995u);
    const float xi_slice =
        (float(cell ^ (block_slice & 3u)) + float(block_slice >> 8) * 0x1.0p-24f) * 0.25f;
    const float xi_step =
        (float(cell ^ (block_step & 3u)) + float(block_step >> 8) * 0x1.0p-24f) * 0.25f;
    const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;

    float occluded = 0.0f, total = 0.0f;
    for (int s = 0; s < j.slices; ++s) {
        // The slice: screen direction (cos phi, sin phi), which is also its eye-space direction
        // parallel to the image plane, and u, its unit direction in the slice orthogonal to v.
        const float phi = (float(s) + xi_slice) * (kPi / float(j.slices));
        float cos_phi, sin_phi;
        sincos_deterministic(phi, sin_phi, cos_phi);
        const float dir_v = cos_phi * v.x + sin_phi * v.y;
        Vec3 u = {cos_phi - dir_v * v.x, sin_phi - dir_v * v.y, 0.0f - dir_v * v.z};
        u = scale3(u, 1.0f / __builtin_sqrtf(dot3(u, u)));
        const float n_u = dot3(n, u), n_v = dot3(n, v);
        const float projected = __builtin_sqrtf(n_u * n_u + n_v * n_v);
        if (!(projected > 0.0f)) continue; // the normal is the slice's axis: the slice weighs 0
        const float cos_g = n_v / projected, sin_g = n_u / projected;
        const float gamma = atan2_deterministic(n_u, n_v);

        float side_occluded[2] = {0.0f, 0.0f}, side_total[2];
        for (int side = 0; side < 2; ++side) {
            const bool positive = side == 0; // towards +(cos phi, sin phi): h > 0
            // The horizon starts at the tangent plane, h = gamma +- pi/2; it is tracked by its
            // cosine (h rises towards v on either side, so a higher horizon has a larger cos h).
            const float h_lim = positive ? gamma + kHalfPi : gamma - kHalfPi;
            const float cos_lim = positive ? -sin_g : sin_g;
            const float sin_lim = positive ? cos_g : -cos_g;
            float cos_cur = cos_lim;
            float a_cur = arc_measure(h_lim, cos_lim, sin_lim, cos_g, sin_g);
            side_total[side] = a_cur;
            // Distance of the previous step's surface point: the newly hidden arc's first hits
            // lie on the surface between the previous step and this one.
            float t_prev = 0.0f;
            for (int k = 0; k < j.steps; ++k) {
                float fraction = (float(k) + xi_step) * j.inv_steps;
                if (j.quadratic_spacing) fraction = fraction * fraction;
                const float offset = fraction * radius_px;
                const float signed_offset = positive ? offset : -offset;
                const float qx = cx + signed_offset * cos_phi, qy = cy + signed_offset * sin_phi;
                // Off screen: no depth to test, unoccluded (as the seed method's borders).
                if (!(qx >= 0.0f && qx < float(j.width) && qy >= 0.0f && qy < float(j.height)))
                    continue;
                // Plane fetch: the texel's surface plane intersected with q's view ray.
                const float tx = __builtin_floorf(qx), ty = __builtin_floorf(qy);
                const CoarseTexel c = coarse_texel(j, offset, tx, ty);
                const float* texel =
                    j.surface + 4 * (size_t(c.row) * j.surface_stride + size_t(c.column));
                if (!(texel[0] > 0.0f)) continue; // background
                const float rd =
                    (texel[0] + texel[1] * (qx - c.centre_x)) + texel[2] * (qy - c.centre_y);
                if (!(rd > 0.0f)) continue;
                // The sample is q's view ray r(q) = (ndc_x / P00, ndc_y / P11, -1) over rd, so
                // e = r(q) - F rd = rd (sample - F) points at it without a division by rd, and one
                // division gives both 1 / |sample - F| = rd / (|e| rd) and t = |sample - F| =
                // |e|^2 / (|e| rd): the step's divider work is one square root and one division.
                const float ndc_x = qx * j.two_over_width - 1.0f;
                const float ndc_y = qy * j.two_over_height - 1.0f;
                const Vec3 ray = {ndc_x * j.inv_p00, ndc_y * j.inv_p11, -1.0f};
                const Vec3 e = {ray.x - p.x * rd, ray.y - p.y * rd, ray.z - p.z * rd};
                const float e2 = dot3(e, e);
                const float e_len = __builtin_sqrtf(e2);
                const float inv_e_rd = 1.0f / (e_len * rd);
                const float t = e_len > 0.0f ? e2 * inv_e_rd : 0.0f;
                const float t_before = t_prev < t ? t_prev : t;
                t_prev = t;
                // Within R, and above F's tangent plane by the bias (no self-occlusion; the
                // plane test scaled by rd > 0).
                if (!(t < j.radius) || !(dot3(e, n) > j.bias_eye * rd)) continue;
                // The horizon's angle h from v, by its cosine and signed sine: the sample lies in
                // the slice's plane, spanned by v and u.
                const float inv_e = rd * inv_e_rd;
                float cos_h = dot3(e, v) * inv_e;
                cos_h = cos_h > 1.0f ? 1.0f : cos_h < -1.0f ? -1.0f : cos_h;
                if (!(cos_h > cos_cur)) continue; // not above the horizon so far
                const float sin_h = dot3(e, u) * inv_e;
                const float h_abs = acos_deterministic(cos_h);
                const float h = positive ? h_abs : -h_abs;
                const float a = arc_measure(h, cos_h, sin_h, cos_g, sin_g);
                // Thickness: the surface is a slab thickness_eye deep along its view ray. Where its
                // back lies above the horizon so far, the directions between the two pass behind
                // it, and only those between the back and the front are hidden (the horizon still
                // rises to the front: what passes behind is not looked at again).
                float a_low = a_cur;
                if (j.thickness_eye > 0.0f) {
                    const float sample_dist = 1.0f / rd;
                    const Vec3 sample = scale3(ray, sample_dist);
                    const float back =
                        1.0f + j.thickness_eye / __builtin_sqrtf(dot3(sample, sample));
                    const Vec3 db = {sample.x * back - p.x, sample.y * back - p.y,
                                     sample.z * back - p.z};
                    const float inv_db = 1.0f / __builtin_sqrtf(dot3(db, db));
                    float cos_b = dot3(db, v) * inv_db;
                    cos_b = cos_b > 1.0f ? 1.0f : cos_b < -1.0f ? -1.0f : cos_b;
                    const float sin_b = dot3(db, u) * inv_db;
                    const float hb_abs = acos_deterministic(cos_b);
                    const float a_back =
                        arc_measure(positive ? hb_abs : -hb_abs, cos_b, sin_b, cos_g, sin_g);
                    if (cos_b > cos_cur) a_low = cos_b < cos_h ? a_back : a;
                }
                // The hidden arc's hits are spread between the two steps: w at their mean
                // distance (for w linear in t, the mean of w over a uniform spread).
                const float t_hit = 0.5f * (t_before + t);
                side_occluded[side] =
                    side_occluded[side] + occlusion_falloff(j, t_hit) * (a_low - a);
                cos_cur = cos_h;
                a_cur = a;
            }
        }
        const float slice_occluded = side_occluded[0] + side_occluded[1];
        const float slice_total = side_total[0] + side_total[1];
        occluded = occluded + projected * slice_occluded;
        total = total + projected * slice_total;
    }
    return total > 0.0f ? 1.0f - occluded / total : 1.0f;
}

} // namespace

void horizon_rows_reference(const HorizonJob& j, int x0, int x1, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
        float* out = j.out + size_t(y) * j.stride;
        for (int x = x0; x < x1; ++x) out[x] = ambient_occlusion(j, x, y);
    }
}

} // namespace ssao::detail
