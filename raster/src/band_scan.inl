// Scan conversion of one triangle inside one tile, written once against `Lanes` (raster_lanes.h):
// the exact span of covered pixel centres of each row, the depth test over a span, and the
// small-triangle path. Part of band_kernel.inl (compiled once per ISA); internal linkage only.
//
// Determinism: every value a pixel receives is computed from one triangle's set-up and the pixel's
// absolute coordinates, in exact integer or fixed-order IEEE arithmetic, so the lane width, the
// block alignment and the tile a pixel falls in cannot change a bit.
#pragma once

#include "raster_internal.h"
#include "raster_lanes.h"

namespace ssao::raster_detail {
namespace {

using L = Lanes;

inline int imin(int a, int b) {
    return a < b ? a : b;
}
inline int imax(int a, int b) {
    return a > b ? a : b;
}
inline int64_t lmin(int64_t a, int64_t b) {
    return a < b ? a : b;
}
inline int64_t lmax(int64_t a, int64_t b) {
    return a > b ? a : b;
}

// Floor division for d > 0 and |n| < 2^53: n = q d + r, 0 <= r < d. Both convert to double exactly
// and the rounded quotient is within 1/2 of the true one, so one correction step gives the exact
// integer result; the divider is pipelined for doubles, unlike the 64-bit integer one.
inline void floor_divmod(int64_t n, int64_t d, int64_t& q, int64_t& r) {
    int64_t qq = int64_t(__builtin_floor(double(n) / double(d)));
    int64_t rr = n - qq * d;
    if (rr < 0) {
        qq -= 1;
        rr += d;
    } else if (rr >= d) {
        qq += 1;
        rr -= d;
    }
    q = qq;
    r = rr;
}

// GL clamps window depth to [0, 1] after clipping (rounding can leave -1e-17 at the near plane).
// Rounded to float first, then clamped: the same value (rounding is monotonic and keeps 0 and 1),
// and the order the lane code uses (max(z, 0) then min(., 1), which also turns -0.0 into +0.0).
inline double row_depth(const ScanTri& t, int y) {
    return t.z0 + t.dzdy * ((double(y) + 0.5) - t.y0);
}
inline float window_depth(const ScanTri& t, double z_row, int x) {
    const float z = float(z_row + t.dzdx * ((double(x) + 0.5) - t.x0));
    const float lo = z > 0.0f ? z : 0.0f; // -0.0 -> +0.0
    return lo < 1.0f ? lo : 1.0f;
}

// The sloped edges of one triangle inside one tile, as the rows' span bounds need them. With e the
// edge value at the first pixel of row k = 0 (exact in int64 and in double: |e| < 2^52), a = +-d
// its step per pixel and b its step per row, the covered pixels x of row k satisfy e + k b + a x >=
// 0: x >= -floor((e + k b) / d) for a left edge (a = d > 0), x <= floor((e + k b) / d) for a right
// edge (a = -d < 0). Lanes 0-1 hold left edges, 2-3 right ones; a triangle has one or two of each,
// and an unused lane holds an edge that never binds (0 / 1 on the left, 2^40 / 1 on the right).
// inv is 1 / d, correctly rounded (one division per edge, not one per row).
struct EdgeRows {
    double e[4], b[4], d[4], inv[4];
};

// Span bounds of rows [0, nrows), kWidth / 2 rows per operation; lo > hi marks an empty row. Writes
// whole groups of rows (the arrays hold kMaxRows). Per row and edge, q = floor((e + k b) / d) in
// double: all operands are integers below 2^53, so e + k b and q d are exact. The quotient is
// estimated as (e + k b) * inv: two roundings, a relative error below 2^-52, and |(e + k b) / d| <
// 2^45 for a sloped edge (d >= 256), so the estimate is within 2^-7 of the true quotient (exact for
// the unused lanes, d = 1) and its floor is off by at most one, which the exact remainder e + k b -
// q d detects. The result is the exact integer bound, whatever the lane width, and there is no
// state carried from row to row.
inline void row_spans(const EdgeRows& er, int nrows, double width, int32_t* lo, int32_t* hi) {
    const L::D zero = L::dset1(0.0), w = L::dset1(width);
    const L::D lo_max = L::dset1(width + 1.0), hi_min = L::dset1(-1.0);
    for (int k = 0; k < nrows; k += L::kWidth / 2) {
        const L::D kk = L::add(L::dset1(double(k)), L::diota());
        L::D l = zero, h = w;
        for (int i = 0; i < 4; ++i) {
            const L::D d = L::dset1(er.d[i]);
            const L::D ek = L::add(L::dset1(er.e[i]), L::mul(kk, L::dset1(er.b[i])));
            L::D q = L::floor(L::mul(ek, L::dset1(er.inv[i])));
            const L::D r = L::sub(ek, L::mul(q, d));
            q = L::dec_where(L::lt(r, zero), q);
            q = L::inc_where(L::ge(r, d), q);
            if (i < 2)
                l = L::max(l, L::sub(zero, q));
            else
                h = L::min(h, q);
        }
        L::dstore_int(lo + k, L::min(l, lo_max));
        L::dstore_int(hi + k, L::max(h, hi_min));
    }
}

// row_depth for rows y0 + [0, nrows), kWidth / 2 at a time (the same operations per lane).
inline void row_depths(const ScanTri& t, int y0, int nrows, double* z_row) {
    const L::D z0 = L::dset1(t.z0), dzdy = L::dset1(t.dzdy), ty0 = L::dset1(t.y0);
    const L::D centre = L::add(L::diota(), L::dset1(0.5)); // exact
    for (int k = 0; k < nrows; k += L::kWidth / 2) {
        const L::D yc = L::add(L::dset1(double(y0 + k)), centre);
        L::dstore(z_row + k, L::add(z0, L::mul(dzdy, L::sub(yc, ty0))));
    }
}

// A triangle's constants for its spans.
struct TriLanes {
    L::D dzdx, x0;
    L::I rec;
    TriLanes(const ScanTri& t, uint32_t record)
        : dzdx(L::dset1(t.dzdx)), x0(L::dset1(t.x0)), rec(L::iset1(int32_t(record))) {}
};

// The depth test LESS on one aligned block: z from its two double halves, rounded to float once
// and clamped as window_depth does (max then min, in this operand order: -0.0 becomes +0.0), then
// depth and record blended where `cover` and the test pass. Whole blocks are stored: the next
// triangle often loads the same block (they share an edge), and a load cannot be forwarded from a
// masked store.
inline void depth_block(const TriLanes& c, L::D z_lo, L::D z_hi, L::M cover, float* depth,
                        uint32_t* records) {
    // Both loads before either store: the depth and record planes usually lie at the same offset
    // from a page boundary (large aligned allocations), and a load issued after a store with the
    // same address bits 0-11 can wait for that store's data (4 KiB aliasing), which here is the end
    // of the block's whole computation.
    const L::F d = L::fload(depth);
    const L::I r = L::iload(records);
    L::F z = L::narrow(z_lo, z_hi);
    z = L::min(L::max(z, L::fzero()), L::fset1(1.0f));
    const L::M pass = L::mand(L::lt(z, d), cover);
    L::fstore(depth, L::select(pass, z, d));
    L::istore(records, L::select(pass, c.rec, r));
}

// The depth test over pixels [xa, xb] of one row, the first of equal depths winning, in aligned
// blocks with the span as a lane mask: z in double from the pixel's absolute coordinate, as
// window_depth computes it.
inline void depth_span(const TriLanes& c, double z_row, int xa, int xb, float* depth,
                       uint32_t* records) {
    constexpr int W = L::kWidth;
    const L::D zr = L::dset1(z_row), step = L::dset1(double(W));
    const L::I lo = L::iset1(xa - 1), hi = L::iset1(xb + 1);
    int x = xa & ~(W - 1);
    // Pixel centres x + 0.5, exact in double.
    L::D xl = L::add(L::dset1(double(x)), L::add(L::diota(), L::dset1(0.5)));
    L::D xh = L::add(xl, L::dset1(double(W / 2)));
    L::I xi = L::add(L::iset1(x), L::iiota());
    for (; x <= xb; x += W) {
        const L::D zl = L::add(zr, L::mul(c.dzdx, L::sub(xl, c.x0)));
        const L::D zh = L::add(zr, L::mul(c.dzdx, L::sub(xh, c.x0)));
        depth_block(c, zl, zh, L::mand(L::gt(xi, lo), L::gt(hi, xi)), depth + x, records + x);
        xl = L::add(xl, step);
        xh = L::add(xh, step);
        xi = L::add(xi, L::iset1(W));
    }
}

// Scan-converts one triangle inside one tile: for each row, the exact span of covered pixel
// centres (the intersection of the three edges' half-planes, fill rule included), then
// rows(y0, nrows, x0, lo, hi, z_row): row y0 + k covers pixels x0 + [lo[k], hi[k]] (none when
// lo[k] > hi[k]) at depth z_row[k] + dzdx ((x + 0.5) - x0). Edges are classified once: a sloped
// edge bounds the span on one side per row, a horizontal one admits a range of rows. row_spans
// computes the bounds of all rows (at most kMaxRows) lane-parallel, row_depths the depth plane at
// each row.
template <class Rows>
inline void raster_pair(const ScanTri& t, int tx0, int ty0, int tx1, int ty1, Rows&& rows) {
    const int x0 = imax(t.bx0, tx0), x1 = imin(t.bx1, tx1);
    int y0 = imax(t.by0, ty0), y1 = imin(t.by1, ty1);
    if (x0 > x1 || y0 > y1) return;
    // Pixel (px, py) has its centre at (256 px + 128, 256 py + 128).
    const int64_t px0 = int64_t(x0) * kSubpixel + kSubpixel / 2;
    const int64_t py0 = int64_t(y0) * kSubpixel + kSubpixel / 2;
    int64_t e[3], a[3], b[3];
    int horizontal = -1;
    for (int i = 0; i < 3; ++i) {
        const int va = i == 2 ? 0 : i + 1, vb = i == 0 ? 2 : i - 1; // (i + 1) % 3, (i + 2) % 3
        const int64_t ax = t.x[va], ay = t.y[va];
        const int64_t dx = int64_t(t.x[vb]) - ax, dy = int64_t(t.y[vb]) - ay;
        // Edge function of a->b at the first pixel: twice the signed area, exact in int64; the bias
        // turns "> 0 or (== 0 and top-left)" into ">= 0".
        e[i] = dx * (py0 - ay) - dy * (px0 - ax) - int64_t((t.bias >> i) & 1u);
        a[i] = -dy * kSubpixel; // per pixel to the right
        b[i] = dx * kSubpixel;  // per row up
        if (dy == 0) horizontal = i;
    }
    if (horizontal >= 0) { // rows k from y0 with e + k b >= 0 (b != 0: the edge is not a point)
        const int h = horizontal;
        int64_t q, r;
        int64_t k_lo = 0, k_hi = y1 - y0;
        if (b[h] > 0) {
            floor_divmod(e[h], b[h], q, r);
            k_lo = lmax(k_lo, -q);
        } else {
            floor_divmod(e[h], -b[h], q, r);
            k_hi = lmin(k_hi, q);
        }
        if (k_lo > k_hi) return;
        y1 = y0 + int(k_hi);
        if (k_lo > 0) {
            y0 += int(k_lo);
            for (int i = 0; i < 3; ++i) e[i] += k_lo * b[i];
        }
    }
    EdgeRows er;
    int nl = 0, nr = 2;
    for (int i = 0; i < 3; ++i) {
        if (i == horizontal) continue;
        const int left = a[i] > 0; // not a branch: the kinds of edges are unpredictable
        const int lane = left ? nl : nr;
        nl += left;
        nr += 1 - left;
        er.e[lane] = double(e[i]);
        er.b[lane] = double(b[i]);
        er.d[lane] = double(a[i] > 0 ? a[i] : -a[i]);
        er.inv[lane] = 1.0 / er.d[lane];
    }
    for (; nl < 2; ++nl) {
        er.e[nl] = 0.0;
        er.b[nl] = 0.0;
        er.d[nl] = 1.0;
        er.inv[nl] = 1.0;
    }
    for (; nr < 4; ++nr) {
        er.e[nr] = 0x1p40;
        er.b[nr] = 0.0;
        er.d[nr] = 1.0;
        er.inv[nr] = 1.0;
    }
    const int nrows = y1 - y0 + 1;
    alignas(64) int32_t lo[kMaxRows], hi[kMaxRows];
    alignas(64) double z_row[kMaxRows];
    row_spans(er, nrows, double(x1 - x0), lo, hi);
    row_depths(t, y0, nrows, z_row);
    rows(y0, nrows, x0, lo, hi, z_row);
}

// The small-triangle path: for a triangle with t.small whose columns inside the tile fit one
// aligned window of kWindow (four blocks, at most 64) pixels, the three edge functions are
// evaluated directly on every pixel of the window, row after row, in int32 lanes: with vertex
// extents of at most kSmallExtent = 64 pixels (2^14 in fixed point) and pixels at most 127 pixels
// from any vertex, |e| < 2^14 * 2^14 + 2^14 * 2^15 < 2^30. The covered pixels are exactly those of
// raster_pair (the same predicate e >= 0 on the same edge values), with no division and no branch
// per row.
constexpr int kWindowBlocks = 4;
constexpr int kWindow = kWindowBlocks * L::kWidth;

struct SmallEdges {
    int32_t e[3]; // edge i (bias included) at the window's first pixel of the first row
    int32_t a[3]; // per pixel to the right
    int32_t b[3]; // per row up
};

inline bool small_setup(const ScanTri& t, int x0, int x1, int y0, int& wx, SmallEdges& se) {
    wx = x0 & ~(L::kWidth - 1);
    if (!t.small || x1 - wx >= kWindow) return false;
    const int64_t px = int64_t(wx) * kSubpixel + kSubpixel / 2;
    const int64_t py = int64_t(y0) * kSubpixel + kSubpixel / 2;
    for (int i = 0; i < 3; ++i) {
        const int va = i == 2 ? 0 : i + 1, vb = i == 0 ? 2 : i - 1; // (i + 1) % 3, (i + 2) % 3
        const int64_t ax = t.x[va], ay = t.y[va];
        const int64_t dx = int64_t(t.x[vb]) - ax, dy = int64_t(t.y[vb]) - ay;
        se.e[i] = int32_t(dx * (py - ay) - dy * (px - ax) - int64_t((t.bias >> i) & 1u));
        se.a[i] = int32_t(-dy * kSubpixel);
        se.b[i] = int32_t(dx * kSubpixel);
    }
    return true;
}

// NB blocks starting at wx, rows y0..y1, columns x0..x1. NB is a constant, so the loops over the
// blocks of a row unroll: a row costs no branch, where a loop over a count that differs from one
// triangle to the next costs a mispredicted exit on many rows.
template <int NB>
inline void small_blocks(const ScanTri& t, const TriLanes& c, const SmallEdges& se, int wx, int x0,
                         int x1, int y0, int y1, float* depth, uint32_t* records, size_t stride) {
    constexpr int W = L::kWidth, nb = NB;
    const L::I iota = L::iiota();
    L::I e[3], b[3], step[3];
    for (int i = 0; i < 3; ++i) {
        e[i] = L::add(L::iset1(se.e[i]), L::mullo(iota, L::iset1(se.a[i])));
        step[i] = L::iset1(W * se.a[i]);
        b[i] = L::iset1(se.b[i]);
    }
    // Per block: the columns inside [x0, x1], and the x part of the depth plane,
    // dzdx ((x + 0.5) - x0), which is the same on every row.
    L::M in[NB];
    L::D dz[NB][2];
    const L::I lo = L::iset1(x0 - 1), hi = L::iset1(x1 + 1);
    const L::D xl = L::add(L::dset1(double(wx)), L::add(L::diota(), L::dset1(0.5)));
    for (int k = 0; k < nb; ++k) {
        const L::I col = L::add(L::iset1(wx + W * k), iota);
        in[k] = L::mand(L::gt(col, lo), L::gt(hi, col));
        for (int h = 0; h < 2; ++h)
            dz[k][h] = L::mul(
                c.dzdx, L::sub(L::add(xl, L::dset1(double(W * k) + double(W / 2 * h))), c.x0));
    }
    const L::I neg = L::iset1(-1);
    float* d = depth + size_t(y0) * stride + wx;
    uint32_t* r = records + size_t(y0) * stride + wx;
    for (int y = y0; y <= y1; ++y, d += stride, r += stride) {
        const L::D zr = L::dset1(row_depth(t, y));
        L::I ek[3] = {e[0], e[1], e[2]};
        for (int k = 0; k < nb; ++k) {
            // All three edge values >= 0 exactly when none has its sign bit set.
            const L::M cover = L::mand(in[k], L::gt(L::bor(L::bor(ek[0], ek[1]), ek[2]), neg));
            depth_block(c, L::add(zr, dz[k][0]), L::add(zr, dz[k][1]), cover, d + W * k, r + W * k);
            for (int i = 0; i < 3; ++i) ek[i] = L::add(ek[i], step[i]);
        }
        for (int i = 0; i < 3; ++i) e[i] = L::add(e[i], b[i]);
    }
}

// Up to kWindowBlocks blocks starting at wx, rows y0..y1, columns x0..x1.
inline void small_pair(const ScanTri& t, const TriLanes& c, const SmallEdges& se, int wx, int x0,
                       int x1, int y0, int y1, float* depth, uint32_t* records, size_t stride) {
    static_assert(kWindowBlocks == 4, "one case per window width");
    switch ((x1 - wx) / L::kWidth + 1) {
    case 1:
        small_blocks<1>(t, c, se, wx, x0, x1, y0, y1, depth, records, stride);
        break;
    case 2:
        small_blocks<2>(t, c, se, wx, x0, x1, y0, y1, depth, records, stride);
        break;
    case 3:
        small_blocks<3>(t, c, se, wx, x0, x1, y0, y1, depth, records, stride);
        break;
    default:
        small_blocks<4>(t, c, se, wx, x0, x1, y0, y1, depth, records, stride);
        break;
    }
}

} // namespace
} // namespace ssao::raster_detail
