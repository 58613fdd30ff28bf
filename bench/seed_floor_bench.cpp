// The seed kernel against its floor: minimal AVX2 and AVX-512 kernels of the seed method's
// per-sample arithmetic (nothing else: the per-pixel frame is precomputed, there is no early-out
// and no branch), run on the same depth buffer and timed frame by frame alternating with the
// library's kernel, at 1920x1080 and 3840x2160 with the same world radius (one size after the
// other: the cost of 4K against 1080p, the sizes alternating, is scaling_bench's).
//
//   full    every operation of a seed sample (seed_reference.cpp, steps 2-5), branch-free; its
//           output must be the library's raw AO bit for bit, which proves it does the same work
//   fetch   projection, the occluder fetch and the depth comparison only (no reconstruction of
//           the occluder, no tangent-plane test, no distance falloff): what the gathers cost
//
// Each comes with G pixel groups of 8 (AVX2) or 16 (AVX-512) interleaved per sample (independent
// dependency chains for the out-of-order core) and with the fetch as a hardware gather or as
// scalar loads, and visits the pixels as the library does (256 x 32 tiles in Morton order). Each
// instruction set's library kernel is measured against the floor of the same instruction set; the
// AVX-512 rows are left out where the CPU lacks AVX-512.
// Usage: seed_floor_bench [repeats=7] [samples=16] [radius as a fraction of the diagonal=0.05]
//        [mesh=sponza] [sizes=both|1080|2160]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.h"
#include "ssao/ao/pipeline.h"
#include "ssao/ao/sampling.h"
#include "ssao/ao/ssao.h"
#include "ssao/ao/view_space.h"
#include "ssao/core/parallel.h"
#include "ssao/core/simd_path.h"
#include "ssao/core/tiles.h"
#include "ssao/scenes/scene.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

using namespace ssao;

#if defined(__x86_64__)

