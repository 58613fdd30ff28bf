// The lane types of the rasterizer's tile kernel, one `Lanes` struct per instruction set, chosen by
// the macro its translation unit defines before including band_kernel.inl (SSAO_RASTER_SSE41,
// SSAO_RASTER_AVX2 or SSAO_RASTER_AVX512 on x86-64, SSAO_RASTER_NEON on aarch64). The kernel is
// written once against these operations, which give the same results lane by lane on every ISA.
//
// A block is kWidth pixels: float depth, int32 records and edge values fill one register each, and
// the double-precision depth of a block two registers of kWidth / 2 lanes (`lo` and `hi` half).
// Only IEEE-exact operations: no FMA, no reciprocal or rsqrt approximations. min and max keep the
// operand order of the hardware instructions (the second operand on ties and NaN), which the
// kernel's depth clamp relies on to turn -0.0 into +0.0.
//
// Everything here has internal linkage and uses intrinsics only (see raster_internal.h).
#pragma once

#if defined(SSAO_RASTER_NEON)
#include <arm_neon.h>
#else
#include <immintrin.h>
#endif

#include <cstdint>

namespace ssao::raster_detail {
namespace {

#if defined(SSAO_RASTER_SSE41)
struct Lanes {
    static constexpr int kWidth = 4;
    using F = __m128;   // float lanes
    using I = __m128i;  // int32 lanes
    using D = __m128d;  // double lanes, kWidth / 2
    using M = __m128;   // mask of float and int32 lanes: all-ones lanes
    using DM = __m128d; // mask of double lanes

    static D dset1(double v) { return _mm_set1_pd(v); }
    static D diota() { return _mm_setr_pd(0.0, 1.0); }
    static D add(D a, D b) { return _mm_add_pd(a, b); }
    static D sub(D a, D b) { return _mm_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm_mul_pd(a, b); }
    static D div(D a, D b) { return _mm_div_pd(a, b); }
    static D floor(D a) { return _mm_floor_pd(a); }
    static D min(D a, D b) { return _mm_min_pd(a, b); }
    static D max(D a, D b) { return _mm_max_pd(a, b); }
    static DM lt(D a, D b) { return _mm_cmplt_pd(a, b); }
    static DM ge(D a, D b) { return _mm_cmpge_pd(a, b); }
    static D dec_where(DM m, D a) { return _mm_sub_pd(a, _mm_and_pd(m, _mm_set1_pd(1.0))); }
    static D inc_where(DM m, D a) { return _mm_add_pd(a, _mm_and_pd(m, _mm_set1_pd(1.0))); }
    static void dstore(double* p, D v) { _mm_store_pd(p, v); } // aligned
    // kWidth / 2 integer-valued lanes to int32 (exact).
    static void dstore_int(int32_t* p, D v) {
        _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_cvtpd_epi32(v));
    }
    // float(lo) in the low half of the lanes, float(hi) in the high half (each rounded once).
    static F narrow(D lo, D hi) { return _mm_movelh_ps(_mm_cvtpd_ps(lo), _mm_cvtpd_ps(hi)); }

    static F fset1(float v) { return _mm_set1_ps(v); }
    static F fzero() { return _mm_setzero_ps(); }
    static F fiota() { return _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f); }
    static F fload(const float* p) { return _mm_load_ps(p); } // aligned
    static void fstore(float* p, F v) { _mm_store_ps(p, v); }
    static F add(F a, F b) { return _mm_add_ps(a, b); }
    static F sub(F a, F b) { return _mm_sub_ps(a, b); }
    static F mul(F a, F b) { return _mm_mul_ps(a, b); }
    static F div(F a, F b) { return _mm_div_ps(a, b); }
    static F sqrt(F a) { return _mm_sqrt_ps(a); }
    static F min(F a, F b) { return _mm_min_ps(a, b); }
    static F max(F a, F b) { return _mm_max_ps(a, b); }
    static M lt(F a, F b) { return _mm_cmplt_ps(a, b); }
    static M gt(F a, F b) { return _mm_cmpgt_ps(a, b); }
    static F select(M m, F a, F b) { return _mm_blendv_ps(b, a, m); } // a where m
    static F zero_unless(M m, F a) { return _mm_and_ps(m, a); }

