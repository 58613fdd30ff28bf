// The tile kernel with AVX-512 (F, VL, BW, DQ; compiled with those flags, no FMA), chosen at run
// time. The same expressions per lane as the SSE4.1 kernel, so the same bits.
#include <immintrin.h>

#include "band_kernel.h"

// GCC 12 warns about the deliberately undefined pass-through operand inside some AVX-512
// intrinsics (_mm512_cvtpd_ps, _mm512_sqrt_ps): a known false positive.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace ssao::raster_detail {
namespace {

struct Avx512 {
    // Span bounds of rows [0, nrows) (see EdgeRows), eight rows per operation; lo > hi marks an
    // empty row. Writes whole groups of eight rows (the arrays hold kMaxRows).
    static void row_spans(const EdgeRows& er, int nrows, double width, int32_t* lo, int32_t* hi) {
        const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0),
                      w = _mm512_set1_pd(width);
        const __m512d lo_max = _mm512_set1_pd(width + 1.0), hi_min = _mm512_set1_pd(-1.0);
        for (int k = 0; k < nrows; k += 8) {
            const __m512d kk = _mm512_add_pd(
                _mm512_set1_pd(double(k)), _mm512_setr_pd(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0));
            __m512d l = zero, h = w;
            for (int i = 0; i < 4; ++i) {
                const __m512d d = _mm512_set1_pd(er.d[i]);
                const __m512d ek = _mm512_add_pd(_mm512_set1_pd(er.e[i]),
                                                 _mm512_mul_pd(kk, _mm512_set1_pd(er.b[i])));
                __m512d q = _mm512_floor_pd(_mm512_div_pd(ek, d));
                const __m512d r = _mm512_sub_pd(ek, _mm512_mul_pd(q, d));
                q = _mm512_mask_sub_pd(q, _mm512_cmp_pd_mask(r, zero, _CMP_LT_OQ), q, one);
                q = _mm512_mask_add_pd(q, _mm512_cmp_pd_mask(r, d, _CMP_GE_OQ), q, one);
                if (i < 2)
                    l = _mm512_max_pd(l, _mm512_sub_pd(zero, q));
                else
                    h = _mm512_min_pd(h, q);
            }
            l = _mm512_min_pd(l, lo_max);
            h = _mm512_max_pd(h, hi_min);
            _mm256_store_si256(reinterpret_cast<__m256i*>(lo + k), _mm512_cvtpd_epi32(l));
            _mm256_store_si256(reinterpret_cast<__m256i*>(hi + k), _mm512_cvtpd_epi32(h));
        }
    }

    // row_depth for rows y0 + [0, nrows), eight at a time (same operations per lane).
    static void row_depths(const ScanTri& t, int y0, int nrows, double* z_row) {
        const __m512d z0 = _mm512_set1_pd(t.z0), dzdy = _mm512_set1_pd(t.dzdy),
                      ty0 = _mm512_set1_pd(t.y0);
        for (int k = 0; k < nrows; k += 8) {
            const __m512d yc =
                _mm512_add_pd(_mm512_set1_pd(double(y0 + k)),
                              _mm512_setr_pd(0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5));
            _mm512_store_pd(z_row + k,
                            _mm512_add_pd(z0, _mm512_mul_pd(dzdy, _mm512_sub_pd(yc, ty0))));
        }
    }

    // A triangle's constants for its spans.
    struct Tri {
        __m512d dzdx, x0;
        __m512i rec;
        Tri(const ScanTri& t, uint32_t record)
            : dzdx(_mm512_set1_pd(t.dzdx)), x0(_mm512_set1_pd(t.x0)),
              rec(_mm512_set1_epi32(int(record))) {}
    };