namespace {

// The per-pixel state of the seed's sample loop, precomputed (untimed) with the reference's order
// of operations: F in eye space, the viewer-facing normal and the kernel's tangent frame.
struct PixelFrames {
    size_t stride = 0;
    std::vector<float> px, py, pz, nx, ny, nz, tx, ty, tz, bx, by, bz, foreground;
};

struct FloorJob {
    int width = 0, height = 0, samples = 0;
    size_t stride = 0;
    const float* eye_inv_w = nullptr;
    const PixelFrames* f = nullptr;
    std::vector<float> kx, ky, kz;
    float p00 = 0, p11 = 0, inv_p00 = 0, inv_p11 = 0, two_over_width = 0, two_over_height = 0;
    float radius = 0, inv_radius = 0, bias_eye = 0;
    float* out = nullptr;
};

float dot3(float ax, float ay, float az, float bx, float by, float bz) {
    return ax * bx + ay * by + az * bz;
}

PixelFrames make_frames(const GBuffer& g, const Projection& proj, const ViewSpace& view,
                        const std::vector<glm::vec3>& noise, int noise_size) {
    PixelFrames f;
    f.stride = g.depth.stride();
    const size_t n = f.stride * size_t(g.height());
    for (std::vector<float>* v : {&f.px, &f.py, &f.pz, &f.nx, &f.ny, &f.nz, &f.tx, &f.ty, &f.tz,
                                  &f.bx, &f.by, &f.bz, &f.foreground})
        v->assign(n, 0.0f);
    for (int y = 0; y < g.height(); ++y) {
        const float v = (float(y) + 0.5f) / float(g.height());
        const float ndc_y_inv_p11 = (v * 2.0f - 1.0f) * proj.inv_p11;
        for (int x = 0; x < g.width(); ++x) {
            const size_t at = size_t(y) * f.stride + size_t(x);
            f.foreground[at] = g.depth.at(x, y) < 1.0f ? 1.0f : 0.0f;
            const float inv_w = view.eye_inv_w.at(x, y);
            const float px = view.ndc_x_inv_p00[size_t(x)] * inv_w, py = ndc_y_inv_p11 * inv_w,
                        pz = -inv_w;
            float nx = g.nx.at(x, y), ny = g.ny.at(x, y), nz = g.nz.at(x, y);
            if (dot3(nx, ny, nz, px, py, pz) > 0.0f) nx = -nx, ny = -ny, nz = -nz;
            const glm::vec3 r = noise[size_t((y % noise_size) * noise_size + (x % noise_size))];
            const float rn = dot3(r.x, r.y, r.z, nx, ny, nz);
            float tx = r.x - nx * rn, ty = r.y - ny * rn, tz = r.z - nz * rn;
            float t2 = dot3(tx, ty, tz, tx, ty, tz);
            if (!(t2 > 1e-6f)) {
                if (std::abs(nx) > 0.5f)
                    tx = -ny, ty = nx, tz = 0.0f;
                else
                    tx = 0.0f, ty = -nz, tz = ny;
                t2 = dot3(tx, ty, tz, tx, ty, tz);
            }
            const float s = 1.0f / std::sqrt(t2);
            tx = tx * s, ty = ty * s, tz = tz * s;
            f.px[at] = px, f.py[at] = py, f.pz[at] = pz;
            f.nx[at] = nx, f.ny[at] = ny, f.nz[at] = nz;
            f.tx[at] = tx, f.ty[at] = ty, f.tz[at] = tz;
            f.bx[at] = ny * tz - nz * ty, f.by[at] = nz * tx - nx * tz,
            f.bz[at] = nx * ty - ny * tx;
        }
    }
    return f;
}

#define FLOOR_AVX2 __attribute__((target("avx2")))

struct Group {
    __m256 px, py, pz, nx, ny, nz, tx, ty, tz, bx, by, bz, fg, occ;
};

enum class Fetch { gather, scalar_loads };
enum class Work { full, fetch_only };

template <Fetch kFetch>
FLOOR_AVX2 inline __m256 fetch(const float* base, __m256i idx, __m256 valid) {
    if constexpr (kFetch == Fetch::gather) {
        return _mm256_mask_i32gather_ps(_mm256_set1_ps(1.0f), base, idx, valid, 4);
    } else { // invalid lanes index texel 0, then take the fallback
        alignas(32) int i[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(i), idx);
        const __m256 v = _mm256_set_ps(base[i[7]], base[i[6]], base[i[5]], base[i[4]], base[i[3]],
                                       base[i[2]], base[i[1]], base[i[0]]);
        return _mm256_blendv_ps(_mm256_set1_ps(1.0f), v, valid);
    }
}

template <int G, Fetch kFetch, Work kWork>
FLOOR_AVX2 void floor_rows(const FloorJob& j, int x0, int x1, int y0, int y1) {
    const PixelFrames& f = *j.f;
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f),
                 half = _mm256_set1_ps(0.5f);
    const __m256 w = _mm256_set1_ps(float(j.width)), h = _mm256_set1_ps(float(j.height));
    const __m256 radius = _mm256_set1_ps(j.radius), bias = _mm256_set1_ps(j.bias_eye);
    const __m256 p00 = _mm256_set1_ps(j.p00), p11 = _mm256_set1_ps(j.p11);
    const __m256i stride = _mm256_set1_epi32(int(j.stride));
    const __m256 samples = _mm256_set1_ps(float(j.samples));
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * j.stride;
        for (int x = x0; x < x1; x += 8 * G) {
            Group g[G];
            for (int k = 0; k < G; ++k) {
                const size_t at =
                    row + size_t(x + 8 * k); // past the width: padding, never read back
                g[k] = {_mm256_loadu_ps(&f.px[at]),
                        _mm256_loadu_ps(&f.py[at]),
                        _mm256_loadu_ps(&f.pz[at]),
                        _mm256_loadu_ps(&f.nx[at]),
                        _mm256_loadu_ps(&f.ny[at]),
                        _mm256_loadu_ps(&f.nz[at]),
                        _mm256_loadu_ps(&f.tx[at]),
                        _mm256_loadu_ps(&f.ty[at]),
                        _mm256_loadu_ps(&f.tz[at]),
                        _mm256_loadu_ps(&f.bx[at]),
                        _mm256_loadu_ps(&f.by[at]),
                        _mm256_loadu_ps(&f.bz[at]),
                        _mm256_cmp_ps(_mm256_loadu_ps(&f.foreground[at]), zero, _CMP_GT_OQ),
                        zero};
            }
            for (int i = 0; i < j.samples; ++i) {
                const __m256 kx = _mm256_set1_ps(j.kx[size_t(i)]),
                             ky = _mm256_set1_ps(j.ky[size_t(i)]),
                             kz = _mm256_set1_ps(j.kz[size_t(i)]);
                __m256 sz[G], tex_x[G], tex_y[G], valid[G], inv_w[G];
                for (int k = 0; k < G; ++k) { // step 2 and 3: sample, texel, occluder
                    const Group& q = g[k];
                    const __m256 dx = _mm256_add_ps(
                        _mm256_add_ps(_mm256_mul_ps(q.tx, kx), _mm256_mul_ps(q.bx, ky)),
                        _mm256_mul_ps(q.nx, kz));
                    const __m256 dy = _mm256_add_ps(
                        _mm256_add_ps(_mm256_mul_ps(q.ty, kx), _mm256_mul_ps(q.by, ky)),
                        _mm256_mul_ps(q.ny, kz));
                    const __m256 dz = _mm256_add_ps(
                        _mm256_add_ps(_mm256_mul_ps(q.tz, kx), _mm256_mul_ps(q.bz, ky)),
                        _mm256_mul_ps(q.nz, kz));
                    const __m256 sx = _mm256_add_ps(q.px, _mm256_mul_ps(dx, radius));
                    const __m256 sy = _mm256_add_ps(q.py, _mm256_mul_ps(dy, radius));
                    sz[k] = _mm256_add_ps(q.pz, _mm256_mul_ps(dz, radius));
                    const __m256 clip_w = _mm256_sub_ps(zero, sz[k]);
                    __m256 v = _mm256_and_ps(q.fg, _mm256_cmp_ps(clip_w, zero, _CMP_GT_OQ));
                    const __m256 inv = _mm256_div_ps(one, clip_w);
                    const __m256 ndc_x = _mm256_mul_ps(_mm256_mul_ps(p00, sx), inv);
                    const __m256 ndc_y = _mm256_mul_ps(_mm256_mul_ps(p11, sy), inv);
                    tex_x[k] = _mm256_floor_ps(
                        _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(ndc_x, half), half), w));
                    tex_y[k] = _mm256_floor_ps(
                        _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(ndc_y, half), half), h));
                    v = _mm256_and_ps(
                        v, _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(tex_x[k], zero, _CMP_GE_OQ),
                                                       _mm256_cmp_ps(tex_x[k], w, _CMP_LT_OQ)),
                                         _mm256_and_ps(_mm256_cmp_ps(tex_y[k], zero, _CMP_GE_OQ),
                                                       _mm256_cmp_ps(tex_y[k], h, _CMP_LT_OQ))));
                    valid[k] = v;
                    const __m256i idx = _mm256_add_epi32(
                        _mm256_mullo_epi32(_mm256_cvttps_epi32(_mm256_and_ps(v, tex_y[k])), stride),
                        _mm256_cvttps_epi32(_mm256_and_ps(v, tex_x[k])));
                    inv_w[k] = fetch<kFetch>(j.eye_inv_w, idx, v);
                }
                for (int k = 0; k < G; ++k) { // steps 4 and 5: depth test, falloff
                    Group& q = g[k];
                    if constexpr (kWork == Work::fetch_only) {
                        const __m256 occluded = _mm256_and_ps(
                            valid[k], _mm256_cmp_ps(_mm256_sub_ps(zero, inv_w[k]),
                                                    _mm256_add_ps(sz[k], bias), _CMP_GE_OQ));
                        q.occ = _mm256_add_ps(q.occ, _mm256_and_ps(occluded, one));
                    } else {
                        const __m256 ox =
                            _mm256_sub_ps(_mm256_mul_ps(_mm256_add_ps(tex_x[k], half),
                                                        _mm256_set1_ps(j.two_over_width)),
                                          one);
                        const __m256 oy =
                            _mm256_sub_ps(_mm256_mul_ps(_mm256_add_ps(tex_y[k], half),
                                                        _mm256_set1_ps(j.two_over_height)),
                                          one);
                        const __m256 oxe =
                            _mm256_mul_ps(_mm256_mul_ps(ox, _mm256_set1_ps(j.inv_p00)), inv_w[k]);
                        const __m256 oye =
                            _mm256_mul_ps(_mm256_mul_ps(oy, _mm256_set1_ps(j.inv_p11)), inv_w[k]);
                        const __m256 oze = _mm256_sub_ps(zero, inv_w[k]);
                        const __m256 ddx = _mm256_sub_ps(oxe, q.px), ddy = _mm256_sub_ps(oye, q.py),
                                     ddz = _mm256_sub_ps(oze, q.pz);
                        __m256 occluded =
                            _mm256_cmp_ps(oze, _mm256_add_ps(sz[k], bias), _CMP_GE_OQ);
                        const __m256 dn = _mm256_add_ps(
                            _mm256_add_ps(_mm256_mul_ps(ddx, q.nx), _mm256_mul_ps(ddy, q.ny)),
                            _mm256_mul_ps(ddz, q.nz));
                        occluded = _mm256_and_ps(
                            _mm256_and_ps(occluded, _mm256_cmp_ps(dn, bias, _CMP_GT_OQ)), valid[k]);
                        const __m256 dist = _mm256_sqrt_ps(_mm256_add_ps(
                            _mm256_add_ps(_mm256_mul_ps(ddx, ddx), _mm256_mul_ps(ddy, ddy)),
                            _mm256_mul_ps(ddz, ddz)));
                        const __m256 t = _mm256_mul_ps(dist, _mm256_set1_ps(j.inv_radius));
                        const __m256 weight =
                            _mm256_and_ps(_mm256_cmp_ps(t, one, _CMP_LT_OQ), _mm256_sub_ps(one, t));
                        q.occ = _mm256_add_ps(q.occ, _mm256_and_ps(occluded, weight));
                    }
                }
            }
            for (int k = 0; k < G && x + 8 * k < x1; ++k) {
                const __m256 ao = _mm256_sub_ps(one, _mm256_div_ps(g[k].occ, samples));
                _mm256_storeu_ps(j.out + row + size_t(x + 8 * k),
                                 _mm256_blendv_ps(one, ao, g[k].fg));
            }
        }
    }
}

