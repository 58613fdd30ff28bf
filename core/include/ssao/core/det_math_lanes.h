// The single-precision functions of det_math.h written once over a lane type L, so that the scalar
// reference (L = ScalarLane) and each SIMD twin (L = its Lanes) evaluate the same IEEE operations
// in the same order. L provides F, M and the static functions set1, add, sub, mul, div, sqrt, abs,
// floor, lt, ge, mand, select (select(m, a, b) = m ? a : b), as ssao/src/simd.h does.
#pragma once

namespace ssao::det {

// One float as a lane type: what the scalar reference instantiates.
struct ScalarLane {
    using F = float;
    using M = bool;
    static F set1(float v) { return v; }
    static F add(F a, F b) { return a + b; }
    static F sub(F a, F b) { return a - b; }
    static F mul(F a, F b) { return a * b; }
    static F div(F a, F b) { return a / b; }
    static F sqrt(F a) { return __builtin_sqrtf(a); }
    static F abs(F a) { return __builtin_fabsf(a); }
    static F floor(F a) { return __builtin_floorf(a); }
    static M lt(F a, F b) { return a < b; }
    static M ge(F a, F b) { return a >= b; }
    static M mand(M a, M b) { return a && b; }
    static F select(M m, F a, F b) { return m ? a : b; }
};

constexpr float kPi = 3.14159265358979323846f;
constexpr float kPiLo = -8.742278e-8f; // pi - kPi
constexpr float kHalfPi = 1.57079632679489661923f;

// acos(x) for x in [-1, 1] (clamped): Abramowitz & Stegun 4.4.46, acos(a) = sqrt(1 - a) P7(a) for
// 0 <= a <= 1 (|error| <= 2e-8 before rounding), and acos(-a) = pi - acos(a).
template <class L> typename L::F acos(typename L::F x) {
    using F = typename L::F;
    const F one = L::set1(1.0f);
    const F a = L::select(L::lt(one, L::abs(x)), one, L::abs(x));
    F p = L::set1(-0.0012624911f);
    p = L::add(L::mul(p, a), L::set1(0.0066700901f));
    p = L::add(L::mul(p, a), L::set1(-0.0170881256f));
    p = L::add(L::mul(p, a), L::set1(0.0308918810f));
    p = L::add(L::mul(p, a), L::set1(-0.0501743046f));
    p = L::add(L::mul(p, a), L::set1(0.0889789874f));
    p = L::add(L::mul(p, a), L::set1(-0.2145988016f));
    p = L::add(L::mul(p, a), L::set1(1.5707963050f));
    const F r = L::mul(L::sqrt(L::sub(one, a)), p);
    // pi - r with pi in two parts (float(pi) is 8.7e-8 above pi), which halves the error near -1.
    const F reflected = L::add(L::sub(L::set1(kPi), r), L::set1(kPiLo));
    return L::select(L::lt(x, L::set1(0.0f)), reflected, r);
}

// atan(t) for t in [0, 1]: Abramowitz & Stegun 4.4.49, atan(t) = t P8(t^2) (|error| <= 2e-8
// before rounding).
template <class L> typename L::F atan_unit(typename L::F t) {
    using F = typename L::F;
    const F t2 = L::mul(t, t);
    F p = L::set1(0.0028662257f);
    p = L::add(L::mul(p, t2), L::set1(-0.0161657367f));
    p = L::add(L::mul(p, t2), L::set1(0.0429096138f));
    p = L::add(L::mul(p, t2), L::set1(-0.0752896400f));
    p = L::add(L::mul(p, t2), L::set1(0.1065626393f));
    p = L::add(L::mul(p, t2), L::set1(-0.1420889944f));
    p = L::add(L::mul(p, t2), L::set1(0.1999355085f));
    p = L::add(L::mul(p, t2), L::set1(-0.3333314528f));
    p = L::add(L::mul(p, t2), L::set1(1.0f));
    return L::mul(t, p);
}

// atan2(y, x) in [-pi, pi] by octant: t = min / max of |x|, |y| (0 when both are 0), then
// pi/2 - atan(t) above the diagonal, pi - that for x < 0, and the sign of y.
template <class L> typename L::F atan2(typename L::F y, typename L::F x) {
    using F = typename L::F;
    const F zero = L::set1(0.0f);
    const F ax = L::abs(x), ay = L::abs(y);
    const auto steep = L::lt(ax, ay);
    const F hi = L::select(steep, ay, ax), lo = L::select(steep, ax, ay);
    const F t = L::select(L::lt(zero, hi), L::div(lo, hi), zero);
    F a = atan_unit<L>(t);
    a = L::select(steep, L::sub(L::set1(kHalfPi), a), a);
    a = L::select(L::lt(x, zero), L::sub(L::set1(kPi), a), a);
    return L::select(L::lt(y, zero), L::sub(zero, a), a);
}

// sin and cos of |x| <= 64 pi: x = r + k pi/2 with |r| <= pi/4 (two-part Cody-Waite: the first
// part has 8 significant bits, so k times it is exact for |k| < 2^16), then Taylor series to r^11
// and r^12 (truncation below 3e-11 there), each quadrant from the pair (sin r, cos r).
template <class L> void sincos(typename L::F x, typename L::F& sin_x, typename L::F& cos_x) {
    using F = typename L::F;
    const F half = L::set1(0.5f), zero = L::set1(0.0f);
    const F k = L::floor(L::add(L::mul(x, L::set1(0.636619772f)), half));
    const F r =
        L::sub(L::sub(x, L::mul(k, L::set1(1.5703125f))), L::mul(k, L::set1(4.83826794897e-4f)));
    const F r2 = L::mul(r, r);
    F s = L::set1(-2.5052108e-8f);
    s = L::add(L::mul(s, r2), L::set1(2.7557319e-6f));
    s = L::add(L::mul(s, r2), L::set1(-1.9841270e-4f));
    s = L::add(L::mul(s, r2), L::set1(8.3333333e-3f));
    s = L::add(L::mul(s, r2), L::set1(-1.6666667e-1f));
    s = L::add(L::mul(L::mul(s, r2), r), r);
    F c = L::set1(2.0876757e-9f);
    c = L::add(L::mul(c, r2), L::set1(-2.7557319e-7f));
    c = L::add(L::mul(c, r2), L::set1(2.4801587e-5f));
    c = L::add(L::mul(c, r2), L::set1(-1.3888889e-3f));
    c = L::add(L::mul(c, r2), L::set1(4.1666667e-2f));
    c = L::add(L::mul(c, r2), L::set1(-0.5f));
    c = L::add(L::mul(c, r2), L::set1(1.0f));
    // Quadrant q = k mod 4 in exact float arithmetic (k is an integer below 2^7 in magnitude).
    const F q = L::sub(k, L::mul(L::set1(4.0f), L::floor(L::mul(k, L::set1(0.25f)))));
    const auto odd = L::ge(L::sub(q, L::mul(L::set1(2.0f), L::floor(L::mul(q, half)))), half);
    const F sr = L::select(odd, c, s), cr = L::select(odd, s, c);
    const auto sin_neg = L::ge(q, L::set1(1.5f));
    const auto cos_neg = L::mand(L::ge(q, half), L::lt(q, L::set1(2.5f)));
    sin_x = L::select(sin_neg, L::sub(zero, sr), sr);
    cos_x = L::select(cos_neg, L::sub(zero, cr), cr);
}

} // namespace ssao::det
