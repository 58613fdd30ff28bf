// The seed method's SIMD twin of seed_reference.cpp, written once against `Lanes` (simd.h) and
// included by one translation unit per ISA. Each block mirrors the reference line for line, in the
// same order of operations, so all paths give the same bits. Lanes past the image width compute
// junk into the row padding (rows are padded to 16 floats), which nothing reads.
//
// Several pixel groups are interleaved in the sample loop: the gathers miss the caches and the
// arithmetic is a dependency chain, so independent groups keep the core busy while one waits.
#include "path_abi.h"
#include "simd.h"

namespace ssao::detail {
namespace {

using L = Lanes;
using F = L::F;
using M = L::M;

struct V3 {
    F x, y, z;
};
inline F dot3(const V3& a, const V3& b) {
    return L::add(L::add(L::mul(a.x, b.x), L::mul(a.y, b.y)), L::mul(a.z, b.z));
}
inline V3 cross3(const V3& a, const V3& b) {
    return {L::sub(L::mul(a.y, b.z), L::mul(a.z, b.y)), L::sub(L::mul(a.z, b.x), L::mul(a.x, b.z)),
            L::sub(L::mul(a.x, b.y), L::mul(a.y, b.x))};
}
inline V3 scale3(const V3& v, F s) {
    return {L::mul(v.x, s), L::mul(v.y, s), L::mul(v.z, s)};
}
inline V3 sub3(const V3& a, const V3& b) {
    return {L::sub(a.x, b.x), L::sub(a.y, b.y), L::sub(a.z, b.z)};
}
inline V3 select3(M m, const V3& a, const V3& b) {
    return {L::select(m, a.x, b.x), L::select(m, a.y, b.y), L::select(m, a.z, b.z)};
}

inline F occlusion_falloff(const SeedJob& j, F distance) {
    const F t = L::mul(distance, L::set1(j.inv_radius));
    const F base = L::sub(L::set1(1.0f), t);
    F w = L::set1(1.0f);
    for (int i = 0; i < j.falloff_power; ++i) w = L::mul(w, base);
    return L::select(L::lt(t, L::set1(1.0f)), w, L::zero());
}

// The per-group state that lives across the sample loop.
struct PixelGroup {
    M foreground;
    V3 p, n, t, b, rvec;
    F occlusion;
};

inline PixelGroup begin_group(const SeedJob& j, int x0, int y, float ndc_y_inv_p11) {
    PixelGroup g;
    const size_t row = size_t(y) * j.stride;
    const F depth = L::load(j.depth + row + size_t(x0));
    g.foreground = L::lt(depth, L::set1(1.0f));
    g.occlusion = L::zero();
    // A group of background pixels needs nothing more: the caller skips its samples and its AO is
    // 1 as in the reference (the set-up's divisions and square root are most of its cost).
    if (!L::any(g.foreground)) return g;

    // reconstruct_eye_position of the reference, its factors precomputed with the same bits: 1 / w
    // per pixel (SeedJob::eye_inv_w), ndc_x inv_p00 per column, ndc_y inv_p11 per row.
    const F inv_w = L::load(j.eye_inv_w + row + size_t(x0));
    g.p = {L::mul(L::load(j.ndc_x_inv_p00 + size_t(x0)), inv_w),
           L::mul(L::set1(ndc_y_inv_p11), inv_w), L::neg(inv_w)};

    const float* noise = j.noise_rows + 3 * size_t(y % j.noise_size) * j.stride + size_t(x0);
    g.rvec = {L::load(noise), L::load(noise + j.stride), L::load(noise + 2 * j.stride)};

    if (j.hemisphere) {
        V3 n = {L::load(j.nx + row + size_t(x0)), L::load(j.ny + row + size_t(x0)),
                L::load(j.nz + row + size_t(x0))};
        const M away = L::gt(dot3(n, g.p), L::zero());
        n = select3(away, V3{L::neg(n.x), L::neg(n.y), L::neg(n.z)}, n);
        V3 t = sub3(g.rvec, scale3(n, dot3(g.rvec, n)));
        F t2 = dot3(t, t);
        const M parallel = L::mnot(L::gt(t2, L::set1(1e-6f)));
        if (L::any(parallel)) {
            const M use_xy = L::gt(L::abs(n.x), L::set1(0.5f));
            const V3 alt =
                select3(use_xy, V3{L::neg(n.y), n.x, L::zero()}, V3{L::zero(), L::neg(n.z), n.y});
            t = select3(parallel, alt, t);
            t2 = L::select(parallel, dot3(alt, alt), t2);
        }
        g.t = scale3(t, L::div(L::set1(1.0f), L::sqrt(t2)));
        g.n = n;
        g.b = cross3(n, g.t);
    }
    return g;
}

// A sample is taken in two halves so that the caller can issue the first half (projection, texel,
// gather) of every interleaved group before it waits on any gather: the division-to-gather chain
// of one group then overlaps those of the others instead of relying on the reorder window.
struct SampleProbe {
    F sample_depth; // A: the eye z of the sample
    F tex_x, tex_y; // the texel it projects to
    F occluder_inv_w;
    M valid; // in front of the eye and on screen, for a foreground pixel
};

// Step 2 and 3: the sample, its texel, the occluder's depth. False when no lane is valid.
inline bool probe_sample(const SeedJob& j, const PixelGroup& g, int i, SampleProbe& q) {
    const F kx = L::set1(j.kx[i]), ky = L::set1(j.ky[i]), kz = L::set1(j.kz[i]);
    V3 dir;
    if (j.hemisphere) {
        dir = {L::add(L::add(L::mul(g.t.x, kx), L::mul(g.b.x, ky)), L::mul(g.n.x, kz)),
               L::add(L::add(L::mul(g.t.y, kx), L::mul(g.b.y, ky)), L::mul(g.n.y, kz)),
               L::add(L::add(L::mul(g.t.z, kx), L::mul(g.b.z, ky)), L::mul(g.n.z, kz))};
    } else {
        const F d2 = L::mul(L::set1(2.0f), dot3(V3{kx, ky, kz}, g.rvec));
        dir = sub3(V3{kx, ky, kz}, scale3(g.rvec, d2));
    }
    const F radius = L::set1(j.radius);
    const V3 s = {L::add(g.p.x, L::mul(dir.x, radius)), L::add(g.p.y, L::mul(dir.y, radius)),
                  L::add(g.p.z, L::mul(dir.z, radius))};
    q.sample_depth = s.z;

    const F clip_w = L::neg(s.z);
    M valid = L::mand(g.foreground, L::gt(clip_w, L::zero()));
    const F inv_clip_w = L::div(L::set1(1.0f), clip_w);
    const F sx = L::mul(L::mul(L::set1(j.p00), s.x), inv_clip_w);
    const F sy = L::mul(L::mul(L::set1(j.p11), s.y), inv_clip_w);
    const F half = L::set1(0.5f);
    const F w = L::set1(float(j.width)), h = L::set1(float(j.height));
    q.tex_x = L::floor(L::mul(L::add(L::mul(sx, half), half), w));
    q.tex_y = L::floor(L::mul(L::add(L::mul(sy, half), half), h));
    valid = L::mand(valid, L::mand(L::mand(L::ge(q.tex_x, L::zero()), L::lt(q.tex_x, w)),
                                   L::mand(L::ge(q.tex_y, L::zero()), L::lt(q.tex_y, h))));
    q.valid = valid;
    if (!L::any(valid)) return false;
    // Invalid lanes may hold huge or NaN coordinates: their index is never dereferenced.
    const L::I index = L::imul_add(L::to_int(L::select(valid, q.tex_y, L::zero())), int(j.stride),
                                   L::to_int(L::select(valid, q.tex_x, L::zero())));
    // The reference computes 1 / w' of the occluder from its depth B; the kernels gather the same
    // bits precomputed once per pixel (SeedJob::eye_inv_w), saving a division per sample.
    q.occluder_inv_w = L::gather(j.eye_inv_w, index, valid, L::set1(1.0f));
    return true;
}

// Steps 4 and 5: the depth test and the occluder's distance-weighted contribution.
inline void score_sample(const SeedJob& j, PixelGroup& g, const SampleProbe& q) {
    const F one = L::set1(1.0f), half = L::set1(0.5f);
    const F ox = L::sub(L::mul(L::add(q.tex_x, half), L::set1(j.two_over_width)), one);
    const F oy = L::sub(L::mul(L::add(q.tex_y, half), L::set1(j.two_over_height)), one);
    const V3 o = {L::mul(L::mul(ox, L::set1(j.inv_p00)), q.occluder_inv_w),
                  L::mul(L::mul(oy, L::set1(j.inv_p11)), q.occluder_inv_w),
                  L::neg(q.occluder_inv_w)};
    const V3 d = sub3(o, g.p);
    M occluded = L::ge(o.z, L::add(q.sample_depth, L::set1(j.bias_eye)));
    if (j.hemisphere) occluded = L::mand(occluded, L::gt(dot3(d, g.n), L::set1(j.bias_eye)));
    occluded = L::mand(q.valid, occluded);
    const F distance = L::sqrt(dot3(d, d));
    const F weight = occlusion_falloff(j, distance);
    g.occlusion = L::add(g.occlusion, L::select(occluded, weight, L::zero()));
}

constexpr int kGroups = 8; // interleaved pixel groups per step

void seed_rows(const SeedJob& j, int x0, int x1, int y0, int y1) {
    const F one = L::set1(1.0f);
    const F samples = L::set1(float(j.samples));
    for (int y = y0; y < y1; ++y) {
        float* out = j.out + size_t(y) * j.stride;
        const float v = (float(y) + 0.5f) / float(j.height);
        const float ndc_y_inv_p11 = (v * 2.0f - 1.0f) * j.inv_p11;
        for (int x = x0; x < x1; x += kGroups * L::kWidth) {
            PixelGroup g[kGroups];
            int groups = 0, active[kGroups], n_active = 0;
            for (; groups < kGroups && x + groups * L::kWidth < x1; ++groups) {
                g[groups] = begin_group(j, x + groups * L::kWidth, y, ndc_y_inv_p11);
                if (L::any(g[groups].foreground)) active[n_active++] = groups;
            }
            for (int i = 0; i < j.samples; ++i) {
                SampleProbe q[kGroups];
                bool live[kGroups];
                for (int a = 0; a < n_active; ++a) live[a] = probe_sample(j, g[active[a]], i, q[a]);
                for (int a = 0; a < n_active; ++a)
                    if (live[a]) score_sample(j, g[active[a]], q[a]);
            }
            for (int k = 0; k < groups; ++k) {
                const F ao = L::sub(one, L::div(g[k].occlusion, samples));
                L::store(out + x + k * L::kWidth, L::select(g[k].foreground, ao, one));
            }
        }
    }
}

} // namespace
} // namespace ssao::detail
