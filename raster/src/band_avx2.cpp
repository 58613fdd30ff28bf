// The tile kernel with AVX2 (compiled with -mavx2 only, no FMA), chosen at run time. The same
// expressions per lane as the SSE4.1 kernel, so the same bits.
#include <immintrin.h>

#include "band_kernel.h"

namespace ssao::raster_detail {
namespace {

struct Avx2 {
    // Span bounds of rows [0, nrows) (see EdgeRows), four rows per operation; lo > hi marks an
    // empty row. Writes whole groups of four rows (the arrays hold kMaxRows).
    static void row_spans(const EdgeRows& er, int nrows, double width, int32_t* lo, int32_t* hi) {
        const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0),
                      w = _mm256_set1_pd(width);
        const __m256d lo_max = _mm256_set1_pd(width + 1.0), hi_min = _mm256_set1_pd(-1.0);
        for (int k = 0; k < nrows; k += 4) {
            const __m256d kk =
                _mm256_add_pd(_mm256_set1_pd(double(k)), _mm256_setr_pd(0.0, 1.0, 2.0, 3.0));
            __m256d l = zero, h = w;
            for (int i = 0; i < 4; ++i) {
                const __m256d d = _mm256_set1_pd(er.d[i]);
                const __m256d ek = _mm256_add_pd(_mm256_set1_pd(er.e[i]),
                                                 _mm256_mul_pd(kk, _mm256_set1_pd(er.b[i])));
                __m256d q = _mm256_floor_pd(_mm256_div_pd(ek, d));
                const __m256d r = _mm256_sub_pd(ek, _mm256_mul_pd(q, d));
                q = _mm256_sub_pd(q, _mm256_and_pd(_mm256_cmp_pd(r, zero, _CMP_LT_OQ), one));
                q = _mm256_add_pd(q, _mm256_and_pd(_mm256_cmp_pd(r, d, _CMP_GE_OQ), one));
                if (i < 2)
                    l = _mm256_max_pd(l, _mm256_sub_pd(zero, q));
                else
                    h = _mm256_min_pd(h, q);
            }
            l = _mm256_min_pd(l, lo_max);
            h = _mm256_max_pd(h, hi_min);
            _mm_store_si128(reinterpret_cast<__m128i*>(lo + k), _mm256_cvtpd_epi32(l));
            _mm_store_si128(reinterpret_cast<__m128i*>(hi + k), _mm256_cvtpd_epi32(h));
        }
    }

    // row_depth for rows y0 + [0, nrows), four at a time (same operations per lane).
    static void row_depths(const ScanTri& t, int y0, int nrows, double* z_row) {
        const __m256d z0 = _mm256_set1_pd(t.z0), dzdy = _mm256_set1_pd(t.dzdy),
                      ty0 = _mm256_set1_pd(t.y0);
        for (int k = 0; k < nrows; k += 4) {
            const __m256d yc =
                _mm256_add_pd(_mm256_set1_pd(double(y0 + k)), _mm256_setr_pd(0.5, 1.5, 2.5, 3.5));
            _mm256_store_pd(z_row + k,
                            _mm256_add_pd(z0, _mm256_mul_pd(dzdy, _mm256_sub_pd(yc, ty0))));
        }
    }

    // A triangle's constants for its spans.
    struct Tri {
        __m256d dzdx, x0;
        __m256 rec;
        Tri(const ScanTri& t, uint32_t record)
            : dzdx(_mm256_set1_pd(t.dzdx)), x0(_mm256_set1_pd(t.x0)),
              rec(_mm256_castsi256_ps(_mm256_set1_epi32(int(record)))) {}
    };

