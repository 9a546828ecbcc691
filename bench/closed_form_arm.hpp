// The floor of the plant benchmarks: the paper's arm (Arai & Tachi 1991, Table 1: horizontal,
// uniform rods of 0.3 m, m1 = 2 kg, m2 = 1 kg, J_M = 0.24 kg m², D1 = 2.2 N m s/rad, joint 2
// passive) and its Fig. 5a loop written out by hand for this one arm: closed-form M(q), b(q, q̇)
// and tip kinematics, eq. 14 for y solved as a 2 x 2 system, the triple-pole PID at -10 rad/s
// with the integral over the current sample, and classical RK4 with 1 ms steps under a torque
// held over each 2 ms sample. No allocation, no virtual call, nothing general: what a
// researcher would write for this arm alone, so that bench_plant can print each path's ratio to
// it, measured in the same run (PairedRatio).
#pragma once

#include <cmath>

#include "paired_timing.hpp"

namespace passivearm::bench {

struct ClosedFormArm {
  static constexpr double kL = 0.3, kMass2 = 1.0, kRotor = 0.24, kViscous = 2.2;
  static constexpr double kI1 = 2.0 * kL * kL / 3.0, kI2 = kMass2 * kL * kL / 3.0;
  static constexpr double kH = kMass2 * kL * kL / 2.0;  // m2 l1 c2, c2 = l2 / 2

  // q̈ from (q, q̇) under joint torques (u, 0).
  static void Accelerations(const double* s, double u, double* qdd) {
    const double c2 = std::cos(s[1]), s2 = std::sin(s[1]);
    const double m11 = kRotor + kI1 + kI2 + kMass2 * kL * kL + 2.0 * kH * c2;
    const double m12 = kI2 + kH * c2, m22 = kI2;
    const double b1 = -kH * s2 * (2.0 * s[2] * s[3] + s[3] * s[3]) + kViscous * s[2];
    const double b2 = kH * s2 * s[2] * s[2];
    const double det = m11 * m22 - m12 * m12, r1 = u - b1, r2 = -b2;
    qdd[0] = (m22 * r1 - m12 * r2) / det;
    qdd[1] = (m11 * r2 - m12 * r1) / det;
  }

  // The joint angles of the Fig. 5a start, the tip at (0.4, 0) with ψ > 0 (also the peers').
  static void StartAngles(double* q) {
    const double x0 = 0.4;
    q[1] = std::acos((x0 * x0 - 2.0 * kL * kL) / (2.0 * kL * kL));
    q[0] = -std::atan2(kL * std::sin(q[1]), kL + kL * std::cos(q[1]));
  }

  // The Fig. 5a run: from StartAngles at rest, y stepped to 0.05 m at t = 0, for `duration` s
  // at 2 ms. Returns the final tip y.
  static double RunFig5a(double duration) {
    const double y_goal = 0.05, T = 0.002, h = 0.001;
    const double kp = 300.0, kv = 30.0, ki = 1000.0;  // (s + 10)^3
    double st[4];
    StartAngles(st);
    st[2] = st[3] = 0.0;
    double integral = 0.0, y = 0.0;
    const long samples = std::lround(duration / T);
    for (long k = 0; k <= samples; ++k) {
      const double c1 = std::cos(st[0]), s1 = std::sin(st[0]);
      const double c12 = std::cos(st[0] + st[1]), s12 = std::sin(st[0] + st[1]);
      y = kL * (s1 + s12);
      if (k == samples) break;
      const double jy1 = kL * (c1 + c12), jy2 = kL * c12;
      const double w = st[2] + st[3];
      const double drift = -kL * (s1 * st[2] * st[2] + s12 * w * w);
      const double e = y_goal - y, edot = -(jy1 * st[2] + jy2 * st[3]);
      integral += e * (k > 0 ? T : 0.0);
      const double a = kp * e + kv * edot + ki * integral;
      // Eq. 14 for y: [J_y; M_2] q̈ = [a − J̇q̇_y; −b_2], then τ1 = M_1 q̈ + b_1.
      const double c2 = std::cos(st[1]), s2 = std::sin(st[1]);
      const double m11 = kRotor + kI1 + kI2 + kMass2 * kL * kL + 2.0 * kH * c2;
      const double m12 = kI2 + kH * c2, m22 = kI2;
      const double b1 = -kH * s2 * (2.0 * st[2] * st[3] + st[3] * st[3]) + kViscous * st[2];
      const double b2 = kH * s2 * st[2] * st[2];
      const double r1 = a - drift, r2 = -b2, det = jy1 * m22 - jy2 * m12;
      const double qdd1 = (m22 * r1 - jy2 * r2) / det, qdd2 = (jy1 * r2 - m12 * r1) / det;
      const double u = m11 * qdd1 + m12 * qdd2 + b1;
      for (int step = 0; step < 2; ++step) {  // RK4, torque held
        double k1[4], k2[4], k3[4], k4[4], tmp[4];
        auto rate = [u](const double* s, double* out) {
          out[0] = s[2];
          out[1] = s[3];
          Accelerations(s, u, out + 2);
        };
        rate(st, k1);
        for (int i = 0; i < 4; ++i) tmp[i] = st[i] + 0.5 * h * k1[i];
        rate(tmp, k2);
        for (int i = 0; i < 4; ++i) tmp[i] = st[i] + 0.5 * h * k2[i];
        rate(tmp, k3);
        for (int i = 0; i < 4; ++i) tmp[i] = st[i] + h * k3[i];
        rate(tmp, k4);
        for (int i = 0; i < 4; ++i) st[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      }
    }
    return y;
  }

  // The time of `run` (a callable: one run of the same length, after the untimed `prepare`)
  // over the floor's, the median of 7 pairs timed back to back (paired_timing.hpp).
  template <typename Prepare, typename Run>
  static double PairedRatio(double duration, Prepare&& prepare, Run&& run) {
    volatile double sink = 0.0, length = duration;
    // The median of the floor's time over ours, inverted: over an odd count of pairs the median
    // of the inverses is the inverse of the median.
    return 1.0 / TimePairs(7, prepare, run, [&] { sink = sink + RunFig5a(length); }).ratio;
  }
};

}  // namespace passivearm::bench
