// Deterministic sampling for the ray-traced reference: integer hashes, Owen-scrambled Sobol points
// and a trig-free cosine-weighted hemisphere. Integer and fixed-order double arithmetic only, so a
// pixel's ray directions are the same bits on every platform and thread count.
#pragma once

#include <cmath>
#include <cstdint>

#include "ssao/core/random.h"

namespace ssao::reference::detail {

using ssao::mix64; // the project's integer hash (ssao/core/random.h)

// The scramble seed of one pixel and one dimension: independent for every (x, y, scramble, dim).
inline uint32_t pixel_seed(int x, int y, uint32_t scramble, uint32_t dim) {
    const uint64_t key = (uint64_t(uint32_t(y)) << 32) | uint32_t(x);
    const uint64_t h = mix64(mix64(key ^ (uint64_t(scramble) * 0x9e3779b97f4a7c15ull)) + dim);
    return uint32_t(h >> 32);
}

inline uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

// Owen (nested uniform) scramble of a 32-bit fixed-point coordinate by a hash: Laine-Karras
// permutation on the reversed bits (Burley 2020, "Practical Hash-based Owen Scrambling", eq. 4).
// Each output bit depends only on the bits above it, which is exactly Owen's tree of flips.
inline uint32_t owen_scramble(uint32_t v, uint32_t seed) {
    uint32_t x = reverse_bits(v);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverse_bits(x);
}

// The first two Sobol dimensions as 32-bit fractions: van der Corput (bit reversal) and the
// generator matrix of x+1, whose columns are v_k = v_{k-1} ^ (v_{k-1} >> 1). Together they are a
// (0, 2)-sequence: every 2^m consecutive points from 0 are stratified in all elementary intervals.
inline uint32_t sobol_dim0(uint32_t i) {
    return reverse_bits(i);
}
inline uint32_t sobol_dim1(uint32_t i) {
    uint32_t v = 0x80000000u, x = 0;
    for (; i != 0; i >>= 1, v ^= v >> 1)
        if (i & 1u) x ^= v;
    return x;
}

// [0, 1) from 32 bits, exact in double; the half-ulp offset keeps the point off the cell corner.
inline double to_unit(uint32_t x) {
    return (double(x) + 0.5) * 0x1.0p-32;
}

// sin and cos of |a| <= pi/4 by their Taylor series to x^17 / x^18, Horner order fixed: the
// truncation error is below 1e-17 there, and no libm call can change a bit between platforms.
inline void sincos_quarter(double a, double& s, double& c) {
    const double x2 = a * a;
    double ps = 1.0 / 355687428096000.0; // 1/17!
    ps = ps * x2 - 1.0 / 1307674368000.0;
    ps = ps * x2 + 1.0 / 6227020800.0;
    ps = ps * x2 - 1.0 / 39916800.0;
    ps = ps * x2 + 1.0 / 362880.0;
    ps = ps * x2 - 1.0 / 5040.0;
    ps = ps * x2 + 1.0 / 120.0;
    ps = ps * x2 - 1.0 / 6.0;
    ps = ps * x2 + 1.0;
    s = a * ps;
    double pc = 1.0 / 6402373705728000.0; // 1/18!
    pc = pc * x2 - 1.0 / 20922789888000.0;
    pc = pc * x2 + 1.0 / 87178291200.0;
    pc = pc * x2 - 1.0 / 479001600.0;
    pc = pc * x2 + 1.0 / 3628800.0;
    pc = pc * x2 - 1.0 / 40320.0;
    pc = pc * x2 + 1.0 / 720.0;
    pc = pc * x2 - 1.0 / 24.0;
    pc = pc * x2 + 0.5;
    c = 1.0 - x2 * pc;
}

// Shirley-Chiu concentric map of the unit square onto the unit disk (1997): area-preserving and
// low-distortion, so the square's stratification survives. Its angle (pi/4)(b/a) never leaves
// [-pi/4, pi/4], and the other wedge uses cos(pi/2 - t) = sin t, so sincos_quarter suffices.
inline void concentric_disk(double u, double v, double& dx, double& dy) {
    constexpr double kQuarterPi = 0.78539816339744830962;
    const double a = 2.0 * u - 1.0, b = 2.0 * v - 1.0;
    if (a == 0.0 && b == 0.0) {
        dx = dy = 0.0;
        return;
    }
    double s, c;
    if (std::fabs(a) > std::fabs(b)) {
        sincos_quarter(kQuarterPi * (b / a), s, c);
        dx = a * c;
        dy = a * s;
    } else {
        sincos_quarter(kQuarterPi * (a / b), s, c);
        dx = b * s;
        dy = b * c;
    }
}

// Malley's method: a uniform point of the disk lifted to the hemisphere has density cos(theta)/pi,
// so the AO estimator needs no cosine weight (Pharr, Jakob, Humphreys, PBR 4th ed., 13.6.3).
inline void cosine_hemisphere(double u, double v, double& lx, double& ly, double& lz) {
    concentric_disk(u, v, lx, ly);
    const double r2 = lx * lx + ly * ly;
    lz = r2 < 1.0 ? std::sqrt(1.0 - r2) : 0.0;
}

// Orthonormal basis around unit n without a branch on near-parallel axes (Duff et al. 2017,
// "Building an Orthonormal Basis, Revisited", listing 3).
inline void orthonormal_basis(const double n[3], double t[3], double b[3]) {
    const double sign = std::copysign(1.0, n[2]);
    const double a = -1.0 / (sign + n[2]);
    const double bb = n[0] * n[1] * a;
    t[0] = 1.0 + sign * n[0] * n[0] * a;
    t[1] = sign * bb;
    t[2] = -sign * n[0];
    b[0] = bb;
    b[1] = sign + n[1] * n[1] * a;
    b[2] = -n[1];
}

} // namespace ssao::reference::detail