// The same kernels 16 lanes wide (AVX-512F): the same operations per lane in the same order, with
// the lane masks in mask registers.
#define FLOOR_AVX512 __attribute__((target("avx512f")))

struct Group16 {
    __m512 px, py, pz, nx, ny, nz, tx, ty, tz, bx, by, bz, occ;
    __mmask16 fg;
};

template <Fetch kFetch>
FLOOR_AVX512 inline __m512 fetch16(const float* base, __m512i idx, __mmask16 valid) {
    if constexpr (kFetch == Fetch::gather) {
        return _mm512_mask_i32gather_ps(_mm512_set1_ps(1.0f), valid, idx, base, 4);
    } else { // invalid lanes index texel 0, then take the fallback
        alignas(64) int i[16];
        _mm512_store_si512(i, idx);
        alignas(64) float v[16];
        for (int l = 0; l < 16; ++l) v[l] = base[i[l]];
        return _mm512_mask_blend_ps(valid, _mm512_set1_ps(1.0f), _mm512_load_ps(v));
    }
}

template <int G, Fetch kFetch, Work kWork>
FLOOR_AVX512 void floor_rows16(const FloorJob& j, int x0, int x1, int y0, int y1) {
    const PixelFrames& f = *j.f;
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f),
                 half = _mm512_set1_ps(0.5f);
    const __m512 w = _mm512_set1_ps(float(j.width)), h = _mm512_set1_ps(float(j.height));
    const __m512 radius = _mm512_set1_ps(j.radius), bias = _mm512_set1_ps(j.bias_eye);
    const __m512 p00 = _mm512_set1_ps(j.p00), p11 = _mm512_set1_ps(j.p11);
    const __m512i stride = _mm512_set1_epi32(int(j.stride));
    const __m512 samples = _mm512_set1_ps(float(j.samples));
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * j.stride;
        for (int x = x0; x < x1; x += 16 * G) {
            Group16 g[G];
            for (int k = 0; k < G; ++k) {
                const size_t at = row + size_t(x + 16 * k); // past the width: padding
                g[k] = {_mm512_loadu_ps(&f.px[at]),
                        _mm512_loadu_ps(&f.py[at]),
                        _mm512_loadu_ps(&f.pz[at]),
                        _mm512_loadu_ps(&f.nx[at]),
                        _mm512_loadu_ps(&f.ny[at]),
                        _mm512_loadu_ps(&f.nz[at]),
                        _mm512_loadu_ps(&f.tx[at]),
                        _mm512_loadu_ps(&f.ty[at]),
                        _mm512_loadu_ps(&f.tz[at]),
                        _mm512_loadu_ps(&f.bx[at]),
                        _mm512_loadu_ps(&f.by[at]),
                        _mm512_loadu_ps(&f.bz[at]),
                        zero,
                        _mm512_cmp_ps_mask(_mm512_loadu_ps(&f.foreground[at]), zero, _CMP_GT_OQ)};
            }
            for (int i = 0; i < j.samples; ++i) {
                const __m512 kx = _mm512_set1_ps(j.kx[size_t(i)]),
                             ky = _mm512_set1_ps(j.ky[size_t(i)]),
                             kz = _mm512_set1_ps(j.kz[size_t(i)]);
                __m512 sz[G], tex_x[G], tex_y[G], inv_w[G];
                __mmask16 valid[G];
                for (int k = 0; k < G; ++k) { // step 2 and 3: sample, texel, occluder
                    const Group16& q = g[k];
                    const __m512 dx = _mm512_add_ps(
                        _mm512_add_ps(_mm512_mul_ps(q.tx, kx), _mm512_mul_ps(q.bx, ky)),
                        _mm512_mul_ps(q.nx, kz));
                    const __m512 dy = _mm512_add_ps(
                        _mm512_add_ps(_mm512_mul_ps(q.ty, kx), _mm512_mul_ps(q.by, ky)),
                        _mm512_mul_ps(q.ny, kz));
                    const __m512 dz = _mm512_add_ps(
                        _mm512_add_ps(_mm512_mul_ps(q.tz, kx), _mm512_mul_ps(q.bz, ky)),
                        _mm512_mul_ps(q.nz, kz));
                    const __m512 sx = _mm512_add_ps(q.px, _mm512_mul_ps(dx, radius));
                    const __m512 sy = _mm512_add_ps(q.py, _mm512_mul_ps(dy, radius));
                    sz[k] = _mm512_add_ps(q.pz, _mm512_mul_ps(dz, radius));
                    const __m512 clip_w = _mm512_sub_ps(zero, sz[k]);
                    __mmask16 v = q.fg & _mm512_cmp_ps_mask(clip_w, zero, _CMP_GT_OQ);
                    const __m512 inv = _mm512_div_ps(one, clip_w);
                    const __m512 ndc_x = _mm512_mul_ps(_mm512_mul_ps(p00, sx), inv);
                    const __m512 ndc_y = _mm512_mul_ps(_mm512_mul_ps(p11, sy), inv);
                    tex_x[k] = _mm512_maskz_roundscale_ps(
                        __mmask16(0xffff),
                        _mm512_mul_ps(_mm512_add_ps(_mm512_mul_ps(ndc_x, half), half), w),
                        _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
                    tex_y[k] = _mm512_maskz_roundscale_ps(
                        __mmask16(0xffff),
                        _mm512_mul_ps(_mm512_add_ps(_mm512_mul_ps(ndc_y, half), half), h),
                        _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
                    v &= _mm512_cmp_ps_mask(tex_x[k], zero, _CMP_GE_OQ) &
                         _mm512_cmp_ps_mask(tex_x[k], w, _CMP_LT_OQ) &
                         _mm512_cmp_ps_mask(tex_y[k], zero, _CMP_GE_OQ) &
                         _mm512_cmp_ps_mask(tex_y[k], h, _CMP_LT_OQ);
                    valid[k] = v;
                    const __m512i idx = _mm512_add_epi32(
                        _mm512_mullo_epi32(_mm512_maskz_cvttps_epi32(
                                               __mmask16(0xffff), _mm512_maskz_mov_ps(v, tex_y[k])),
                                           stride),
                        _mm512_maskz_cvttps_epi32(__mmask16(0xffff),
                                                  _mm512_maskz_mov_ps(v, tex_x[k])));
                    inv_w[k] = fetch16<kFetch>(j.eye_inv_w, idx, v);
                }
                for (int k = 0; k < G; ++k) { // steps 4 and 5: depth test, falloff
                    Group16& q = g[k];
                    if constexpr (kWork == Work::fetch_only) {
                        const __mmask16 occluded =
                            valid[k] & _mm512_cmp_ps_mask(_mm512_sub_ps(zero, inv_w[k]),
                                                          _mm512_add_ps(sz[k], bias), _CMP_GE_OQ);
                        q.occ = _mm512_add_ps(q.occ, _mm512_maskz_mov_ps(occluded, one));
                    } else {
                        const __m512 ox =
                            _mm512_sub_ps(_mm512_mul_ps(_mm512_add_ps(tex_x[k], half),
                                                        _mm512_set1_ps(j.two_over_width)),
                                          one);
                        const __m512 oy =
                            _mm512_sub_ps(_mm512_mul_ps(_mm512_add_ps(tex_y[k], half),
                                                        _mm512_set1_ps(j.two_over_height)),
                                          one);
                        const __m512 oxe =
                            _mm512_mul_ps(_mm512_mul_ps(ox, _mm512_set1_ps(j.inv_p00)), inv_w[k]);
                        const __m512 oye =
                            _mm512_mul_ps(_mm512_mul_ps(oy, _mm512_set1_ps(j.inv_p11)), inv_w[k]);
                        const __m512 oze = _mm512_sub_ps(zero, inv_w[k]);
                        const __m512 ddx = _mm512_sub_ps(oxe, q.px), ddy = _mm512_sub_ps(oye, q.py),
                                     ddz = _mm512_sub_ps(oze, q.pz);
                        __mmask16 occluded =
                            _mm512_cmp_ps_mask(oze, _mm512_add_ps(sz[k], bias), _CMP_GE_OQ);
                        const __m512 dn = _mm512_add_ps(
                            _mm512_add_ps(_mm512_mul_ps(ddx, q.nx), _mm512_mul_ps(ddy, q.ny)),
                            _mm512_mul_ps(ddz, q.nz));
                        occluded &= _mm512_cmp_ps_mask(dn, bias, _CMP_GT_OQ) & valid[k];
                        const __m512 dist = _mm512_maskz_sqrt_ps(
                            __mmask16(0xffff), _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(ddx, ddx),
                                                                           _mm512_mul_ps(ddy, ddy)),
                                                             _mm512_mul_ps(ddz, ddz)));
                        const __m512 t = _mm512_mul_ps(dist, _mm512_set1_ps(j.inv_radius));
                        const __mmask16 near = _mm512_cmp_ps_mask(t, one, _CMP_LT_OQ);
                        q.occ = _mm512_add_ps(
                            q.occ, _mm512_maskz_mov_ps(occluded & near, _mm512_sub_ps(one, t)));
                    }
                }
            }
            for (int k = 0; k < G && x + 16 * k < x1; ++k) {
                const __m512 ao = _mm512_sub_ps(one, _mm512_div_ps(g[k].occ, samples));
                _mm512_storeu_ps(j.out + row + size_t(x + 16 * k),
                                 _mm512_mask_blend_ps(g[k].fg, one, ao));
            }
        }
    }
}

