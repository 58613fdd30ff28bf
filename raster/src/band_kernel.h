// Scan conversion and resolve of one tile, shared by the per-ISA translation units (band_sse41 in
// rasterizer.cpp, band_avx2.cpp, band_avx512.cpp). Each includes this file and supplies an `Isa`
// struct with depth_span and resolve_row; everything here has internal linkage (anonymous
// namespace) and uses only builtins and intrinsics, never inline functions of other headers, so
// code compiled with wider -m flags cannot be merged by the linker into the baseline path.
//
// Determinism: every value a pixel receives is computed from one triangle's set-up and the pixel's
// absolute coordinates, in exact integer or fixed-order IEEE arithmetic, so the lane width, the
// block alignment and the tile a pixel falls in cannot change a bit.
#pragma once

#include "raster_internal.h"

namespace ssao::raster_detail {
namespace {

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

// The sloped edges of one triangle inside one tile, as the rows' span bounds need them. With e the
// edge value at the first pixel of row k = 0 (exact in int64 and in double: |e| < 2^52), a = +-d
// its step per pixel and b its step per row, the covered pixels x of row k satisfy e + k b + a x >=
// 0: x >= -floor((e + k b) / d) for a left edge (a = d > 0), x <= floor((e + k b) / d) for a right
// edge (a = -d < 0). Lanes 0-1 hold left edges, 2-3 right ones; a triangle has one or two of each,
// and an unused lane holds an edge that never binds (0 / 1 on the left, 2^40 / 1 on the right).
//
// Every Isa::row_spans computes, per row and edge, q = floor((e + k b) / d) in double: all operands
// are integers below 2^53, so e + k b and q d are exact, and the correctly rounded quotient is
// within 1/2 of the true one, so its floor is off by at most one, which the exact remainder
// e + k b - q d detects. The result is the exact integer bound, whatever the lane width, and there
// is no state carried from row to row.
struct EdgeRows {
    double e[4], b[4], d[4];
};

// Scan-converts one triangle inside one tile: for each row, the exact span of covered pixel
// centres (the intersection of the three edges' half-planes, fill rule included), then
// rows(y0, nrows, x0, lo, hi, z_row): row y0 + k covers pixels x0 + [lo[k], hi[k]] (none when
// lo[k] > hi[k]) at depth z_row[k] + dzdx ((x + 0.5) - x0). Edges are classified once: a sloped
// edge bounds the span on one side per row, a horizontal one admits a range of rows.
// Isa::row_spans computes the bounds of all rows (at most kMaxRows) lane-parallel, Isa::row_depths
// the depth plane at each row.
constexpr int kMaxRows = 16;

template <class Isa, class Rows>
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
    }
    for (; nl < 2; ++nl) {
        er.e[nl] = 0.0;
        er.b[nl] = 0.0;
        er.d[nl] = 1.0;
    }
    for (; nr < 4; ++nr) {
        er.e[nr] = 0x1p40;
        er.b[nr] = 0.0;
        er.d[nr] = 1.0;
    }
    const int nrows = y1 - y0 + 1;
    alignas(64) int32_t lo[kMaxRows], hi[kMaxRows];
    alignas(64) double z_row[kMaxRows];
    Isa::row_spans(er, nrows, double(x1 - x0), lo, hi);
    Isa::row_depths(t, y0, nrows, z_row);
    rows(y0, nrows, x0, lo, hi, z_row);
}

// The small-triangle path: for a triangle with t.small whose columns inside the tile fit one
// aligned window of Isa::kWindow (at most 64) pixels, the three edge functions are evaluated
// directly on every pixel of the window, row after row, in int32 lanes: with vertex extents of at
// most kSmallExtent = 64 pixels (2^14 in fixed point) and pixels at most 127 pixels from any
// vertex, |e| < 2^14 * 2^14 + 2^14 * 2^15 < 2^30. The covered pixels are exactly those of
// raster_pair (the same predicate e >= 0 on the same edge values), with no division and no branch
// per row.
struct SmallEdges {
    int32_t e[3]; // edge i (bias included) at the window's first pixel of the first row
    int32_t a[3]; // per pixel to the right
    int32_t b[3]; // per row up
};

