// A thin SIMD wrapper (in the spirit of Intel's Masked Occlusion Culling): the SSAO kernel is
// written once against these lane types and compiled once per ISA. Only IEEE-exact operations are
// exposed: no reciprocal or rsqrt approximations, no FMA. Every ISA's Lanes has the same operations
// with the same results lane by lane (SSE4.1's are the reference for the edge cases: NaN, out-of-
// range conversions), so the kernels may use any of them the same way on x86-64 and aarch64.
#pragma once

#if defined(SSAO_ISA_NEON)
#include <arm_neon.h>
#else
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstdint>

namespace ssao::detail {
namespace {

#if defined(SSAO_ISA_SSE41)
struct Lanes {
    static constexpr int kWidth = 4;
    using F = __m128;
    using I = __m128i;
    using M = __m128; // all-ones lanes
    static F set1(float v) { return _mm_set1_ps(v); }
    static F zero() { return _mm_setzero_ps(); }
    static F load(const float* p) { return _mm_loadu_ps(p); }
    static void store(float* p, F v) { _mm_storeu_ps(p, v); }
    static F iota() { return _mm_setr_ps(0, 1, 2, 3); }
    static F add(F a, F b) { return _mm_add_ps(a, b); }
    static F sub(F a, F b) { return _mm_sub_ps(a, b); }
    static F mul(F a, F b) { return _mm_mul_ps(a, b); }
    static F div(F a, F b) { return _mm_div_ps(a, b); }
    static F sqrt(F a) { return _mm_sqrt_ps(a); }
    static F floor(F a) { return _mm_floor_ps(a); }
    static F neg(F a) { return _mm_xor_ps(a, _mm_set1_ps(-0.0f)); }
    static F abs(F a) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a); }
    static M lt(F a, F b) { return _mm_cmplt_ps(a, b); }
    static M le(F a, F b) { return _mm_cmple_ps(a, b); }
    static M gt(F a, F b) { return _mm_cmpgt_ps(a, b); }
    static M ge(F a, F b) { return _mm_cmpge_ps(a, b); }
    static M mand(M a, M b) { return _mm_and_ps(a, b); }
    static M mnot(M a) { return _mm_xor_ps(a, _mm_castsi128_ps(_mm_set1_epi32(-1))); }
    static M mor(M a, M b) { return _mm_or_ps(a, b); }
    static bool any(M m) { return _mm_movemask_ps(m) != 0; }
    static F select(M m, F a, F b) { return _mm_blendv_ps(b, a, m); }
    static I to_int(F a) { return _mm_cvttps_epi32(a); }
    static I bits(F a) { return _mm_castps_si128(a); } // reinterpreted, both ways
    static F from_bits(I a) { return _mm_castsi128_ps(a); }
    static I imul_add(I a, int s, I b) {
        return _mm_add_epi32(_mm_mullo_epi32(a, _mm_set1_epi32(s)), b);
    }
    static I iload(const int* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
    // 32-bit integer lanes for the per-pixel hash (wrapping multiply, logical shift).
    static I iset1(uint32_t v) { return _mm_set1_epi32(int(v)); }
    static I iota_i() { return _mm_setr_epi32(0, 1, 2, 3); }
    static I iadd(I a, I b) { return _mm_add_epi32(a, b); }
    static I ixor(I a, I b) { return _mm_xor_si128(a, b); }
    static I iand(I a, I b) { return _mm_and_si128(a, b); }
    static I imul(I a, I b) { return _mm_mullo_epi32(a, b); }
    template <int n> static I isrl(I a) { return _mm_srli_epi32(a, n); }
    static F from_int(I a) { return _mm_cvtepi32_ps(a); } // exact below 2^24
    // No gather instruction before AVX2: four scalar loads, then the fallback blended in. Every
    // lane loads, masked or not, so masked-off lanes must hold an in-bounds index (the kernel sets
    // them to 0); a branch per lane would mispredict on the random masks of screen-edge samples.
    static F gather(const float* base, I idx, M m, F fallback) {
        const F v = _mm_setr_ps(base[_mm_cvtsi128_si32(idx)], base[_mm_extract_epi32(idx, 1)],
                                base[_mm_extract_epi32(idx, 2)], base[_mm_extract_epi32(idx, 3)]);
        return _mm_blendv_ps(fallback, v, m);
    }
    // The first three floats of the 16-byte texels at `texels + 4 idx`, one 128-bit load per lane
    // and a transpose: a third of the loads three separate planes would need. Every lane loads.
    static void gather_texel3(const float* texels, I idx, F& a, F& b, F& c) {
        F t0 = _mm_load_ps(texels + 4 * size_t(uint32_t(_mm_cvtsi128_si32(idx))));
        F t1 = _mm_load_ps(texels + 4 * size_t(uint32_t(_mm_extract_epi32(idx, 1))));
        F t2 = _mm_load_ps(texels + 4 * size_t(uint32_t(_mm_extract_epi32(idx, 2))));
        F t3 = _mm_load_ps(texels + 4 * size_t(uint32_t(_mm_extract_epi32(idx, 3))));
        _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
        a = t0, b = t1, c = t2;
    }
};
#elif defined(SSAO_ISA_AVX2)
struct Lanes {
    static constexpr int kWidth = 8;
    using F = __m256;
    using I = __m256i;
    using M = __m256;
    static F set1(float v) { return _mm256_set1_ps(v); }
    static F zero() { return _mm256_setzero_ps(); }
    static F load(const float* p) { return _mm256_loadu_ps(p); }
    static void store(float* p, F v) { _mm256_storeu_ps(p, v); }
    static F iota() { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
    static F add(F a, F b) { return _mm256_add_ps(a, b); }
    static F sub(F a, F b) { return _mm256_sub_ps(a, b); }
    static F mul(F a, F b) { return _mm256_mul_ps(a, b); }
    static F div(F a, F b) { return _mm256_div_ps(a, b); }
    static F sqrt(F a) { return _mm256_sqrt_ps(a); }
    static F floor(F a) { return _mm256_floor_ps(a); }
    static F neg(F a) { return _mm256_xor_ps(a, _mm256_set1_ps(-0.0f)); }
    static F abs(F a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
    static M lt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
    static M le(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
    static M gt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
    static M ge(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
    static M mand(M a, M b) { return _mm256_and_ps(a, b); }
    static M mnot(M a) { return _mm256_xor_ps(a, _mm256_castsi256_ps(_mm256_set1_epi32(-1))); }
    static M mor(M a, M b) { return _mm256_or_ps(a, b); }
    static bool any(M m) { return _mm256_movemask_ps(m) != 0; }
    static F select(M m, F a, F b) { return _mm256_blendv_ps(b, a, m); }
    static I to_int(F a) { return _mm256_cvttps_epi32(a); }
    static I bits(F a) { return _mm256_castps_si256(a); }
    static F from_bits(I a) { return _mm256_castsi256_ps(a); }
    static I imul_add(I a, int s, I b) {
        return _mm256_add_epi32(_mm256_mullo_epi32(a, _mm256_set1_epi32(s)), b);
    }
    static I iload(const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static I iset1(uint32_t v) { return _mm256_set1_epi32(int(v)); }
    static I iota_i() { return _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7); }
    static I iadd(I a, I b) { return _mm256_add_epi32(a, b); }
    static I ixor(I a, I b) { return _mm256_xor_si256(a, b); }
    static I iand(I a, I b) { return _mm256_and_si256(a, b); }
    static I imul(I a, I b) { return _mm256_mullo_epi32(a, b); }
    template <int n> static I isrl(I a) { return _mm256_srli_epi32(a, n); }
    static F from_int(I a) { return _mm256_cvtepi32_ps(a); }
    // Eight scalar loads, then the fallback blended in, as the SSE4.1 twin (same contract: every
    // lane loads). vgatherdps is microcoded on AMD's Zen cores: the separate loads took 0.90-0.99x
    // its time in the seed kernel (bench/seed_floor_bench, AMD EPYC VM, quiet).
    static F gather(const float* base, I idx, M m, F fallback) {
        alignas(32) uint32_t i[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(i), idx);
        const F v = _mm256_setr_ps(base[i[0]], base[i[1]], base[i[2]], base[i[3]], base[i[4]],
                                   base[i[5]], base[i[6]], base[i[7]]);
        return _mm256_blendv_ps(fallback, v, m);
    }
    // As the SSE4.1 twin: eight 128-bit loads (lane i and i + 4 share a register), then a 4x4
    // transpose in each half. Cheaper than three gathers on AMD's gather microcode.
    static void gather_texel3(const float* texels, I idx, F& a, F& b, F& c) {
        alignas(32) uint32_t i[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(i), idx);
        const auto texel = [&](int lane) { return _mm_load_ps(texels + 4 * size_t(i[lane])); };
        const F r0 = _mm256_set_m128(texel(4), texel(0)), r1 = _mm256_set_m128(texel(5), texel(1));
        const F r2 = _mm256_set_m128(texel(6), texel(2)), r3 = _mm256_set_m128(texel(7), texel(3));
        const F lo01 = _mm256_unpacklo_ps(r0, r1), lo23 = _mm256_unpacklo_ps(r2, r3);
        const F hi01 = _mm256_unpackhi_ps(r0, r1), hi23 = _mm256_unpackhi_ps(r2, r3);
        a = _mm256_shuffle_ps(lo01, lo23, _MM_SHUFFLE(1, 0, 1, 0));
        b = _mm256_shuffle_ps(lo01, lo23, _MM_SHUFFLE(3, 2, 3, 2));
        c = _mm256_shuffle_ps(hi01, hi23, _MM_SHUFFLE(1, 0, 1, 0));
    }
};
#elif defined(SSAO_ISA_AVX512)
struct Lanes {
    static constexpr int kWidth = 16;
    using F = __m512;
    using I = __m512i;
    using M = __mmask16;
    static F set1(float v) { return _mm512_set1_ps(v); }
    static F zero() { return _mm512_setzero_ps(); }
    static F load(const float* p) { return _mm512_loadu_ps(p); }
    static void store(float* p, F v) { _mm512_storeu_ps(p, v); }
    static F iota() { return _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }
    static F add(F a, F b) { return _mm512_add_ps(a, b); }
    static F sub(F a, F b) { return _mm512_sub_ps(a, b); }
    static F mul(F a, F b) { return _mm512_mul_ps(a, b); }
    static F div(F a, F b) { return _mm512_div_ps(a, b); }
    static F sqrt(F a) { return _mm512_sqrt_ps(a); }
    static F floor(F a) {
        return _mm512_maskz_roundscale_ps(M(0xffff), a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    }
    static F neg(F a) {
        return _mm512_castsi512_ps(
            _mm512_xor_si512(_mm512_castps_si512(a), _mm512_set1_epi32(int(0x80000000u))));
    }
    static F abs(F a) {
        return _mm512_castsi512_ps(
            _mm512_and_si512(_mm512_castps_si512(a), _mm512_set1_epi32(0x7fffffff)));
    }
    static M lt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
    static M le(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
    static M gt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
    static M ge(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
    static M mand(M a, M b) { return M(a & b); }
    static M mnot(M a) { return M(~a); }
    static M mor(M a, M b) { return M(a | b); }
    static bool any(M m) { return m != 0; }
    static F select(M m, F a, F b) { return _mm512_mask_blend_ps(m, b, a); }
    // maskz forms here and below: GCC 12's unmasked intrinsics start from a self-initialised
    // "undefined" register, which -Wuninitialized reports once inlined.
    static I to_int(F a) { return _mm512_maskz_cvttps_epi32(M(0xffff), a); }
    static I bits(F a) { return _mm512_castps_si512(a); }
    static F from_bits(I a) { return _mm512_castsi512_ps(a); }
    static I imul_add(I a, int s, I b) {
        return _mm512_add_epi32(_mm512_mullo_epi32(a, _mm512_set1_epi32(s)), b);
    }
    static I iload(const int* p) { return _mm512_loadu_si512(p); }
    static I iset1(uint32_t v) { return _mm512_set1_epi32(int(v)); }
    static I iota_i() {
        return _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    }
    static I iadd(I a, I b) { return _mm512_add_epi32(a, b); }
    static I ixor(I a, I b) { return _mm512_xor_si512(a, b); }
    static I iand(I a, I b) { return _mm512_and_si512(a, b); }
    static I imul(I a, I b) { return _mm512_mullo_epi32(a, b); }
    template <int n> static I isrl(I a) { return _mm512_srli_epi32(a, n); }
    static F from_int(I a) { return _mm512_cvtepi32_ps(a); }
    static F gather(const float* base, I idx, M m, F fallback) {
        return _mm512_mask_i32gather_ps(fallback, m, idx, base, 4);
    }
    // Sixteen 128-bit loads (lanes i, i + 4, i + 8, i + 12 share a register), then a 4x4
    // transpose in each 128-bit block, as the AVX2 twin: on AMD's Zen cores three 16-lane gathers
    // cost more than the loads and the shuffles.
    static void gather_texel3(const float* texels, I idx, F& a, F& b, F& c) {
        alignas(64) uint32_t i[16];
        _mm512_store_si512(i, idx);
        // The indices are read back from memory (the load ports are idle here): without this the
        // compiler extracts them lane by lane with shuffles, which compete with the transpose.
        __asm__("" : "+m"(i));
        const auto row = [&](int k) {
            const auto texel = [&](int lane) { return _mm_load_ps(texels + 4 * size_t(i[lane])); };
            F r = _mm512_castps128_ps512(texel(k));
            r = _mm512_insertf32x4(r, texel(k + 4), 1);
            r = _mm512_insertf32x4(r, texel(k + 8), 2);
            return _mm512_insertf32x4(r, texel(k + 12), 3);
        };
        const F r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
        const F lo01 = _mm512_unpacklo_ps(r0, r1), lo23 = _mm512_unpacklo_ps(r2, r3);
        const F hi01 = _mm512_unpackhi_ps(r0, r1), hi23 = _mm512_unpackhi_ps(r2, r3);
        a = _mm512_shuffle_ps(lo01, lo23, _MM_SHUFFLE(1, 0, 1, 0));
        b = _mm512_shuffle_ps(lo01, lo23, _MM_SHUFFLE(3, 2, 3, 2));
        c = _mm512_shuffle_ps(hi01, hi23, _MM_SHUFFLE(1, 0, 1, 0));
    }
};
#elif defined(SSAO_ISA_NEON)
// AArch64 Advanced SIMD, 4 lanes: the SSE4.1 Lanes operation for operation. Where the instructions
// differ, these mirror SSE's results: float -> int truncates with out-of-range and NaN lanes giving
// INT32_MIN (vcvtq_s32_f32 alone saturates), masks are all-ones lanes tested whole (movemask reads
// sign bits; a mask here is always a compare result or a combination of them), and no fused
// multiply-add (vmlaq_f32/vfmaq_f32) is ever used: every product is rounded before its sum.
struct Lanes {
    static constexpr int kWidth = 4;
    using F = float32x4_t;
    using I = int32x4_t;
    using M = uint32x4_t; // all-ones lanes
    static F set1(float v) { return vdupq_n_f32(v); }
    static F zero() { return vdupq_n_f32(0.0f); }
    static F load(const float* p) { return vld1q_f32(p); }
    static void store(float* p, F v) { vst1q_f32(p, v); }
    static F iota() {
        static constexpr float k[4] = {0, 1, 2, 3};
        return vld1q_f32(k);
    }
    static F add(F a, F b) { return vaddq_f32(a, b); }
    static F sub(F a, F b) { return vsubq_f32(a, b); }
    static F mul(F a, F b) { return vmulq_f32(a, b); }
    static F div(F a, F b) { return vdivq_f32(a, b); } // IEEE division, not vrecpeq
    static F sqrt(F a) { return vsqrtq_f32(a); }       // IEEE square root, not vrsqrteq
    static F floor(F a) { return vrndmq_f32(a); }      // round toward -inf, as _mm_floor_ps
    static F neg(F a) { return vnegq_f32(a); }         // flips the sign bit only, as the xor
    static F abs(F a) { return vabsq_f32(a); }         // clears the sign bit only, as the andnot
    // Ordered compares: false where either lane is NaN, as _mm_cmplt_ps and friends.
    static M lt(F a, F b) { return vcltq_f32(a, b); }
    static M le(F a, F b) { return vcleq_f32(a, b); }
    static M gt(F a, F b) { return vcgtq_f32(a, b); }
    static M ge(F a, F b) { return vcgeq_f32(a, b); }
    static M mand(M a, M b) { return vandq_u32(a, b); }
    static M mnot(M a) { return vmvnq_u32(a); }
    static M mor(M a, M b) { return vorrq_u32(a, b); }
    static bool any(M m) { return vmaxvq_u32(m) != 0; }
    static F select(M m, F a, F b) { return vbslq_f32(m, a, b); }
    // Truncation toward zero as _mm_cvttps_epi32, including its INT32_MIN for NaN and for
    // |a| >= 2^31 (where -2^31 itself converts to INT32_MIN either way).
    static I bits(F a) { return vreinterpretq_s32_f32(a); }
    static F from_bits(I a) { return vreinterpretq_f32_s32(a); }
    static I to_int(F a) {
        const M in_range = vcaltq_f32(a, vdupq_n_f32(2147483648.0f)); // |a| < 2^31, false for NaN
        return vbslq_s32(in_range, vcvtq_s32_f32(a), vdupq_n_s32(INT32_MIN));
    }
    static I imul_add(I a, int s, I b) { return vaddq_s32(vmulq_n_s32(a, s), b); }
    static I iload(const int* p) { return vld1q_s32(p); }
    // 32-bit integer lanes for the per-pixel hash (wrapping multiply, logical shift).
    static I iset1(uint32_t v) { return vreinterpretq_s32_u32(vdupq_n_u32(v)); }
    static I iota_i() {
        static constexpr int32_t k[4] = {0, 1, 2, 3};
        return vld1q_s32(k);
    }
    static I iadd(I a, I b) { return vaddq_s32(a, b); }
    static I ixor(I a, I b) { return veorq_s32(a, b); }
    static I iand(I a, I b) { return vandq_s32(a, b); }
    static I imul(I a, I b) { return vmulq_s32(a, b); } // the low 32 bits, as _mm_mullo_epi32
    template <int n> static I isrl(I a) {
        return vreinterpretq_s32_u32(vshrq_n_u32(vreinterpretq_u32_s32(a), n));
    }
    static F from_int(I a) { return vcvtq_f32_s32(a); } // exact below 2^24
    // No gather instruction: four scalar loads, then the fallback blended in, as the SSE4.1 path
    // does. Every lane loads, masked or not, so masked-off lanes must hold an in-bounds index.
    static F gather(const float* base, I idx, M m, F fallback) {
        F v = vdupq_n_f32(base[vgetq_lane_s32(idx, 0)]);
        v = vsetq_lane_f32(base[vgetq_lane_s32(idx, 1)], v, 1);
        v = vsetq_lane_f32(base[vgetq_lane_s32(idx, 2)], v, 2);
        v = vsetq_lane_f32(base[vgetq_lane_s32(idx, 3)], v, 3);
        return vbslq_f32(m, v, fallback);
    }
    // The first three floats of the 16-byte texels at `texels + 4 idx`: four loads and the 4x4
    // transpose of the SSE4.1 twin (vtrnq pairs, then the halves recombined).
    static void gather_texel3(const float* texels, I idx, F& a, F& b, F& c) {
        const F t0 = vld1q_f32(texels + 4 * size_t(uint32_t(vgetq_lane_s32(idx, 0))));
        const F t1 = vld1q_f32(texels + 4 * size_t(uint32_t(vgetq_lane_s32(idx, 1))));
        const F t2 = vld1q_f32(texels + 4 * size_t(uint32_t(vgetq_lane_s32(idx, 2))));
        const F t3 = vld1q_f32(texels + 4 * size_t(uint32_t(vgetq_lane_s32(idx, 3))));
        const float32x4x2_t p01 = vtrnq_f32(t0, t1), p23 = vtrnq_f32(t2, t3);
        a = vcombine_f32(vget_low_f32(p01.val[0]), vget_low_f32(p23.val[0]));
        b = vcombine_f32(vget_low_f32(p01.val[1]), vget_low_f32(p23.val[1]));
        c = vcombine_f32(vget_high_f32(p01.val[0]), vget_high_f32(p23.val[0]));
    }
};
#else
#error "define one of SSAO_ISA_SSE41, SSAO_ISA_AVX2, SSAO_ISA_AVX512, SSAO_ISA_NEON"
#endif

} // namespace
} // namespace ssao::detail