using RowsFn = void (*)(const FloorJob&, int, int, int, int);

struct Kernel {
    const char* name;
    SimdPath isa;   // the library's path for its own row; the floor kernels' instruction set
    RowsFn rows;    // nullptr: the library's compute_ao
    bool same_bits; // must equal the library's raw AO
};

constexpr SimdPath kAvx2 = SimdPath::avx2, kAvx512 = SimdPath::avx512;
const Kernel kKernels[] = {
    {"library seed kernel (avx2)", kAvx2, nullptr, true},
    {"full, 8 groups, gather", kAvx2, floor_rows<8, Fetch::gather, Work::full>, true},
    {"full, 4 groups, gather", kAvx2, floor_rows<4, Fetch::gather, Work::full>, true},
    {"full, 1 group, gather", kAvx2, floor_rows<1, Fetch::gather, Work::full>, true},
    {"full, 8 groups, scalar loads", kAvx2, floor_rows<8, Fetch::scalar_loads, Work::full>, true},
    {"fetch, 8 groups, gather", kAvx2, floor_rows<8, Fetch::gather, Work::fetch_only>, false},
    {"fetch, 8 groups, scalar loads", kAvx2, floor_rows<8, Fetch::scalar_loads, Work::fetch_only>,
     false},
    {"library seed kernel (avx512)", kAvx512, nullptr, true},
    {"full, 4 groups of 16, gather", kAvx512, floor_rows16<4, Fetch::gather, Work::full>, true},
    {"full, 2 groups of 16, gather", kAvx512, floor_rows16<2, Fetch::gather, Work::full>, true},
    {"full, 4 groups of 16, scalar loads", kAvx512,
     floor_rows16<4, Fetch::scalar_loads, Work::full>, true},
    {"fetch, 4 groups of 16, gather", kAvx512, floor_rows16<4, Fetch::gather, Work::fetch_only>,
     false},
    {"fetch, 4 groups of 16, scalar loads", kAvx512,
     floor_rows16<4, Fetch::scalar_loads, Work::fetch_only>, false},
};
constexpr int kKernelCount = int(sizeof kKernels / sizeof kKernels[0]);