    // Depth test LESS over pixels [xa, xb] of one row in aligned blocks of eight, the span as a
    // lane mask; z in double from the pixel's absolute coordinate, rounded to float once.
    static void depth_span(const Tri& c, double z_row, int xa, int xb, float* depth,
                           uint32_t* records) {
        const __m256d zr = _mm256_set1_pd(z_row), eight = _mm256_set1_pd(8.0);
        const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
        const __m256i lo = _mm256_set1_epi32(xa - 1), hi = _mm256_set1_epi32(xb + 1);
        int x = xa & ~7;
        const __m256d fx = _mm256_set1_pd(double(x));
        __m256d xl = _mm256_add_pd(fx, _mm256_setr_pd(0.5, 1.5, 2.5, 3.5));
        __m256d xh = _mm256_add_pd(fx, _mm256_setr_pd(4.5, 5.5, 6.5, 7.5));
        __m256i xi =
            _mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        for (; x <= xb; x += 8) {
            const __m256d zl = _mm256_add_pd(zr, _mm256_mul_pd(c.dzdx, _mm256_sub_pd(xl, c.x0)));
            const __m256d zh = _mm256_add_pd(zr, _mm256_mul_pd(c.dzdx, _mm256_sub_pd(xh, c.x0)));
            __m256 z = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm256_cvtpd_ps(zl)),
                                            _mm256_cvtpd_ps(zh), 1);
            z = _mm256_min_ps(_mm256_max_ps(z, zero), one); // as window_depth (-0.0 -> +0.0)
            const __m256 d = _mm256_load_ps(depth + x);
            const __m256i in =
                _mm256_and_si256(_mm256_cmpgt_epi32(xi, lo), _mm256_cmpgt_epi32(hi, xi));
            const __m256 pass =
                _mm256_and_ps(_mm256_cmp_ps(z, d, _CMP_LT_OQ), _mm256_castsi256_ps(in));
            _mm256_store_ps(depth + x, _mm256_blendv_ps(d, z, pass));
            float* rp = reinterpret_cast<float*>(records + x);
            _mm256_store_ps(rp, _mm256_blendv_ps(_mm256_load_ps(rp), c.rec, pass));
            xl = _mm256_add_pd(xl, eight);
            xh = _mm256_add_pd(xh, eight);
            xi = _mm256_add_epi32(xi, _mm256_set1_epi32(8));
        }
    }

    static constexpr int kBlock = 8, kWindow = 32;

    // The small-triangle path (see SmallEdges): up to four blocks of eight pixels starting at wx,
    // rows y0..y1, columns x0..x1.
    static void small_pair(const ScanTri& t, const Tri& c, const SmallEdges& se, int wx, int x0,
                           int x1, int y0, int y1, float* depth, uint32_t* records, size_t stride) {
        const int nb = (x1 - wx) / 8 + 1;
        const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        __m256i e[3], b[3], step[3];
        for (int i = 0; i < 3; ++i) {
            e[i] = _mm256_add_epi32(_mm256_set1_epi32(se.e[i]),
                                    _mm256_mullo_epi32(iota, _mm256_set1_epi32(se.a[i])));
            step[i] = _mm256_set1_epi32(8 * se.a[i]);
            b[i] = _mm256_set1_epi32(se.b[i]);
        }
        // Per block: the columns inside [x0, x1], and the x part of the depth plane,
        // dzdx ((x + 0.5) - x0), which is the same on every row.
        __m256i in[4];
        __m256d dz[4][2];
        const __m256i lo = _mm256_set1_epi32(x0 - 1), hi = _mm256_set1_epi32(x1 + 1);
        const __m256d xl =
            _mm256_add_pd(_mm256_set1_pd(double(wx)), _mm256_setr_pd(0.5, 1.5, 2.5, 3.5));
        for (int k = 0; k < nb; ++k) {
            const __m256i col = _mm256_add_epi32(_mm256_set1_epi32(wx + 8 * k), iota);
            in[k] = _mm256_and_si256(_mm256_cmpgt_epi32(col, lo), _mm256_cmpgt_epi32(hi, col));
            for (int h = 0; h < 2; ++h)
                dz[k][h] = _mm256_mul_pd(
                    c.dzdx,
                    _mm256_sub_pd(_mm256_add_pd(xl, _mm256_set1_pd(8.0 * k + 4.0 * h)), c.x0));
        }
        const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
        const __m256i neg = _mm256_set1_epi32(-1);
        float* d = depth + size_t(y0) * stride + wx;
        uint32_t* r = records + size_t(y0) * stride + wx;
        for (int y = y0; y <= y1; ++y, d += stride, r += stride) {
            const __m256d zr = _mm256_set1_pd(row_depth(t, y));
            __m256i ek[3] = {e[0], e[1], e[2]};
            for (int k = 0; k < nb; ++k) {
                const __m256i cover =
                    _mm256_and_si256(_mm256_and_si256(in[k], _mm256_cmpgt_epi32(ek[0], neg)),
                                     _mm256_and_si256(_mm256_cmpgt_epi32(ek[1], neg),
                                                      _mm256_cmpgt_epi32(ek[2], neg)));
                __m256 z = _mm256_insertf128_ps(
                    _mm256_castps128_ps256(_mm256_cvtpd_ps(_mm256_add_pd(zr, dz[k][0]))),
                    _mm256_cvtpd_ps(_mm256_add_pd(zr, dz[k][1])), 1);
                z = _mm256_min_ps(_mm256_max_ps(z, zero), one); // as window_depth (-0.0 -> +0.0)
                float* dp = d + 8 * k;
                float* rp = reinterpret_cast<float*>(r + 8 * k);
                const __m256 dv = _mm256_load_ps(dp);
                const __m256 pass =
                    _mm256_and_ps(_mm256_cmp_ps(z, dv, _CMP_LT_OQ), _mm256_castsi256_ps(cover));
                _mm256_store_ps(dp, _mm256_blendv_ps(dv, z, pass));
                _mm256_store_ps(rp, _mm256_blendv_ps(_mm256_load_ps(rp), c.rec, pass));
                for (int i = 0; i < 3; ++i) ek[i] = _mm256_add_epi32(ek[i], step[i]);
            }
            for (int i = 0; i < 3; ++i) e[i] = _mm256_add_epi32(e[i], b[i]);
        }
    }

    struct N3 {
        __m256 x, y, z;
    };
    // Lanes `mask` of a block one at a time, each from its own record (a normal that cancels to
    // zero): rare.
    static __attribute__((noinline)) N3 patch(N3 o, const BandJob& j, const uint32_t* prim, int x,
                                              int y, int mask) {
        alignas(32) float a[3][8];
        _mm256_store_ps(a[0], o.x);
        _mm256_store_ps(a[1], o.y);
        _mm256_store_ps(a[2], o.z);
        for (int l = 0; l < 8; ++l)
            if (mask >> l & 1)
                resolve_normal(plane_of(j, prim[x + l]), x + l, y, a[0][l], a[1][l], a[2][l]);
        return {_mm256_load_ps(a[0]), _mm256_load_ps(a[1]), _mm256_load_ps(a[2])};
    }

    // Records -> normals and input triangles over pixels [xs, xe) of row y, eight at a time. A
    // block's runs of equal records are found at once (a record differs from its left
    // neighbour); each run's plane is evaluated on all lanes and blended in where the run is, and
    // the block is normalized once (the same operations per lane as resolve_normal).
    static void resolve_row(const BandJob& j, int y, int xs, int xe) {
        const size_t o = size_t(y) * j.stride;
        float *nx = j.nx + o, *ny = j.ny + o, *nz = j.nz + o;
        uint32_t* prim = j.prim + o;
        const float fy = float(y) + 0.5f;
        const __m256i none = _mm256_set1_epi32(-1),
                      left = _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6);
        const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256 tiny = _mm256_set1_ps(1e-30f), inf = _mm256_set1_ps(__builtin_inff()),
                     one = _mm256_set1_ps(1.0f);
        // Pixel centres float(x) + 0.5, exact.
        __m256 xc = _mm256_add_ps(_mm256_set1_ps(float(xs)),
                                  _mm256_setr_ps(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f));
        for (int x = xs; x < xe; x += 8, xc = _mm256_add_ps(xc, _mm256_set1_ps(8.0f))) {
            const __m256i r = _mm256_load_si256(reinterpret_cast<const __m256i*>(prim + x));
            const int fg =
                ~_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(r, none))) & 0xff;
            N3 out = {_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps()};
            if (fg) {
                // Run starts: lane 0 and every lane whose record differs from its left neighbour.
                const __m256i shifted = _mm256_permutevar8x32_epi32(r, left);
                const unsigned starts = (~unsigned(_mm256_movemask_ps(
                                             _mm256_castsi256_ps(_mm256_cmpeq_epi32(r, shifted)))) &
                                         0xffu) |
                                        1u;
                __m256 n[3] = {out.x, out.y, out.z};
                __m256 op = _mm256_castsi256_ps(r);
                for (unsigned todo = starts & unsigned(fg); todo; todo &= todo - 1) {
                    const unsigned l = unsigned(__builtin_ctz(todo));
                    const unsigned after = starts & ~((2u << l) - 1u); // later starts
                    const unsigned bits = (after ? after & -after : 0x100u) - (1u << l);
                    const __m256 m = _mm256_castsi256_ps(_mm256_cmpeq_epi32(
                        _mm256_and_si256(_mm256_set1_epi32(int(bits)), bit), bit));
                    const NormalPlane& p = plane_of(j, prim[x + int(l)]);
                    const __m256 dx = _mm256_sub_ps(xc, _mm256_set1_ps(p.x0));
                    const __m256 dy = _mm256_set1_ps(fy - p.y0);
                    for (int c = 0; c < 3; ++c)
                        n[c] = _mm256_blendv_ps(
                            n[c],
                            _mm256_add_ps(
                                _mm256_add_ps(_mm256_set1_ps(p.q0[c]),
                                              _mm256_mul_ps(_mm256_set1_ps(p.dqdx[c]), dx)),
                                _mm256_mul_ps(_mm256_set1_ps(p.dqdy[c]), dy)),
                            m);
                    op = _mm256_blendv_ps(op, _mm256_castsi256_ps(_mm256_set1_epi32(int(p.prim))),
                                          m);
                }
                const __m256 len2 = _mm256_add_ps(
                    _mm256_add_ps(_mm256_mul_ps(n[0], n[0]), _mm256_mul_ps(n[1], n[1])),
                    _mm256_mul_ps(n[2], n[2]));
                const __m256 okv = _mm256_and_ps(_mm256_cmp_ps(len2, tiny, _CMP_GT_OQ),
                                                 _mm256_cmp_ps(len2, inf, _CMP_LT_OQ));
                const int ok = _mm256_movemask_ps(okv) & fg;
                const __m256 okm = _mm256_and_ps(
                    okv, _mm256_castsi256_ps(_mm256_xor_si256(_mm256_cmpeq_epi32(r, none), none)));
                const __m256 inv = _mm256_div_ps(one, _mm256_sqrt_ps(len2));
                out.x = _mm256_and_ps(okm, _mm256_mul_ps(n[0], inv));
                out.y = _mm256_and_ps(okm, _mm256_mul_ps(n[1], inv));
                out.z = _mm256_and_ps(okm, _mm256_mul_ps(n[2], inv));
                if (ok != fg) out = patch(out, j, prim, x, y, fg & ~ok);
                _mm256_store_ps(reinterpret_cast<float*>(prim + x), op);
            }
            _mm256_store_ps(nx + x, out.x);
            _mm256_store_ps(ny + x, out.y);
            _mm256_store_ps(nz + x, out.z);
        }
    }
};

} // namespace

void band_avx2(const BandJob& job) {
    run_band<Avx2>(job);
}

} // namespace ssao::raster_detail