template <class Isa>
inline bool small_setup(const ScanTri& t, int x0, int x1, int y0, int& wx, SmallEdges& se) {
    wx = x0 & ~(Isa::kBlock - 1);
    if (!t.small || x1 - wx >= Isa::kWindow) return false;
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

// GL clamps window depth to [0, 1] after clipping (rounding can leave -1e-17 at the near plane).
// Rounded to float first, then clamped: the same value (rounding is monotonic and keeps 0 and 1),
// and the order the SIMD spans use (max(z, 0) then min(., 1), which also turns -0.0 into +0.0).
inline double row_depth(const ScanTri& t, int y) {
    return t.z0 + t.dzdy * ((double(y) + 0.5) - t.y0);
}
inline float window_depth(const ScanTri& t, double z_row, int x) {
    const float z = float(z_row + t.dzdx * ((double(x) + 0.5) - t.x0));
    const float lo = z > 0.0f ? z : 0.0f; // -0.0 -> +0.0
    return lo < 1.0f ? lo : 1.0f;
}

inline bool normal_ok(float len2) {
    return len2 > 1e-30f && __builtin_isfinite(len2);
}

// Perspective-correct eye normal at pixel (x, y), normalized. Opposite vertex normals can cancel
// to zero: the normal of vertex 0 stands in, and (0, 0, 1) if even that is zero. The SIMD resolves
// evaluate the same expressions in the same order per lane.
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

// One tile: clear, scan conversion in submission order, resolve. Isa::kBlock is the resolve's
// block width (pixels); tiles and rows start on multiples of 16, so aligned blocks never leave a
// tile's rows (or the row padding of the last tile column).
constexpr uint32_t kPrefetch = 6; // triangles

template <class Isa> void run_band(const BandJob& j) {
    const size_t stride = j.stride;
    const int xe =
        j.tx1 == j.width - 1 ? int(stride) : j.tx1 + 1; // the last column owns the padding
    for (int y = j.ty0; y <= j.ty1; ++y) {
        float* d = j.depth + size_t(y) * stride;
        uint32_t* p = j.prim + size_t(y) * stride;
        for (int x = j.tx0; x < xe; ++x) d[x] = 1.0f;
        for (int x = j.tx0; x < xe; ++x) p[x] = kNoRecord;
    }
    // Scan conversion. Until the resolve, prim_id holds the record of the visible set-up triangle
    // (a visibility buffer), so overdraw costs no normal interpolation.
    for (int c = 0; c < j.nchunks; ++c) {
        const ChunkBins& cb = j.chunks[c];
        const uint32_t kb = cb.start[j.tile], ke = cb.start[j.tile + 1];
        for (uint32_t k = kb; k < ke; ++k) {
            // The set-up records are spread over arrays indexed by input triangle: fetch a few
            // triangles ahead, and each triangle's normal plane for the resolve.
            if (k + kPrefetch < ke && cb.entries[k + kPrefetch] < j.ntri) {
                const char* ahead =
                    reinterpret_cast<const char*>(&j.tris[cb.entries[k + kPrefetch]]);
                __builtin_prefetch(ahead);
                __builtin_prefetch(ahead + sizeof(ScanTri) - 1);
            }
            const uint32_t entry = cb.entries[k];
            const ScanTri& t = entry < j.ntri ? j.tris[entry] : cb.overflow[entry - j.ntri];
            const uint32_t record = entry < j.ntri ? entry : entry + cb.overflow_base;
            const char* plane = reinterpret_cast<const char*>(&plane_of(j, record));
            __builtin_prefetch(plane);
            __builtin_prefetch(plane + sizeof(NormalPlane) - 1);
            const typename Isa::Tri c(t, record);
            const int x0 = imax(t.bx0, j.tx0), x1 = imin(t.bx1, j.tx1);
            const int y0 = imax(t.by0, j.ty0), y1 = imin(t.by1, j.ty1);
            int wx;
            SmallEdges se;
            if (x0 <= x1 && y0 <= y1 && small_setup<Isa>(t, x0, x1, y0, wx, se)) {
                Isa::small_pair(t, c, se, wx, x0, x1, y0, y1, j.depth, j.prim, stride);
                continue;
            }
            raster_pair<Isa>(t, j.tx0, j.ty0, j.tx1, j.ty1,
                             [&](int y0, int nrows, int x0, const int32_t* lo, const int32_t* hi,
                                 const double* z_row) {
                                 for (int k = 0; k < nrows; ++k) {
                                     if (lo[k] > hi[k]) continue;
                                     const size_t row = size_t(y0 + k) * stride;
                                     Isa::depth_span(c, z_row[k], x0 + lo[k], x0 + hi[k],
                                                     j.depth + row, j.prim + row);
                                 }
                             });
        }
    }
    // Resolve: eye normals once per visible pixel, and record -> input triangle.
    for (int y = j.ty0; y <= j.ty1; ++y) Isa::resolve_row(j, y, j.tx0, xe);
}

} // namespace
} // namespace ssao::raster_detail