    // Depth test LESS over pixels [xa, xb] of one row in aligned blocks of sixteen (two times
    // eight doubles), the span as a lane mask; z in double from the pixel's absolute coordinate,
    // rounded to float once.
    static void depth_span(const Tri& c, double z_row, int xa, int xb, float* depth,
                           uint32_t* records) {
        const __m512d zr = _mm512_set1_pd(z_row), sixteen = _mm512_set1_pd(16.0);
        const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
        int x = xa & ~15;
        __m512d xl = _mm512_add_pd(_mm512_set1_pd(double(x)),
                                   _mm512_setr_pd(0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5));
        __m512d xh = _mm512_add_pd(xl, _mm512_set1_pd(8.0));
        unsigned lanes = 0xffffu << (xa - x); // the first block starts at xa
        for (;; x += 16, xl = _mm512_add_pd(xl, sixteen), xh = _mm512_add_pd(xh, sixteen)) {
            const int left = xb - x; // lanes [0, left] end the span
            if (left < 15) lanes &= 0xffffu >> (15 - left);
            const __m512d zl = _mm512_add_pd(zr, _mm512_mul_pd(c.dzdx, _mm512_sub_pd(xl, c.x0)));
            const __m512d zh = _mm512_add_pd(zr, _mm512_mul_pd(c.dzdx, _mm512_sub_pd(xh, c.x0)));
            __m512 z = _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(zl)),
                                          _mm512_cvtpd_ps(zh), 1);
            z = _mm512_min_ps(_mm512_max_ps(z, zero), one); // as window_depth (-0.0 -> +0.0)
            // Blend and store whole blocks: the next triangle often loads the same block (they
            // share an edge), and a load cannot be forwarded from a masked store.
            const __m512 d = _mm512_load_ps(depth + x);
            const __mmask16 pass = __mmask16(_mm512_cmp_ps_mask(z, d, _CMP_LT_OQ) & lanes);
            _mm512_store_ps(depth + x, _mm512_mask_blend_ps(pass, d, z));
            _mm512_store_si512(
                records + x, _mm512_mask_blend_epi32(pass, _mm512_load_si512(records + x), c.rec));
            if (left < 16) break;
            lanes = 0xffffu;
        }
    }

    static constexpr int kBlock = 16, kWindow = 64;

    // The small-triangle path (see SmallEdges): up to four blocks of sixteen pixels starting at
    // wx, rows y0..y1, columns x0..x1.
    static void small_pair(const ScanTri& t, const Tri& c, const SmallEdges& se, int wx, int x0,
                           int x1, int y0, int y1, float* depth, uint32_t* records, size_t stride) {
        const int nb = (x1 - wx) / 16 + 1;
        const __m512i iota =
            _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        __m512i e[3], b[3], step[3];
        for (int i = 0; i < 3; ++i) {
            e[i] = _mm512_add_epi32(_mm512_set1_epi32(se.e[i]),
                                    _mm512_mullo_epi32(iota, _mm512_set1_epi32(se.a[i])));
            step[i] = _mm512_set1_epi32(16 * se.a[i]);
            b[i] = _mm512_set1_epi32(se.b[i]);
        }
        // Per block: the columns inside [x0, x1], and the x part of the depth plane,
        // dzdx ((x + 0.5) - x0), which is the same on every row.
        __mmask16 in[4];
        __m512d dz[4][2];
        const __m512i c0 = _mm512_set1_epi32(x0), c1 = _mm512_set1_epi32(x1);
        const __m512d xl = _mm512_add_pd(_mm512_set1_pd(double(wx)),
                                         _mm512_setr_pd(0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5));
        for (int k = 0; k < nb; ++k) {
            const __m512i col = _mm512_add_epi32(_mm512_set1_epi32(wx + 16 * k), iota);
            in[k] = _mm512_cmpge_epi32_mask(col, c0) & _mm512_cmple_epi32_mask(col, c1);
            for (int h = 0; h < 2; ++h)
                dz[k][h] = _mm512_mul_pd(
                    c.dzdx,
                    _mm512_sub_pd(_mm512_add_pd(xl, _mm512_set1_pd(16.0 * k + 8.0 * h)), c.x0));
        }
        const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
        const __m512i none = _mm512_setzero_si512();
        float* d = depth + size_t(y0) * stride + wx;
        uint32_t* r = records + size_t(y0) * stride + wx;
        for (int y = y0; y <= y1; ++y, d += stride, r += stride) {
            const __m512d zr = _mm512_set1_pd(row_depth(t, y));
            __m512i ek[3] = {e[0], e[1], e[2]};
            for (int k = 0; k < nb; ++k) {
                const __mmask16 cover = in[k] & _mm512_cmpge_epi32_mask(ek[0], none) &
                                        _mm512_cmpge_epi32_mask(ek[1], none) &
                                        _mm512_cmpge_epi32_mask(ek[2], none);
                __m512 z = _mm512_insertf32x8(
                    _mm512_castps256_ps512(_mm512_cvtpd_ps(_mm512_add_pd(zr, dz[k][0]))),
                    _mm512_cvtpd_ps(_mm512_add_pd(zr, dz[k][1])), 1);
                z = _mm512_min_ps(_mm512_max_ps(z, zero), one); // as window_depth (-0.0 -> +0.0)
                float* dp = d + 16 * k;
                uint32_t* rp = r + 16 * k;
                const __m512 dv = _mm512_load_ps(dp);
                const __mmask16 pass = __mmask16(_mm512_cmp_ps_mask(z, dv, _CMP_LT_OQ) & cover);
                _mm512_store_ps(dp, _mm512_mask_blend_ps(pass, dv, z));
                _mm512_store_si512(rp, _mm512_mask_blend_epi32(pass, _mm512_load_si512(rp), c.rec));
                for (int i = 0; i < 3; ++i) ek[i] = _mm512_add_epi32(ek[i], step[i]);
            }
            for (int i = 0; i < 3; ++i) e[i] = _mm512_add_epi32(e[i], b[i]);
        }
    }

    struct N3 {
        __m512 x, y, z;
    };
    // Lanes `mask` of a block one at a time, each from its own record (a normal that cancels to
    // zero): rare.
    static __attribute__((noinline)) N3 patch(N3 o, const BandJob& j, const uint32_t* prim, int x,
                                              int y, unsigned mask) {
        alignas(64) float a[3][16];
        _mm512_store_ps(a[0], o.x);
        _mm512_store_ps(a[1], o.y);
        _mm512_store_ps(a[2], o.z);
        for (int l = 0; l < 16; ++l)
            if (mask >> l & 1)
                resolve_normal(plane_of(j, prim[x + l]), x + l, y, a[0][l], a[1][l], a[2][l]);
        return {_mm512_load_ps(a[0]), _mm512_load_ps(a[1]), _mm512_load_ps(a[2])};
    }

    // Records -> normals and input triangles over pixels [xs, xe) of row y, sixteen at a time.
    // A block's runs of equal records are found at once (a record differs from its left
    // neighbour); each run's plane is evaluated on all lanes and merged in where the run is, and
    // the block is normalized once (the same operations per lane as resolve_normal).
    static void resolve_row(const BandJob& j, int y, int xs, int xe) {
        const size_t o = size_t(y) * j.stride;
        float *nx = j.nx + o, *ny = j.ny + o, *nz = j.nz + o;
        uint32_t* prim = j.prim + o;
        const float fy = float(y) + 0.5f;
        const __m512i none = _mm512_set1_epi32(-1);
        const __m512 tiny = _mm512_set1_ps(1e-30f), inf = _mm512_set1_ps(__builtin_inff()),
                     one = _mm512_set1_ps(1.0f);
        // Pixel centres float(x) + 0.5, exact.
        __m512 xc =
            _mm512_add_ps(_mm512_set1_ps(float(xs)),
                          _mm512_setr_ps(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f, 8.5f, 9.5f,
                                         10.5f, 11.5f, 12.5f, 13.5f, 14.5f, 15.5f));
        for (int x = xs; x < xe; x += 16, xc = _mm512_add_ps(xc, _mm512_set1_ps(16.0f))) {
            const __m512i r = _mm512_load_si512(prim + x);
            const __mmask16 fg = _mm512_cmpneq_epi32_mask(r, none);
            N3 out = {_mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps()};
            if (fg) {
                // Run starts: lane 0 and every lane whose record differs from its left neighbour.
                const unsigned starts =
                    _mm512_cmpneq_epi32_mask(r, _mm512_alignr_epi32(r, r, 15)) | 1u;
                __m512 n[3] = {out.x, out.y, out.z};
                __m512i op = r;
                for (unsigned todo = starts & fg; todo; todo &= todo - 1) {
                    const unsigned l = unsigned(__builtin_ctz(todo));
                    const unsigned after = starts & ~((2u << l) - 1u); // later starts
                    const __mmask16 m =
                        __mmask16(((after ? after & -after : 0x10000u) - (1u << l)));
                    const NormalPlane& p = plane_of(j, prim[x + int(l)]);
                    const __m512 dx = _mm512_sub_ps(xc, _mm512_set1_ps(p.x0));
                    const __m512 dy = _mm512_set1_ps(fy - p.y0);
                    for (int c = 0; c < 3; ++c)
                        n[c] = _mm512_mask_add_ps(
                            n[c], m,
                            _mm512_add_ps(_mm512_set1_ps(p.q0[c]),
                                          _mm512_mul_ps(_mm512_set1_ps(p.dqdx[c]), dx)),
                            _mm512_mul_ps(_mm512_set1_ps(p.dqdy[c]), dy));
                    op = _mm512_mask_mov_epi32(op, m, _mm512_set1_epi32(int(p.prim)));
                }
                const __m512 len2 = _mm512_add_ps(
                    _mm512_add_ps(_mm512_mul_ps(n[0], n[0]), _mm512_mul_ps(n[1], n[1])),
                    _mm512_mul_ps(n[2], n[2]));
                const __mmask16 ok = _mm512_cmp_ps_mask(len2, tiny, _CMP_GT_OQ) &
                                     _mm512_cmp_ps_mask(len2, inf, _CMP_LT_OQ) & fg;
                const __m512 inv = _mm512_div_ps(one, _mm512_sqrt_ps(len2));
                out.x = _mm512_maskz_mul_ps(ok, n[0], inv);
                out.y = _mm512_maskz_mul_ps(ok, n[1], inv);
                out.z = _mm512_maskz_mul_ps(ok, n[2], inv);
                if (ok != fg) out = patch(out, j, prim, x, y, unsigned(fg & ~ok));
                _mm512_store_si512(prim + x, op);
            }
            _mm512_store_ps(nx + x, out.x);
            _mm512_store_ps(ny + x, out.y);
            _mm512_store_ps(nz + x, out.z);
        }
    }
};

} // namespace

void band_avx512(const BandJob& job) {
    run_band<Avx512>(job);
}

} // namespace ssao::raster_detail