    static I iset1(int32_t v) { return _mm_set1_epi32(v); }
    static I iiota() { return _mm_setr_epi32(0, 1, 2, 3); }
    static I iload(const uint32_t* p) { return _mm_load_si128(reinterpret_cast<const I*>(p)); }
    static void istore(uint32_t* p, I v) { _mm_store_si128(reinterpret_cast<I*>(p), v); }
    static I add(I a, I b) { return _mm_add_epi32(a, b); }
    static I bor(I a, I b) { return _mm_or_si128(a, b); }
    static I mullo(I a, I b) { return _mm_mullo_epi32(a, b); }
    static M eq(I a, I b) { return _mm_castsi128_ps(_mm_cmpeq_epi32(a, b)); }
    static M gt(I a, I b) { return _mm_castsi128_ps(_mm_cmpgt_epi32(a, b)); }
    static I select(M m, I a, I b) {
        return _mm_castps_si128(_mm_blendv_ps(_mm_castsi128_ps(b), _mm_castsi128_ps(a), m));
    }
    // Lane l takes lane l - 1 (lane 0 the last one).
    static I rotate_up(I a) { return _mm_shuffle_epi32(a, _MM_SHUFFLE(2, 1, 0, 3)); }

    static M mand(M a, M b) { return _mm_and_ps(a, b); }
    static M mandnot(M a, M b) { return _mm_andnot_ps(a, b); } // ~a & b
    static unsigned bits(M m) { return unsigned(_mm_movemask_ps(m)); }
    static M from_bits(unsigned b) {
        const __m128i bit = _mm_setr_epi32(1, 2, 4, 8);
        return _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(int(b)), bit), bit));
    }
};
#elif defined(SSAO_RASTER_AVX2)
struct Lanes {
    static constexpr int kWidth = 8;
    using F = __m256;
    using I = __m256i;
    using D = __m256d;
    using M = __m256;
    using DM = __m256d;

