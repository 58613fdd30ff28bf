// The horizon method's SIMD twin of horizon_reference.cpp, written once against `Lanes` (simd.h)
// and included by one translation unit per ISA. Each block mirrors the reference line for line, in
// the same order of operations; where the reference skips (`continue`), the twin masks the lanes
// and adds exactly 0, which leaves every sum's bits as they were (no sum here is ever -0). The
// transcendentals are det_math_lanes.h's templates, whose scalar instances the reference calls.
#include "path_abi.h"
#include "simd.h"
#include "ssao/core/det_math_lanes.h"

namespace ssao::detail {
namespace {

namespace horizon {

using L = Lanes;
using F = L::F;
using M = L::M;
using I = L::I;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kHalfPi = 1.57079632679489661923f;

struct Vec3 {
    F x, y, z;
};
inline F dot3(const Vec3& a, const Vec3& b) {
    return L::add(L::add(L::mul(a.x, b.x), L::mul(a.y, b.y)), L::mul(a.z, b.z));
}
inline Vec3 scale3(const Vec3& v, F s) {
    return {L::mul(v.x, s), L::mul(v.y, s), L::mul(v.z, s)};
}

inline F arc_measure(F h, F cos_h, F sin_h, F cos_g, F sin_g) {
    const F two = L::set1(2.0f);
    const F cos_2h = L::sub(L::mul(L::mul(two, cos_h), cos_h), L::set1(1.0f));
    const F sin_2h = L::mul(L::mul(two, sin_h), cos_h);
    const F cos_2h_g = L::add(L::mul(cos_2h, cos_g), L::mul(sin_2h, sin_g));
    return L::mul(L::set1(0.25f), L::add(L::sub(cos_g, cos_2h_g), L::mul(L::mul(two, h), sin_g)));
}

inline F occlusion_falloff(const HorizonJob& j, F distance) {
    const F base = L::sub(L::set1(1.0f), L::mul(distance, L::set1(j.inv_radius)));
    F w = L::set1(1.0f);
    for (int i = 0; i < j.falloff_power; ++i) w = L::mul(w, base);
    return w;
}

inline I pixel_hash(I x, uint32_t y, uint32_t seed) {
    I h = L::ixor(L::imul(x, L::iset1(0x9e3779b1u)), L::iset1((y * 0x85ebca77u) ^ seed));
    h = L::ixor(h, L::isrl<16>(h));
    h = L::imul(h, L::iset1(0x7feb352du));
    h = L::ixor(h, L::isrl<15>(h));
    h = L::imul(h, L::iset1(0x846ca68bu));
    h = L::ixor(h, L::isrl<16>(h));
    return h;
}

// (cell ^ (block & 3) + jitter) / 4: the stratum the block's permutation gives the cell.
inline F stratum(I cell, I block) {
    const F jitter = L::mul(L::from_int(L::isrl<8>(block)), L::set1(0x1.0p-24f));
    const F index = L::from_int(L::ixor(cell, L::iand(block, L::iset1(3))));
    return L::mul(L::add(index, jitter), L::set1(0.25f));
}

// What a step needs of its pixel group and of its slice.
struct PixelFrame {
    Vec3 p, n, v;
    F cx, cy;
};
struct Slice {
    F cos_phi, sin_phi, cos_g, sin_g;
    Vec3 u;
    M valid;
};
// One side of a slice: its horizon (by its cosine and arc measure), the previous fetched step's
// e^2 and rd (its distance t, recomputed from them only where the horizon rises), the occlusion
// found so far.
struct Side {
    bool positive;
    F a_lim, cos_cur, a_cur, e2_prev, rd_prev, occluded;
};

inline Side start_side(bool positive, F gamma, F cos_g, F sin_g) {
    Side side;
    side.positive = positive;
    const F h_lim = positive ? L::add(gamma, L::set1(kHalfPi)) : L::sub(gamma, L::set1(kHalfPi));
    const F cos_lim = positive ? L::neg(sin_g) : sin_g;
    const F sin_lim = positive ? cos_g : L::neg(cos_g);
    side.a_lim = arc_measure(h_lim, cos_lim, sin_lim, cos_g, sin_g);
    side.cos_cur = cos_lim;
    side.a_cur = side.a_lim;
    side.e2_prev = L::zero(); // t = 0, as the reference's t_prev starts
    side.rd_prev = L::set1(1.0f);
    side.occluded = L::zero();
    return side;
}

// The reference's sample distance t = |e|^2 / (|e| rd), from e^2 and rd, in its order.
struct Distance {
    F t, inv_e_rd;
};
inline Distance sample_distance(F e2, F rd) {
    const F zero = L::zero();
    const F e_len = L::sqrt(e2);
    const F inv_e_rd = L::div(L::set1(1.0f), L::mul(e_len, rd));
    return {L::select(L::gt(e_len, zero), L::mul(e2, inv_e_rd), zero), inv_e_rd};
}

// The steps of a side are marched a chunk at a time in passes, so that each pass's iterations are
// short and independent: one step's whole chain (fetch, square root, division, acos, arc) is
// longer than the out-of-order window, and marched as one loop body the steps would run one after
// another at its latency. Only the horizon's running maximum carries a dependency from step to
// step.
//
// The horizon rises at few steps (on the five shared meshes at 1920x1080, 3 x 16: in 1-6 % of the
// lanes, and at 3-15 % of the steps in any lane of eight), so the square root and the division
// that give a step's distance and horizon cosine are taken only at steps where some lane may rise.
// That is decided without them, conservatively: a lane is ruled out only when the products of
// e^2, rd and the horizon cosine so far put the step beyond R or below the horizon by a relative
// margin of 1e-4, far above the few float roundings between those products and the reference's
// quotients, and only where every operand is far from underflow and overflow. So the steps whose
// exact values are skipped are steps where the reference's horizon does not rise, and every value
// that reaches the output is computed as the reference computes it.
constexpr int kChunk = 8;
constexpr float kRuleOutMargin = 1e-4f;
struct StepBatch {
    // Pass 1, every step.
    F rd[kChunk], e2[kChunk], e_v[kChunk], e_u[kChunk]; // e . v and e . u
    F ray_x[kChunk], ray_y[kChunk];                     // the view ray (thickness > 0 only)
    M fetched[kChunk]; // a surface point was found: its t is the side's last
    M above[kChunk];   // above F's tangent plane by the bias
    // Pass 2, only at steps where some lane may rise (exact[k]).
    bool exact[kChunk];
    F t[kChunk], cos_h[kChunk], sin_h[kChunk], a[kChunk];
    F cos_b[kChunk], a_back[kChunk]; // the slab's back (thickness > 0 only)
    M rises[kChunk];                 // an occluder above the horizon so far: the horizon rises
};

// Pass 1 of a step `signed_offset` pixels from the pixel centre along the slice: the surface point
// and its offset e from F. No branch: which lanes are masked off is data-dependent.
inline void fetch_step(const HorizonJob& j, const PixelFrame& px, const Slice& sl, F offset,
                       bool positive, StepBatch& b, int k) {
    const F one = L::set1(1.0f), zero = L::zero(), half = L::set1(0.5f);
    const F signed_offset = positive ? offset : L::neg(offset);
    const F qx = L::add(px.cx, L::mul(signed_offset, sl.cos_phi));
    const F qy = L::add(px.cy, L::mul(signed_offset, sl.sin_phi));
    M m = L::mand(L::mand(L::ge(qx, zero), L::lt(qx, L::set1(float(j.width)))),
                  L::mand(L::ge(qy, zero), L::lt(qy, L::set1(float(j.height)))));
    m = L::mand(m, sl.valid);
    const F tx = L::floor(qx), ty = L::floor(qy);
    F column = tx, row = ty, centre_x = L::add(tx, half), centre_y = L::add(ty, half);
    const F ratio = L::mul(offset, L::set1(j.inv_lod_pixels));
    // Level 0 in every lane (the steps near the pixel) is the full-resolution fetch, bit for bit.
    if (j.lod_levels > 0 && L::any(L::ge(ratio, one))) {
        // The reference's level, the number of thresholds 2^(l-1) <= ratio up to lod_levels, is
        // floor(log2 ratio) + 1 for ratio >= 1: the exponent field of ratio (ratio >= 1 is
        // normal) plus one, clamped. 2^l and 2^-l are built from their exponent fields, and level
        // l's first row 2 H' - 2 H' / 2^l (padded_rows) is exact in float, so every value is the
        // reference's.
        const F exponent_plus_one =
            L::from_int(L::iadd(L::isrl<23>(L::bits(ratio)), L::iset1(uint32_t(1 - 127))));
        const F max_level = L::set1(float(j.lod_levels));
        const F level =
            L::select(L::lt(ratio, one), zero,
                      L::select(L::gt(exponent_plus_one, max_level), max_level, exponent_plus_one));
        // 2^l has the exponent field 127 + l, 2^-l 127 - l = 127 ^ l (l <= kMaxLod < 128).
        const I l_field = L::imul(L::to_int(level), L::iset1(1u << 23));
        const F size = L::from_bits(L::iadd(l_field, L::iset1(127u << 23)));
        const F inv_size = L::from_bits(L::ixor(l_field, L::iset1(127u << 23)));
        const F rows = L::set1(j.lod_pyramid_rows);
        const F base = L::sub(rows, L::mul(rows, inv_size));
        column = L::floor(L::mul(tx, inv_size));
        const F level_row = L::floor(L::mul(ty, inv_size));
        row = L::add(base, level_row);
        centre_x = L::mul(L::add(column, half), size);
        centre_y = L::mul(L::add(level_row, half), size);
    }
    // Masked lanes load texel 0 (in bounds): every lane loads.
    const I index = L::imul_add(L::to_int(L::select(m, row, zero)), int(j.surface_stride),
                                L::to_int(L::select(m, column, zero)));
    F rd_texel, slope_x, slope_y;
    L::gather_texel3(j.surface, index, rd_texel, slope_x, slope_y);
    m = L::mand(m, L::gt(rd_texel, zero));
    const F rd = L::add(L::add(rd_texel, L::mul(slope_x, L::sub(qx, centre_x))),
                        L::mul(slope_y, L::sub(qy, centre_y)));
    m = L::mand(m, L::gt(rd, zero));
    // e = r(q) - F rd = rd (sample - F).
    const F ndc_x = L::sub(L::mul(qx, L::set1(j.two_over_width)), one);
    const F ndc_y = L::sub(L::mul(qy, L::set1(j.two_over_height)), one);
    const Vec3 ray = {L::mul(ndc_x, L::set1(j.inv_p00)), L::mul(ndc_y, L::set1(j.inv_p11)),
                      L::set1(-1.0f)};
    const Vec3 e = {L::sub(ray.x, L::mul(px.p.x, rd)), L::sub(ray.y, L::mul(px.p.y, rd)),
                    L::sub(ray.z, L::mul(px.p.z, rd))};
    b.rd[k] = rd;
    b.e2[k] = dot3(e, e);
    b.e_v[k] = dot3(e, px.v);
    b.e_u[k] = dot3(e, sl.u);
    b.fetched[k] = m;
    b.above[k] = L::mand(m, L::gt(dot3(e, px.n), L::mul(L::set1(j.bias_eye), rd)));
    if (j.thickness_eye > 0.0f) {
        b.ray_x[k] = ray.x;
        b.ray_y[k] = ray.y;
    }
}

// The lanes of step k that may rise above the horizon cos_cur, from products only (see above).
inline M may_rise(const HorizonJob& j, const StepBatch& b, int k, F cos_cur) {
    const F zero = L::zero();
    const F rd = b.rd[k], e2 = b.e2[k], e_v = b.e_v[k];
    const M in_range = L::mand(L::mand(L::gt(rd, L::set1(1e-15f)), L::lt(rd, L::set1(1e15f))),
                               L::mand(L::gt(e2, L::set1(1e-24f)), L::lt(e2, L::set1(1e24f))));
    // Beyond R: e^2 > (R rd)^2 (1 + margin), so t = |e| / rd > R.
    const F r_rd = L::mul(L::set1(j.radius), rd);
    const M beyond = L::mand(L::gt(r_rd, L::set1(1e-12f)),
                             L::gt(e2, L::mul(L::mul(r_rd, r_rd), L::set1(1.0f + kRuleOutMargin))));
    // Below the horizon: cos_h = (e . v) / |e| against c = cos_cur through (e . v)^2 and c^2 e^2.
    const F e_v2 = L::mul(e_v, e_v), c2e2 = L::mul(L::mul(cos_cur, cos_cur), e2);
    const M squares_ok = L::gt(c2e2, L::set1(1e-30f));
    // c >= 0: e . v <= 0, or (e . v)^2 < c^2 e^2 (1 - margin).
    const M below_pos =
        L::mor(L::le(e_v, zero),
               L::mand(squares_ok, L::lt(e_v2, L::mul(c2e2, L::set1(1.0f - kRuleOutMargin)))));
    // c < 0: e . v < 0 and (e . v)^2 > c^2 e^2 (1 + margin).
    const M below_neg =
        L::mand(L::lt(e_v, zero),
                L::mand(squares_ok, L::gt(e_v2, L::mul(c2e2, L::set1(1.0f + kRuleOutMargin)))));
    const M c_pos = L::ge(cos_cur, zero);
    const M below = L::mor(L::mand(c_pos, below_pos), L::mand(L::mnot(c_pos), below_neg));
    return L::mand(b.above[k], L::mnot(L::mand(in_range, L::mor(beyond, below))));
}

// The reference's exact values of step k in every lane: distance, horizon cosine and sine, and
// the slab's back.
inline void exact_step(const HorizonJob& j, const PixelFrame& px, const Slice& sl, StepBatch& b,
                       int k) {
    const F one = L::set1(1.0f);
    const F rd = b.rd[k];
    const Distance d = sample_distance(b.e2[k], rd);
    b.t[k] = d.t;
    const F inv_e = L::mul(rd, d.inv_e_rd);
    const F cos_h = L::mul(b.e_v[k], inv_e);
    b.cos_h[k] = L::select(L::gt(cos_h, one), one,
                           L::select(L::lt(cos_h, L::set1(-1.0f)), L::set1(-1.0f), cos_h));
    b.sin_h[k] = L::mul(b.e_u[k], inv_e);
    if (j.thickness_eye > 0.0f) {
        const Vec3 ray = {b.ray_x[k], b.ray_y[k], L::set1(-1.0f)};
        const F sample_dist = L::div(one, rd);
        const Vec3 sample = scale3(ray, sample_dist);
        const F back = L::add(one, L::div(L::set1(j.thickness_eye), L::sqrt(dot3(sample, sample))));
        const Vec3 db = {L::sub(L::mul(sample.x, back), px.p.x),
                         L::sub(L::mul(sample.y, back), px.p.y),
                         L::sub(L::mul(sample.z, back), px.p.z)};
        const F inv_db = L::div(one, L::sqrt(dot3(db, db)));
        const F cos_b = L::mul(dot3(db, px.v), inv_db);
        b.cos_b[k] = L::select(L::gt(cos_b, one), one,
                               L::select(L::lt(cos_b, L::set1(-1.0f)), L::set1(-1.0f), cos_b));
        b.a_back[k] = L::mul(dot3(db, sl.u), inv_db); // sin_b until pass 3
    }
}

// Pass 2, in step order: where the horizon rises (its cosine's running maximum over occluders
// within R), with the exact values taken only where some lane may rise.
inline void rise_step(const HorizonJob& j, const PixelFrame& px, const Slice& sl, StepBatch& b,
                      int k, F& cos_cur) {
    b.exact[k] = L::any(may_rise(j, b, k, cos_cur));
    if (!b.exact[k]) {
        b.rises[k] = L::lt(cos_cur, cos_cur); // none (cos_cur is never NaN)
        return;
    }
    exact_step(j, px, sl, b, k);
    const M occluder = L::mand(b.above[k], L::lt(b.t[k], L::set1(j.radius)));
    b.rises[k] = L::mand(occluder, L::gt(b.cos_h[k], cos_cur));
    cos_cur = L::select(b.rises[k], b.cos_h[k], cos_cur);
}

// Pass 3: the arc measures a(h) of the horizon (and of the slab's back), only for the steps where
// it rises in some lane: no other lane's a is ever read.
inline void arc_step(const HorizonJob& j, const Slice& sl, bool positive, StepBatch& b, int k) {
    if (!b.exact[k] || !L::any(b.rises[k])) return;
    const F h_abs = det::acos<L>(b.cos_h[k]);
    b.a[k] =
        arc_measure(positive ? h_abs : L::neg(h_abs), b.cos_h[k], b.sin_h[k], sl.cos_g, sl.sin_g);
    if (j.thickness_eye > 0.0f) {
        const F hb_abs = det::acos<L>(b.cos_b[k]);
        b.a_back[k] = arc_measure(positive ? hb_abs : L::neg(hb_abs), b.cos_b[k], b.a_back[k],
                                  sl.cos_g, sl.sin_g);
    }
}

// Pass 4, in step order: the arc each rise hides, weighted by w at the hidden arc's distance, the
// mean of this step's t and the previous fetched step's (recomputed from its e^2 and rd: the same
// bits the reference carries).
inline void occlusion_step(const HorizonJob& j, const StepBatch& b, int k, Side& side) {
    const F zero = L::zero(), half = L::set1(0.5f);
    if (b.exact[k] && L::any(b.rises[k])) {
        const M m = b.rises[k];
        const F t = b.t[k];
        const F t_prev = sample_distance(side.e2_prev, side.rd_prev).t;
        const F t_before = L::select(L::lt(t_prev, t), t_prev, t);
        const F a = b.a[k];
        F a_low = side.a_cur;
        if (j.thickness_eye > 0.0f)
            a_low = L::select(L::gt(b.cos_b[k], side.cos_cur),
                              L::select(L::lt(b.cos_b[k], b.cos_h[k]), b.a_back[k], a), a_low);
        const F t_hit = L::mul(half, L::add(t_before, t));
        const F contribution = L::mul(occlusion_falloff(j, t_hit), L::sub(a_low, a));
        side.occluded = L::add(side.occluded, L::select(m, contribution, zero));
        side.cos_cur = L::select(m, b.cos_h[k], side.cos_cur);
        side.a_cur = L::select(m, a, side.a_cur);
    }
    side.e2_prev = L::select(b.fetched[k], b.e2[k], side.e2_prev);
    side.rd_prev = L::select(b.fetched[k], b.rd[k], side.rd_prev);
}

// One group of L::kWidth pixels of row y from x0.
inline F group_ao(const HorizonJob& j, int x0, int y) {
    const F one = L::set1(1.0f), zero = L::zero(), half = L::set1(0.5f);
    const size_t at = size_t(y) * j.stride + size_t(x0);
    // Lanes past the width (the row's last group) read texel 0 of the row; their output lands in
    // the row padding.
    const F columns = L::add(L::set1(float(x0)), L::iota());
    const M inside = L::lt(columns, L::set1(float(j.width)));
    F rd_centre, slope_x, slope_y;
    L::gather_texel3(j.surface + 4 * size_t(y) * j.surface_stride,
                     L::to_int(L::select(inside, columns, zero)), rd_centre, slope_x, slope_y);
    const M foreground = L::mand(inside, L::gt(rd_centre, zero));
    if (!L::any(foreground)) return one;

    const F dist = L::load(j.eye_inv_w + at);
    const float ndc_y_inv_p11 = j.ndc_y_inv_p11[y];
    const F ndc_x_inv_p00 = L::load(j.ndc_x_inv_p00 + size_t(x0));
    const Vec3 p = {L::mul(ndc_x_inv_p00, dist), L::mul(L::set1(ndc_y_inv_p11), dist),
                    L::neg(dist)};
    Vec3 n;
    n.x = L::mul(slope_x, L::set1(j.half_width_p00));
    n.y = L::mul(slope_y, L::set1(j.half_height_p11));
    n.z =
        L::sub(L::add(L::mul(n.x, ndc_x_inv_p00), L::mul(n.y, L::set1(ndc_y_inv_p11))), rd_centre);
    n = scale3(n, L::div(one, L::sqrt(dot3(n, n))));
    const M away = L::gt(dot3(n, p), zero);
    n = {L::select(away, L::neg(n.x), n.x), L::select(away, L::neg(n.y), n.y),
         L::select(away, L::neg(n.z), n.z)};
    const Vec3 v = scale3(p, L::div(L::set1(-1.0f), L::sqrt(dot3(p, p))));

    const F radius_px = L::div(L::set1(j.radius * j.half_height_p11), dist);
    const I xs = L::iadd(L::iset1(uint32_t(x0)), L::iota_i());
    const I cell = L::iadd(L::iand(xs, L::iset1(1)), L::iset1(2u * uint32_t(y & 1)));
    const I block_slice = pixel_hash(L::isrl<1>(xs), uint32_t(y) >> 1, j.seed);
    const I block_step = pixel_hash(L::isrl<1>(xs), uint32_t(y) >> 1, j.seed ^ 0x5bd1e995u);
    const F xi_slice = stratum(cell, block_slice);
    const F xi_step = stratum(cell, block_step);
    const PixelFrame px{p, n, v, L::add(L::from_int(xs), half), L::set1(float(y) + 0.5f)};

    F occluded = zero, total = zero;
    for (int s = 0; s < j.slices; ++s) {
        const F phi = L::mul(L::add(L::set1(float(s)), xi_slice), L::set1(kPi / float(j.slices)));
        F cos_phi, sin_phi;
        det::sincos<L>(phi, sin_phi, cos_phi);
        const F dir_v = L::add(L::mul(cos_phi, v.x), L::mul(sin_phi, v.y));
        Vec3 u = {L::sub(cos_phi, L::mul(dir_v, v.x)), L::sub(sin_phi, L::mul(dir_v, v.y)),
                  L::sub(zero, L::mul(dir_v, v.z))};
        u = scale3(u, L::div(one, L::sqrt(dot3(u, u))));
        const F n_u = dot3(n, u), n_v = dot3(n, v);
        const F projected = L::sqrt(L::add(L::mul(n_u, n_u), L::mul(n_v, n_v)));
        const M slice_valid = L::mand(foreground, L::gt(projected, zero));
        if (!L::any(slice_valid)) continue;
        const F cos_g = L::div(n_v, projected), sin_g = L::div(n_u, projected);
        const F gamma = det::atan2<L>(n_u, n_v);

        // The two sides are independent until their sum: marched together, chunk by chunk.
        Side sides[2] = {start_side(true, gamma, cos_g, sin_g),
                         start_side(false, gamma, cos_g, sin_g)};
        const Slice slice{cos_phi, sin_phi, cos_g, sin_g, u, slice_valid};
        for (int k0 = 0; k0 < j.steps; k0 += kChunk) {
            const int count = j.steps - k0 < kChunk ? j.steps - k0 : kChunk;
            StepBatch batch[2];
            for (int k = 0; k < count; ++k) {
                const F fraction =
                    L::mul(L::add(L::set1(float(k0 + k)), xi_step), L::set1(j.inv_steps));
                const F offset =
                    L::mul(j.quadratic_spacing ? L::mul(fraction, fraction) : fraction, radius_px);
                fetch_step(j, px, slice, offset, true, batch[0], k);
                fetch_step(j, px, slice, offset, false, batch[1], k);
            }
            F cos_scan[2] = {sides[0].cos_cur, sides[1].cos_cur};
            for (int k = 0; k < count; ++k) {
                rise_step(j, px, slice, batch[0], k, cos_scan[0]);
                rise_step(j, px, slice, batch[1], k, cos_scan[1]);
            }
            for (int k = 0; k < count; ++k) {
                arc_step(j, slice, true, batch[0], k);
                arc_step(j, slice, false, batch[1], k);
            }
            for (int k = 0; k < count; ++k) {
                occlusion_step(j, batch[0], k, sides[0]);
                occlusion_step(j, batch[1], k, sides[1]);
            }
        }
        const F slice_occluded = L::add(sides[0].occluded, sides[1].occluded);
        const F slice_total = L::add(sides[0].a_lim, sides[1].a_lim);
        occluded =
            L::add(occluded, L::select(slice_valid, L::mul(projected, slice_occluded), zero));
        total = L::add(total, L::select(slice_valid, L::mul(projected, slice_total), zero));
    }
    const F ao = L::select(L::gt(total, zero), L::sub(one, L::div(occluded, total)), one);
    return L::select(foreground, ao, one);
}

} // namespace horizon

void horizon_rows(const HorizonJob& j, int x0, int x1, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
        float* out = j.out + size_t(y) * j.stride;
        for (int x = x0; x < x1; x += horizon::L::kWidth)
            horizon::L::store(out + x, horizon::group_ao(j, x, y));
    }
}

} // namespace
} // namespace ssao::detail
