// sin, cos and tan from + - * / only, in a fixed order, so that every platform gets the same bits
// (libm's last bit is the platform's).
#include <cmath>
#include <limits>

#include "ssao/core/det_math.h"
#include "ssao/core/det_math_lanes.h"

namespace ssao {

namespace {

// pi/2 in three parts (fdlibm's split): the first two have 33 significant bits, so k * part is
// exact for |k| < 2^20, and the sum is pi/2 to about 1e-37.
constexpr double kPio2_1 = 0x1.921fb544p+0;
constexpr double kPio2_2 = 0x1.0b4611a6p-34;
constexpr double kPio2_3 = 0x1.3198a2e037073p-69;
constexpr double kTwoOverPi = 0.6366197723675814;
constexpr double kTwoPi_hi = 6.283185307179586;
constexpr double kTwoPi_lo = 2.4492935982947064e-16;

// Arguments beyond this are first brought down by multiples of 2*pi (losing accuracy, which such
// arguments do not have anyway, but staying deterministic and finite).
constexpr double kMediumRange = 1.0e6;

// Nearest integer, halves away from zero, for |t| < 2^52.
double round_half_away(double t) {
    return static_cast<double>(static_cast<long long>(t + (t >= 0.0 ? 0.5 : -0.5)));
}

// x = r + q * pi/2 with |r| <= pi/4 (slightly more for huge x); q in 0..3.
void reduce(double x, double& r, int& q) {
    for (int i = 0; i < 64 && std::fabs(x) > kMediumRange; ++i) {
        // Exact but for the product's rounding; each step shrinks |x| by about 2^-50.
        const double k = std::floor(x / kTwoPi_hi + 0.5);
        x = (x - k * kTwoPi_hi) - k * kTwoPi_lo;
    }
    const double k = round_half_away(x * kTwoOverPi);
    r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
    const long long kq = static_cast<long long>(k) % 4;
    q = static_cast<int>(kq < 0 ? kq + 4 : kq);
}

// 1/n! rounded to double.
constexpr double kInv3 = 0.16666666666666666, kInv5 = 0.008333333333333333,
                 kInv7 = 0.0001984126984126984, kInv9 = 2.7557319223985893e-06,
                 kInv11 = 2.505210838544172e-08, kInv13 = 1.6059043836821613e-10,
                 kInv15 = 7.647163731819816e-13, kInv17 = 2.8114572543455206e-15,
                 kInv19 = 8.22063524662433e-18, kInv21 = 1.9572941063391263e-20;
constexpr double kInv2 = 0.5, kInv4 = 0.041666666666666664, kInv6 = 0.001388888888888889,
                 kInv8 = 2.48015873015873e-05, kInv10 = 2.755731922398589e-07,
                 kInv12 = 2.08767569878681e-09, kInv14 = 1.1470745597729725e-11,
                 kInv16 = 4.779477332387385e-14, kInv18 = 1.5619206968586225e-16,
                 kInv20 = 4.110317623312165e-19, kInv22 = 8.896791392450574e-22;

// Taylor series for |r| <= pi/4, Horner in r^2. The leading term is added last so that its
// rounding dominates: the result is within about one ulp of double.
double sin_kernel(double r) {
    const double r2 = r * r;
    double p = -kInv21;
    p = p * r2 + kInv19;
    p = p * r2 - kInv17;
    p = p * r2 + kInv15;
    p = p * r2 - kInv13;
    p = p * r2 + kInv11;
    p = p * r2 - kInv9;
    p = p * r2 + kInv7;
    p = p * r2 - kInv5;
    p = p * r2 + kInv3;
    return r - r * (r2 * p);
}

double cos_kernel(double r) {
    const double r2 = r * r;
    double p = kInv22;
    p = p * r2 - kInv20;
    p = p * r2 + kInv18;
    p = p * r2 - kInv16;
    p = p * r2 + kInv14;
    p = p * r2 - kInv12;
    p = p * r2 + kInv10;
    p = p * r2 - kInv8;
    p = p * r2 + kInv6;
    p = p * r2 - kInv4;
    p = p * r2 + kInv2;
    return 1.0 - r2 * p;
}

} // namespace

double sin_deterministic(double x) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    double r;
    int q;
    reduce(x, r, q);
    switch (q) {
    case 0:
        return sin_kernel(r);
    case 1:
        return cos_kernel(r);
    case 2:
        return -sin_kernel(r);
    default:
        return -cos_kernel(r);
    }
}

double cos_deterministic(double x) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    double r;
    int q;
    reduce(x, r, q);
    switch (q) {
    case 0:
        return cos_kernel(r);
    case 1:
        return -sin_kernel(r);
    case 2:
        return -cos_kernel(r);
    default:
        return sin_kernel(r);
    }
}

float tan_deterministic(float x) {
    if (!std::isfinite(x)) return std::numeric_limits<float>::quiet_NaN();
    double r;
    int q;
    reduce(x, r, q);
    const double s = sin_kernel(r), c = cos_kernel(r);
    // tan has period pi: odd quadrants are -cot(r).
    return static_cast<float>((q & 1) ? -c / s : s / c);
}

float acos_deterministic(float x) {
    return det::acos<det::ScalarLane>(x);
}

float atan2_deterministic(float y, float x) {
    return det::atan2<det::ScalarLane>(y, x);
}

void sincos_deterministic(float x, float& sin_x, float& cos_x) {
    det::sincos<det::ScalarLane>(x, sin_x, cos_x);
}

} // namespace ssao
