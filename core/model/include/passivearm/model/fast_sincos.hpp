// sin and cos of one angle, inline, for the recursive control step: reduction by π/2 in two
// parts (Cody and Waite) to r in [−π/4, π/4], then minimax polynomials in r² — the published
// coefficients of the fdlibm kernels (Sun Microsystems, 1993). Within 2 ulp of the exact values
// for |x| < 1e5 (tests/core/model/fast_sincos_test.cpp; libm's sincos is within 1), at about
// half the cost of the library call, and open to the compiler to overlap across joints.
// Larger or non-finite x go to the C library.
#pragma once

#include <cmath>

#include "passivearm/model/planar_spatial.hpp"

namespace passivearm {

inline void FastSinCos(double x, double* s, double* c) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  // π/2 = kPiOver2High + kPiOver2Low, the high part with 33 significant bits: k times it is
  // exact for |k| < 2^20, and x − k kPiOver2High is exact (Sterbenz).
  constexpr double kPiOver2High = 1.57079632673412561417e+00;
  constexpr double kPiOver2Low = 6.07710050650619224932e-11;
  constexpr double kRound = 6755399441055744.0;  // 1.5 · 2^52: adding it rounds to an integer
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  if (!(std::abs(x) < 1.0e5)) {
    planar::SinCos(x, s, c);
    return;
  }
  const double k = (x * kTwoOverPi + kRound) - kRound;  // the nearest quadrant
  const double r = (x - k * kPiOver2High) - k * kPiOver2Low;
  // The polynomials in pairs of terms (Estrin): three levels of dependent multiply-adds rather
  // than Horner's six. The angle's sine and cosine lie on the chain from one integrator stage's
  // acceleration to the next, so their latency, more than their count, is the plant's time.
  const double z = r * r, z2 = z * z, z4 = z2 * z2;
  const double sin_poly = ((S1 + z * S2) + z2 * (S3 + z * S4)) + z4 * (S5 + z * S6);
  const double cos_poly = ((C1 + z * C2) + z2 * (C3 + z * C4)) + z4 * (C5 + z * C6);
  const double sin_r = r + r * z * sin_poly;
  // 1 − z/2 with its rounding error added back: the largest term, rounded once.
  const double half = 0.5 * z, w = 1.0 - half;
  const double cos_r = w + (((1.0 - w) - half) + z2 * cos_poly);
  switch (static_cast<long>(k) & 3) {
    case 0:
      *s = sin_r;
      *c = cos_r;
      break;
    case 1:
      *s = cos_r;
      *c = -sin_r;
      break;
    case 2:
      *s = -sin_r;
      *c = -cos_r;
      break;
    default:
      *s = -cos_r;
      *c = sin_r;
      break;
  }
}

}  // namespace passivearm