bool same_bits(const FloatPlane& a, const FloatPlane& b) {
    for (int y = 0; y < a.height(); ++y)
        if (std::memcmp(a.row(y), b.row(y), size_t(a.width()) * sizeof(float)) != 0) return false;
    return true;
}

} // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 7;
    const int samples = argc > 2 ? std::max(1, std::atoi(argv[2])) : 16;
    const float radius_fraction = argc > 3 ? float(std::atof(argv[3])) : 0.05f;
    const std::string mesh = argc > 4 ? argv[4] : "sponza";
    const std::string which = argc > 5 ? argv[5] : "both";
    if (!__builtin_cpu_supports("avx2")) {
        std::printf("seed_floor_bench: the floor kernels need AVX2, which this CPU lacks\n");
        return 0;
    }
    // The AVX-512 rows where the CPU has it and the library would run its avx512 path.
    const bool with_avx512 = simd_path_supported(SimdPath::avx512);
    auto runs = [&](const Kernel& k) { return k.isa == kAvx2 || with_avx512; };
    const double cross_before = bench::cross_core_read_ratio();
    Scene scene = load_scene(bench::shared_meshes() / (mesh + ".view"));
    SsaoParams p;
    p.sampling.samples = samples;
    p.occlusion.bias = 0.025f;
    p.occlusion.falloff_power = 1;
    p.blur.mode = BlurMode::none;
    // The same world radius at both sizes: R = fraction x the bounding-box diagonal (default_radius
    // is 3 % of it).
    p.occlusion.radius = default_radius(scene.mesh) / 0.03f * radius_fraction;
    const std::vector<glm::vec3> kernel =
        make_sample_kernel(samples, p.sampling.hemisphere, p.sampling.seed);
    const std::vector<glm::vec3> noise =
        make_noise_texture(p.sampling.noise_size, p.sampling.hemisphere, p.sampling.seed);

    std::printf("seed kernel against its floor: %s, %d samples, radius %.5f (%.3g x diagonal), "
                "bias %.3g, falloff 1, 2 threads, median of %d frames, kernels alternating frame "
                "by frame\n\n",
                mesh.c_str(), samples, double(p.occlusion.radius), double(radius_fraction),
                double(p.occlusion.bias), repeats);
    std::printf(
        "| size | kernel | ms | ns per pixel-sample | / floor (fastest full kernel of its "
        "instruction set) | same bits as the library (avx2) |\n|---|---|---:|---:|---:|---|\n");
    int status = 0;
    const std::pair<int, int> sizes[] = {{1920, 1080}, {3840, 2160}};
    for (int s = 0; s < 2; ++s) {
        const auto [W, H] = sizes[s];
        if (which != "both" && which != std::to_string(H)) continue;
        scene.camera.width = W;
        scene.camera.height = H;
        RasterParams rp;
        rp.width = W;
        rp.height = H;
        rp.threads = 2;
        const glm::mat4 P = projection_matrix(scene.camera);
        const GBuffer g = rasterize(scene.mesh, view_matrix(scene.camera), P, rp);
        const Projection proj = make_projection(P);
        ViewSpace view;
        prepare_view_space(g, proj, 2, view);
        const PixelFrames frames = make_frames(g, proj, view, noise, p.sampling.noise_size);
        FloorJob j;
        j.width = W;
        j.height = H;
        j.samples = samples;
        j.stride = g.depth.stride();
        j.eye_inv_w = view.eye_inv_w.data();
        j.f = &frames;
        for (const glm::vec3& v : kernel)
            j.kx.push_back(v.x), j.ky.push_back(v.y), j.kz.push_back(v.z);
        j.p00 = proj.p00, j.p11 = proj.p11, j.inv_p00 = proj.inv_p00, j.inv_p11 = proj.inv_p11;
        j.two_over_width = 2.0f / float(W), j.two_over_height = 2.0f / float(H);
        j.radius = p.occlusion.radius, j.inv_radius = 1.0f / p.occlusion.radius;
        j.bias_eye = p.occlusion.bias * p.occlusion.radius;

        // The library's traversal: 256 x 32 tiles in Morton order (seed_method.cpp).
        const std::vector<TileRect> tiles = morton_tiles(W, H, 256, 32);
        std::vector<FloatPlane> out(kKernelCount);
        SsaoWorkspace ws;
        std::vector<std::vector<double>> t(kKernelCount);
        for (int r = -1; r < repeats; ++r)
            for (int k = 0; k < kKernelCount; ++k) {
                if (!runs(kKernels[k])) continue;
                const double a = bench::now_ms();
                if (!kKernels[k].rows) {
                    compute_ao(g, proj, p, kKernels[k].isa, 2, out[size_t(k)], ws);
                } else {
                    out[size_t(k)].resize(W, H);
                    j.out = out[size_t(k)].data();
                    const RowsFn rows = kKernels[k].rows;
                    parallel_chunks(2, int(tiles.size()), 1, [&](int t0, int t1) {
                        for (int t = t0; t < t1; ++t) {
                            const TileRect& q = tiles[size_t(t)];
                            rows(j, q.x0, q.x1, q.y0, q.y1);
                        }
                    });
                }
                const double ms = bench::now_ms() - a;
                if (r >= 0) t[size_t(k)].push_back(ms);
            }
        const double px_samples = double(W) * double(H) * double(samples);
        // The floor of each instruction set: its fastest floor kernel that does all of the work.
        auto floor_of = [&](SimdPath isa) {
            double floor_ms = 0;
            for (int k = 0; k < kKernelCount; ++k) {
                const Kernel& kk = kKernels[k];
                if (!runs(kk) || kk.isa != isa || !kk.rows || !kk.same_bits) continue;
                const double ms = bench::median(t[size_t(k)]);
                if (floor_ms == 0 || ms < floor_ms) floor_ms = ms;
            }
            return floor_ms;
        };
        for (int k = 0; k < kKernelCount; ++k) {
            if (!runs(kKernels[k])) continue;
            const double floor_ms = floor_of(kKernels[k].isa);
            const double ms = bench::median(t[size_t(k)]);
            const bool same = same_bits(out[size_t(k)], out[0]);
            if (kKernels[k].same_bits && !same) status = 1;
            std::printf("| %dx%d | %s | %.2f | %.3f | %.2fx | %s |\n", W, H, kKernels[k].name, ms,
                        ms * 1e6 / px_samples, ms / floor_ms,
                        kKernels[k].same_bits ? (same ? "yes" : "NO") : "(not the same work)");
        }
        std::fflush(stdout);
    }
    if (status) std::printf("\nFAILED: a full floor kernel did not give the library's bits\n");
    std::printf("\nReading another core's writes (bench_util.h): %.2fx before, %.2fx after.\n",
                cross_before, bench::cross_core_read_ratio());
    return status;
}

#else

int main() {
    std::printf("seed_floor_bench: the floor kernels are written for x86-64 AVX2\n");
    return 0;
}

#endif
