// Transcendentals from + - * / sqrt only, in a fixed order, so that every platform, compiler and
// SIMD path gets the same bits (libm's last bit is the platform's). Maximum errors against a
// long-double reference are measured and pinned by tests/test_core.cpp.
#pragma once

namespace ssao {

// Double precision, for set-up code (the camera's tangent, the reference's directions).
// tan(x) for |x| < pi/2, correctly rounded to float in all tested cases: sin/cos Taylor series in
// double after a three-part Cody-Waite reduction.
float tan_deterministic(float x);
double sin_deterministic(double x); // any finite x (reduced by multiples of 2*pi in double)
double cos_deterministic(double x);

// Single precision, per pixel: the scalar instances of det_math_lanes.h, so a SIMD kernel that
// calls the lane template with its own lane type gets these exact bits in every lane.
// Measured maximum absolute errors (tests/test_core.cpp pins them): acos 4.1e-7 (x clamped to
// [-1, 1]; result in [0, pi]), atan2 3.1e-7 (result in [-pi, pi], atan2(0, 0) = 0), sin and cos
// 8.5e-8 for |x| <= 64 pi.
float acos_deterministic(float x);
float atan2_deterministic(float y, float x);
void sincos_deterministic(float x, float& sin_x, float& cos_x);

} // namespace ssao
