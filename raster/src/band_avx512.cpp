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
        __m256i rec;
        Tri(const ScanTri& t, uint32_t record)
            : dzdx(_mm512_set1_pd(t.dzdx)), x0(_mm512_set1_pd(t.x0)),
              rec(_mm256_set1_epi32(int(record))) {}
    };

    // Depth test LESS over pixels [xa, xb] of one row in aligned blocks of eight (eight doubles
    // per operation), the span as a lane mask; z in double from the pixel's absolute coordinate,
    // rounded to float once.
    static void depth_span(const Tri& c, double z_row, int xa, int xb, float* depth,
                           uint32_t* records) {
        const __m512d zr = _mm512_set1_pd(z_row), eight = _mm512_set1_pd(8.0);
        const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
        int x = xa & ~7;
        __m512d xc = _mm512_add_pd(_mm512_set1_pd(double(x)),
                                   _mm512_setr_pd(0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5));
        unsigned lanes = 0xffu << (xa - x); // the first block starts at xa
        for (;; x += 8, xc = _mm512_add_pd(xc, eight)) {
            const int left = xb - x; // lanes [0, left] end the span
            if (left < 7) lanes &= 0xffu >> (7 - left);
            const __m512d z8 = _mm512_add_pd(zr, _mm512_mul_pd(c.dzdx, _mm512_sub_pd(xc, c.x0)));
            __m256 z = _mm512_cvtpd_ps(z8);
            z = _mm256_min_ps(_mm256_max_ps(z, zero), one); // as window_depth (-0.0 -> +0.0)
            const __mmask8 pass =
                __mmask8(_mm256_cmp_ps_mask(z, _mm256_load_ps(depth + x), _CMP_LT_OQ) & lanes);
            _mm256_mask_store_ps(depth + x, pass, z);
            _mm256_mask_store_epi32(records + x, pass, c.rec);
            if (left < 8) break;
            lanes = 0xffu;
        }
    }

    struct N3 {
        __m512 x, y, z;
    };
    // Lanes `mask` of a block one at a time (a normal that cancels to zero): rare.
    static __attribute__((noinline)) N3 patch(N3 o, const NormalPlane& p, int x, int y,
                                              unsigned mask) {
        alignas(64) float a[3][16];
        _mm512_store_ps(a[0], o.x);
        _mm512_store_ps(a[1], o.y);
        _mm512_store_ps(a[2], o.z);
        for (int l = 0; l < 16; ++l)
            if (mask >> l & 1) resolve_normal(p, x + l, y, a[0][l], a[1][l], a[2][l]);
        return {_mm512_load_ps(a[0]), _mm512_load_ps(a[1]), _mm512_load_ps(a[2])};
    }

    // Records -> normals and input triangles over pixels [xs, xe) of row y, sixteen at a time:
    // each distinct record of a block is evaluated on all lanes and merged in where it is.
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
            unsigned live = _mm512_cmpneq_epi32_mask(r, none);
            N3 out = {_mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps()};
            __m512i op = r;
            while (live) {
                const uint32_t rec = prim[x + __builtin_ctz(live)];
                const __mmask16 m = _mm512_cmpeq_epi32_mask(r, _mm512_set1_epi32(int(rec)));
                const NormalPlane& p = plane_of(j, rec);
                const __m512 dx = _mm512_sub_ps(xc, _mm512_set1_ps(p.x0));
                const __m512 dy = _mm512_set1_ps(fy - p.y0);
                __m512 n[3];
                for (int c = 0; c < 3; ++c)
                    n[c] =
                        _mm512_add_ps(_mm512_add_ps(_mm512_set1_ps(p.q0[c]),
                                                    _mm512_mul_ps(_mm512_set1_ps(p.dqdx[c]), dx)),
                                      _mm512_mul_ps(_mm512_set1_ps(p.dqdy[c]), dy));
                const __m512 len2 = _mm512_add_ps(
                    _mm512_add_ps(_mm512_mul_ps(n[0], n[0]), _mm512_mul_ps(n[1], n[1])),
                    _mm512_mul_ps(n[2], n[2]));
                const __mmask16 ok = _mm512_cmp_ps_mask(len2, tiny, _CMP_GT_OQ) &
                                     _mm512_cmp_ps_mask(len2, inf, _CMP_LT_OQ);
                if ((ok & m) == m) {
                    const __m512 inv = _mm512_div_ps(one, _mm512_sqrt_ps(len2));
                    out.x = _mm512_mask_mov_ps(out.x, m, _mm512_mul_ps(n[0], inv));
                    out.y = _mm512_mask_mov_ps(out.y, m, _mm512_mul_ps(n[1], inv));
                    out.z = _mm512_mask_mov_ps(out.z, m, _mm512_mul_ps(n[2], inv));
                } else {
                    out = patch(out, p, x, y, m);
                }
                op = _mm512_mask_mov_epi32(op, m, _mm512_set1_epi32(int(p.prim)));
                live &= ~unsigned(m);
            }
            _mm512_store_ps(nx + x, out.x);
            _mm512_store_ps(ny + x, out.y);
            _mm512_store_ps(nz + x, out.z);
            _mm512_store_si512(prim + x, op);
        }
    }
};

} // namespace

void band_avx512(const BandJob& job) {
    run_band<Avx512>(job);
}

} // namespace ssao::raster_detail