    static D dset1(double v) { return _mm256_set1_pd(v); }
    static D diota() { return _mm256_setr_pd(0.0, 1.0, 2.0, 3.0); }
    static D add(D a, D b) { return _mm256_add_pd(a, b); }
    static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
    static D div(D a, D b) { return _mm256_div_pd(a, b); }
    static D floor(D a) { return _mm256_floor_pd(a); }
    static D min(D a, D b) { return _mm256_min_pd(a, b); }
    static D max(D a, D b) { return _mm256_max_pd(a, b); }
    static DM lt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
    static DM ge(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
    static D dec_where(DM m, D a) {
        return _mm256_sub_pd(a, _mm256_and_pd(m, _mm256_set1_pd(1.0)));
    }
    static D inc_where(DM m, D a) {
        return _mm256_add_pd(a, _mm256_and_pd(m, _mm256_set1_pd(1.0)));
    }
    static void dstore(double* p, D v) { _mm256_store_pd(p, v); }
    static void dstore_int(int32_t* p, D v) {
        _mm_store_si128(reinterpret_cast<__m128i*>(p), _mm256_cvtpd_epi32(v));
    }
    static F narrow(D lo, D hi) {
        return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm256_cvtpd_ps(lo)),
                                    _mm256_cvtpd_ps(hi), 1);
    }

    static F fset1(float v) { return _mm256_set1_ps(v); }
    static F fzero() { return _mm256_setzero_ps(); }
    static F fiota() { return _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f); }
    static F fload(const float* p) { return _mm256_load_ps(p); }
    static void fstore(float* p, F v) { _mm256_store_ps(p, v); }
    static F add(F a, F b) { return _mm256_add_ps(a, b); }
    static F sub(F a, F b) { return _mm256_sub_ps(a, b); }
    static F mul(F a, F b) { return _mm256_mul_ps(a, b); }
    static F div(F a, F b) { return _mm256_div_ps(a, b); }
    static F sqrt(F a) { return _mm256_sqrt_ps(a); }
    static F min(F a, F b) { return _mm256_min_ps(a, b); }
    static F max(F a, F b) { return _mm256_max_ps(a, b); }
    static M lt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
    static M gt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
    static F select(M m, F a, F b) { return _mm256_blendv_ps(b, a, m); }
    static F zero_unless(M m, F a) { return _mm256_and_ps(m, a); }

    static I iset1(int32_t v) { return _mm256_set1_epi32(v); }
    static I iiota() { return _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7); }
    static I iload(const uint32_t* p) { return _mm256_load_si256(reinterpret_cast<const I*>(p)); }
    static void istore(uint32_t* p, I v) { _mm256_store_si256(reinterpret_cast<I*>(p), v); }
    static I add(I a, I b) { return _mm256_add_epi32(a, b); }
    static I bor(I a, I b) { return _mm256_or_si256(a, b); }
    static I mullo(I a, I b) { return _mm256_mullo_epi32(a, b); }
    static M eq(I a, I b) { return _mm256_castsi256_ps(_mm256_cmpeq_epi32(a, b)); }
    static M gt(I a, I b) { return _mm256_castsi256_ps(_mm256_cmpgt_epi32(a, b)); }
    static I select(M m, I a, I b) {
        return _mm256_castps_si256(
            _mm256_blendv_ps(_mm256_castsi256_ps(b), _mm256_castsi256_ps(a), m));
    }
    static I rotate_up(I a) {
        return _mm256_permutevar8x32_epi32(a, _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6));
    }

    static M mand(M a, M b) { return _mm256_and_ps(a, b); }
    static M mandnot(M a, M b) { return _mm256_andnot_ps(a, b); }
    static unsigned bits(M m) { return unsigned(_mm256_movemask_ps(m)); }
    static M from_bits(unsigned b) {
        const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        return _mm256_castsi256_ps(
            _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(b)), bit), bit));
    }
};
#elif defined(SSAO_RASTER_AVX512)
// Masks are mask registers: bits() and from_bits() cost nothing, and a select or a zero_unless
// folds into the masked form of the instruction before it.
struct Lanes {
    static constexpr int kWidth = 16;
    using F = __m512;
    using I = __m512i;
    using D = __m512d;
    using M = __mmask16;
    using DM = __mmask8;

