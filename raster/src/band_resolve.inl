// The resolve of one tile row, written once against `Lanes` (raster_lanes.h): visibility records
// -> perspective-correct eye normals and input triangle indices. Part of band_kernel.inl (compiled
// once per ISA); internal linkage only.
#pragma once

#include "raster_internal.h"
#include "raster_lanes.h"

namespace ssao::raster_detail {
namespace {

inline bool normal_ok(float len2) {
    return len2 > 1e-30f && __builtin_isfinite(len2);
}

// Perspective-correct eye normal at pixel (x, y), normalized. Opposite vertex normals can cancel
// to zero: the normal of vertex 0 stands in, and (0, 0, 1) if even that is zero. resolve_row
// evaluates the same expressions in the same order per lane.
inline void resolve_normal(const NormalPlane& p, int x, int y, float& ox, float& oy, float& oz) {
    const float dx = (float(x) + 0.5f) - p.x0, dy = (float(y) + 0.5f) - p.y0;
    float n[3];
    for (int c = 0; c < 3; ++c) n[c] = p.q0[c] + p.dqdx[c] * dx + p.dqdy[c] * dy;
    float len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!normal_ok(len2)) {
        for (int c = 0; c < 3; ++c) n[c] = p.q0[c];
        len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (!normal_ok(len2)) {
            ox = 0.0f;
            oy = 0.0f;
            oz = 1.0f;
            return;
        }
    }
    const float inv_len = 1.0f / __builtin_sqrtf(len2);
    ox = n[0] * inv_len;
    oy = n[1] * inv_len;
    oz = n[2] * inv_len;
}

inline const NormalPlane& plane_of(const BandJob& j, uint32_t record) {
    return record < j.ntri ? j.normals[record] : j.overflow_normals[record - j.ntri];
}

struct Normals {
    Lanes::F x, y, z;
};

// Lanes `mask` of a block one at a time, each from its own record (a normal that cancels to
// zero): rare, so out of line.
__attribute__((noinline)) Normals patch_normals(Normals o, const BandJob& j, const uint32_t* prim,
                                                int x, int y, unsigned mask) {
    using L = Lanes;
    alignas(64) float a[3][L::kWidth];
    L::fstore(a[0], o.x);
    L::fstore(a[1], o.y);
    L::fstore(a[2], o.z);
    for (int l = 0; l < L::kWidth; ++l)
        if (mask >> l & 1)
            resolve_normal(plane_of(j, prim[x + l]), x + l, y, a[0][l], a[1][l], a[2][l]);
    return {L::fload(a[0]), L::fload(a[1]), L::fload(a[2])};
}

// Records -> normals and input triangles over pixels [xs, xe) of row y, one block at a time. A
// block's runs of equal records are found at once (a record differs from its left neighbour);
// each run's plane is evaluated on all lanes and blended in where the run is, and the block is
// normalized once (the same operations per lane as resolve_normal).
inline void resolve_row(const BandJob& j, int y, int xs, int xe) {
    using L = Lanes;
    constexpr int W = L::kWidth;
    constexpr unsigned all = (1u << W) - 1u;
    const size_t o = size_t(y) * j.stride;
    float *nx = j.nx + o, *ny = j.ny + o, *nz = j.nz + o;
    uint32_t* prim = j.prim + o;
    const float fy = float(y) + 0.5f;
    const L::I none = L::iset1(-1);
    const L::F zero = L::fzero(), tiny = L::fset1(1e-30f), inf = L::fset1(__builtin_inff()),
               one = L::fset1(1.0f);
    // Pixel centres float(x) + 0.5, exact.
    L::F xc = L::add(L::fset1(float(xs)), L::add(L::fiota(), L::fset1(0.5f)));
    for (int x = xs; x < xe; x += W, xc = L::add(xc, L::fset1(float(W)))) {
        const L::I r = L::iload(prim + x);
        const L::M bg = L::eq(r, none);
        const unsigned fg = ~L::bits(bg) & all;
        Normals out = {zero, zero, zero};
        if (fg) {
            // Run starts: lane 0 and every lane whose record differs from its left neighbour.
            const unsigned starts = (~L::bits(L::eq(r, L::rotate_up(r))) & all) | 1u;
            L::F n[3] = {zero, zero, zero};
            L::I op = r;
            const unsigned first = starts & fg;
            if ((first & (first - 1)) == 0) {
                // One run of foreground (the common case: a block inside one triangle): its plane
                // on every lane, no blend. Background lanes get values too, which ok and the
                // select below discard, so the foreground lanes' bits are the loop's.
                const NormalPlane& p = plane_of(j, prim[x + __builtin_ctz(first)]);
                const L::F dx = L::sub(xc, L::fset1(p.x0));
                const L::F dy = L::fset1(fy - p.y0);
                for (int c = 0; c < 3; ++c)
                    n[c] = L::add(L::add(L::fset1(p.q0[c]), L::mul(L::fset1(p.dqdx[c]), dx)),
                                  L::mul(L::fset1(p.dqdy[c]), dy));
                op = L::select(bg, r, L::iset1(int32_t(p.prim)));
            } else {
                for (unsigned todo = first; todo; todo &= todo - 1) {
                    const unsigned l = unsigned(__builtin_ctz(todo));
                    const unsigned after = starts & ~((2u << l) - 1u); // later starts
                    const L::M m = L::from_bits((after ? after & -after : 1u << W) - (1u << l));
                    const NormalPlane& p = plane_of(j, prim[x + int(l)]);
                    const L::F dx = L::sub(xc, L::fset1(p.x0));
                    const L::F dy = L::fset1(fy - p.y0);
                    for (int c = 0; c < 3; ++c)
                        n[c] = L::select(
                            m,
                            L::add(L::add(L::fset1(p.q0[c]), L::mul(L::fset1(p.dqdx[c]), dx)),
                                   L::mul(L::fset1(p.dqdy[c]), dy)),
                            n[c]);
                    op = L::select(m, L::iset1(int32_t(p.prim)), op);
                }
            }
            const L::F len2 =
                L::add(L::add(L::mul(n[0], n[0]), L::mul(n[1], n[1])), L::mul(n[2], n[2]));
            const L::M ok = L::mandnot(bg, L::mand(L::gt(len2, tiny), L::lt(len2, inf)));
            const L::F inv = L::div(one, L::sqrt(len2));
            out.x = L::zero_unless(ok, L::mul(n[0], inv));
            out.y = L::zero_unless(ok, L::mul(n[1], inv));
            out.z = L::zero_unless(ok, L::mul(n[2], inv));
            const unsigned okb = L::bits(ok);
            if (okb != fg) out = patch_normals(out, j, prim, x, y, fg & ~okb);
            L::istore(prim + x, op);
        }
        L::fstore(nx + x, out.x);
        L::fstore(ny + x, out.y);
        L::fstore(nz + x, out.z);
    }
}

} // namespace
} // namespace ssao::raster_detail