    static D dset1(double v) { return _mm512_set1_pd(v); }
    static D diota() { return _mm512_setr_pd(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0); }
    static D add(D a, D b) { return _mm512_add_pd(a, b); }
    static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
    static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
    static D div(D a, D b) { return _mm512_div_pd(a, b); }
    static D floor(D a) { return _mm512_floor_pd(a); }
    static D min(D a, D b) { return _mm512_min_pd(a, b); }
    static D max(D a, D b) { return _mm512_max_pd(a, b); }
    static DM lt(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
    static DM ge(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ); }
    static D dec_where(DM m, D a) { return _mm512_mask_sub_pd(a, m, a, _mm512_set1_pd(1.0)); }
    static D inc_where(DM m, D a) { return _mm512_mask_add_pd(a, m, a, _mm512_set1_pd(1.0)); }
    static void dstore(double* p, D v) { _mm512_store_pd(p, v); }
    static void dstore_int(int32_t* p, D v) {
        _mm256_store_si256(reinterpret_cast<__m256i*>(p), _mm512_cvtpd_epi32(v));
    }
    static F narrow(D lo, D hi) {
        return _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(lo)), _mm512_cvtpd_ps(hi),
                                  1);
    }

    static F fset1(float v) { return _mm512_set1_ps(v); }
    static F fzero() { return _mm512_setzero_ps(); }
    static F fiota() {
        return _mm512_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 10.0f,
                              11.0f, 12.0f, 13.0f, 14.0f, 15.0f);
    }
    static F fload(const float* p) { return _mm512_load_ps(p); }
    static void fstore(float* p, F v) { _mm512_store_ps(p, v); }
    static F add(F a, F b) { return _mm512_add_ps(a, b); }
    static F sub(F a, F b) { return _mm512_sub_ps(a, b); }
    static F mul(F a, F b) { return _mm512_mul_ps(a, b); }
    static F div(F a, F b) { return _mm512_div_ps(a, b); }
    static F sqrt(F a) { return _mm512_sqrt_ps(a); }
    static F min(F a, F b) { return _mm512_min_ps(a, b); }
    static F max(F a, F b) { return _mm512_max_ps(a, b); }
    static M lt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
    static M gt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
    static F select(M m, F a, F b) { return _mm512_mask_blend_ps(m, b, a); }
    static F zero_unless(M m, F a) { return _mm512_maskz_mov_ps(m, a); }

    static I iset1(int32_t v) { return _mm512_set1_epi32(v); }
    static I iiota() {
        return _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    }
    static I iload(const uint32_t* p) { return _mm512_load_si512(p); }
    static void istore(uint32_t* p, I v) { _mm512_store_si512(p, v); }
    static I add(I a, I b) { return _mm512_add_epi32(a, b); }
    static I bor(I a, I b) { return _mm512_or_si512(a, b); }
    static I mullo(I a, I b) { return _mm512_mullo_epi32(a, b); }
    static M eq(I a, I b) { return _mm512_cmpeq_epi32_mask(a, b); }
    static M gt(I a, I b) { return _mm512_cmpgt_epi32_mask(a, b); }
    static I select(M m, I a, I b) { return _mm512_mask_blend_epi32(m, b, a); }
    static I rotate_up(I a) { return _mm512_alignr_epi32(a, a, 15); }

    static M mand(M a, M b) { return M(a & b); }
    static M mandnot(M a, M b) { return M(~a & b); }
    static unsigned bits(M m) { return m; }
    static M from_bits(unsigned b) { return M(b); }
};
#elif defined(SSAO_RASTER_NEON)
// AArch64 Advanced SIMD: the SSE4.1 Lanes operation for operation, with SSE's results where the
// instructions differ. min and max are compare-and-select, because vminq/vmaxq return NaN for a
// NaN operand and order -0.0 below +0.0 (SSE returns the second operand in both cases);
// conversions to int32 give INT32_MIN out of range and for NaN, as cvtpd2dq does; bits() reads
// the sign bit of each lane, as movemask does. No fused multiply-add anywhere.
struct Lanes {
    static constexpr int kWidth = 4;
    using F = float32x4_t; // float lanes
    using I = int32x4_t;   // int32 lanes
    using D = float64x2_t; // double lanes, kWidth / 2
    using M = uint32x4_t;  // mask of float and int32 lanes: all-ones lanes
    using DM = uint64x2_t; // mask of double lanes

    static D dset1(double v) { return vdupq_n_f64(v); }
    static D diota() {
        static constexpr double k[2] = {0.0, 1.0};
        return vld1q_f64(k);
    }
    static D add(D a, D b) { return vaddq_f64(a, b); }
    static D sub(D a, D b) { return vsubq_f64(a, b); }
    static D mul(D a, D b) { return vmulq_f64(a, b); }
    static D div(D a, D b) { return vdivq_f64(a, b); }
    static D floor(D a) { return vrndmq_f64(a); }
    static D min(D a, D b) { return vbslq_f64(vcltq_f64(a, b), a, b); } // a < b ? a : b
    static D max(D a, D b) { return vbslq_f64(vcgtq_f64(a, b), a, b); } // a > b ? a : b
    static DM lt(D a, D b) { return vcltq_f64(a, b); }
    static DM ge(D a, D b) { return vcgeq_f64(a, b); }
    static D dec_where(DM m, D a) { return vsubq_f64(a, and_one(m)); }
    static D inc_where(DM m, D a) { return vaddq_f64(a, and_one(m)); }
    static void dstore(double* p, D v) { vst1q_f64(p, v); }
    // kWidth / 2 integer-valued lanes to int32 (exact); rounded to nearest-even and INT32_MIN
    // outside the int32 range or for NaN, as _mm_cvtpd_epi32.
    static void dstore_int(int32_t* p, D v) {
        const int64x2_t r = vcvtnq_s64_f64(v); // saturates at the int64 range, NaN -> 0
        const uint64x2_t ok = vandq_u64(
            vandq_u64(vcgeq_s64(r, vdupq_n_s64(INT32_MIN)), vcleq_s64(r, vdupq_n_s64(INT32_MAX))),
            vceqq_f64(v, v));
        vst1_s32(p, vmovn_s64(vbslq_s64(ok, r, vdupq_n_s64(INT32_MIN))));
    }
    // float(lo) in the low half of the lanes, float(hi) in the high half (each rounded once).
    static F narrow(D lo, D hi) { return vcvt_high_f32_f64(vcvt_f32_f64(lo), hi); }

    static F fset1(float v) { return vdupq_n_f32(v); }
    static F fzero() { return vdupq_n_f32(0.0f); }
    static F fiota() {
        static constexpr float k[4] = {0.0f, 1.0f, 2.0f, 3.0f};
        return vld1q_f32(k);
    }
    static F fload(const float* p) { return vld1q_f32(p); }
    static void fstore(float* p, F v) { vst1q_f32(p, v); }
    static F add(F a, F b) { return vaddq_f32(a, b); }
    static F sub(F a, F b) { return vsubq_f32(a, b); }
    static F mul(F a, F b) { return vmulq_f32(a, b); }
    static F div(F a, F b) { return vdivq_f32(a, b); }
    static F sqrt(F a) { return vsqrtq_f32(a); }
    static F min(F a, F b) { return vbslq_f32(vcltq_f32(a, b), a, b); } // a < b ? a : b
    static F max(F a, F b) { return vbslq_f32(vcgtq_f32(a, b), a, b); } // a > b ? a : b
    static M lt(F a, F b) { return vcltq_f32(a, b); }
    static M gt(F a, F b) { return vcgtq_f32(a, b); }
    static F select(M m, F a, F b) { return vbslq_f32(m, a, b); } // a where m
    static F zero_unless(M m, F a) {
        return vreinterpretq_f32_u32(vandq_u32(m, vreinterpretq_u32_f32(a)));
    }

    static I iset1(int32_t v) { return vdupq_n_s32(v); }
    static I iiota() {
        static constexpr int32_t k[4] = {0, 1, 2, 3};
        return vld1q_s32(k);
    }
    static I iload(const uint32_t* p) { return vreinterpretq_s32_u32(vld1q_u32(p)); }
    static void istore(uint32_t* p, I v) { vst1q_u32(p, vreinterpretq_u32_s32(v)); }
    static I add(I a, I b) { return vaddq_s32(a, b); }
    static I bor(I a, I b) { return vorrq_s32(a, b); }
    static I mullo(I a, I b) { return vmulq_s32(a, b); }
    static M eq(I a, I b) { return vceqq_s32(a, b); }
    static M gt(I a, I b) { return vcgtq_s32(a, b); } // signed, as _mm_cmpgt_epi32
    static I select(M m, I a, I b) { return vbslq_s32(m, a, b); }
    // Lane l takes lane l - 1 (lane 0 the last one).
    static I rotate_up(I a) { return vextq_s32(a, a, 3); }

    static M mand(M a, M b) { return vandq_u32(a, b); }
    static M mandnot(M a, M b) { return vbicq_u32(b, a); } // ~a & b
    static unsigned bits(M m) {
        static constexpr int32_t shift[4] = {0, 1, 2, 3};
        return vaddvq_u32(vshlq_u32(vshrq_n_u32(m, 31), vld1q_s32(shift)));
    }
    static M from_bits(unsigned b) {
        static constexpr uint32_t k[4] = {1, 2, 4, 8};
        const uint32x4_t bit = vld1q_u32(k);
        return vceqq_u32(vandq_u32(vdupq_n_u32(b), bit), bit);
    }

  private:
    // 1.0 where m, +0.0 elsewhere (the SSE4.1 path's and with 1.0).
    static D and_one(DM m) {
        return vreinterpretq_f64_u64(vandq_u64(m, vreinterpretq_u64_f64(vdupq_n_f64(1.0))));
    }
};
#else
#error "define one of SSAO_RASTER_SSE41, SSAO_RASTER_AVX2, SSAO_RASTER_AVX512, SSAO_RASTER_NEON"
#endif

} // namespace
} // namespace ssao::raster_detail
