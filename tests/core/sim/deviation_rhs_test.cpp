// The deviation form against independent values: Taylor coefficients of a known polynomial,
// and the derivative of P taken by central differences of ToState.
#include "passivearm/sim/deviation_rhs.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passivearm {
namespace {

class Pendulum final : public OdeRhs {
 public:
  int Evaluate(double t, const double* y, double* ydot) noexcept override {
    ydot[0] = y[1];
    ydot[1] = -9.81 * std::sin(y[0]) + 0.5 * std::cos(3.0 * t);
    return 0;
  }
};

TEST(DeviationRhs, TaylorCoefficientsOfAKnownPolynomial) {
  Pendulum f;
  DeviationRhs d(2, &f);
  // P(s) = (1 + 2s + 3s^2 + 4s^3, -1 + 0.5 s) about t0 = 2.
  const double c[] = {1.0, -1.0, 2.0, 0.5, 3.0, 0.0, 4.0, 0.0};
  d.SetPolynomial(2.0, 3, c);
  const double s = 0.3, t = 2.0 + s;
  double out[2];
  d.TaylorCoefficient(0, t, out);
  EXPECT_NEAR(out[0], 1 + 2 * s + 3 * s * s + 4 * s * s * s, 1e-14);
  EXPECT_NEAR(out[1], -1 + 0.5 * s, 1e-14);
  d.TaylorCoefficient(1, t, out);
  EXPECT_NEAR(out[0], 2 + 6 * s + 12 * s * s, 1e-14);
  EXPECT_NEAR(out[1], 0.5, 1e-14);
  d.TaylorCoefficient(2, t, out);
  EXPECT_NEAR(out[0], 3 + 12 * s, 1e-14);  // P''/2
  EXPECT_EQ(out[1], 0.0);
  d.TaylorCoefficient(3, t, out);
  EXPECT_NEAR(out[0], 4.0, 1e-14);
  d.TaylorCoefficient(4, t, out);
  EXPECT_EQ(out[0], 0.0);
  const double z[] = {0.25, -0.5};
  double y[2];
  d.ToState(t, z, y);
  EXPECT_NEAR(y[0], 0.25 + 1 + 2 * s + 3 * s * s + 4 * s * s * s, 1e-14);
}

// All coefficients at once: the same polynomial about t, and each equal to the one-at-a-time
// sum with binomials on a polynomial of the highest degree, in either direction of t.
TEST(DeviationRhs, AllTaylorCoefficientsAtOnce) {
  Pendulum f;
  DeviationRhs d(2, &f);
  const double c[] = {1.0, -1.0, 2.0, 0.5, 3.0, 0.0, 4.0, 0.0};
  d.SetPolynomial(2.0, 3, c);
  const double s = 0.3;
  double all[5 * 2];
  d.TaylorCoefficients(2.0 + s, 4, all);
  EXPECT_NEAR(all[0], 1 + 2 * s + 3 * s * s + 4 * s * s * s, 1e-14);
  EXPECT_NEAR(all[1], -1 + 0.5 * s, 1e-14);
  EXPECT_NEAR(all[2], 2 + 6 * s + 12 * s * s, 1e-14);
  EXPECT_NEAR(all[3], 0.5, 1e-14);
  EXPECT_NEAR(all[4], 3 + 12 * s, 1e-14);
  EXPECT_EQ(all[5], 0.0);
  EXPECT_EQ(all[6], 4.0);
  EXPECT_EQ(all[8], 0.0);  // beyond the degree
  EXPECT_EQ(all[9], 0.0);
  double high[(DeviationRhs::kMaxDegree + 1) * 2];
  for (int k = 0; k <= DeviationRhs::kMaxDegree; ++k) {
    high[2 * k] = std::pow(-0.7, k) / (k + 1);
    high[2 * k + 1] = 1.0 / (1.0 + k * k);
  }
  d.SetPolynomial(1.0, DeviationRhs::kMaxDegree, high);
  for (double t : {1.013, 0.98}) {
    double shifted[(DeviationRhs::kMaxDegree + 1) * 2], one[2];
    d.TaylorCoefficients(t, DeviationRhs::kMaxDegree, shifted);
    for (int k = 0; k <= DeviationRhs::kMaxDegree; ++k) {
      d.TaylorCoefficient(k, t, one);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(shifted[2 * k + i], one[i], 1e-14 * (1.0 + std::abs(one[i])))
            << "k " << k << " at t " << t;
      }
    }
  }
}

TEST(DeviationRhs, IsTheSameOdeInOtherCoordinates) {
  Pendulum f;
  DeviationRhs d(2, &f);
  const double c[] = {0.7, 0.2, 0.2, -1.1, -3.0, 0.4, 0.5, 2.0, -0.8, 0.1};
  d.SetPolynomial(1.0, 4, c);
  const double t = 1.004, z[] = {1e-3, -2e-3}, zero[] = {0.0, 0.0};
  double zdot[2], y[2], fy[2];
  ASSERT_EQ(d.Evaluate(t, z, zdot), 0);
  d.ToState(t, z, y);
  f.Evaluate(t, y, fy);
  // P'(t) by central differences of P(t) = ToState(t, 0).
  const double h = 1e-5;
  double plus[2], minus[2];
  d.ToState(t + h, zero, plus);
  d.ToState(t - h, zero, minus);
  for (int i = 0; i < 2; ++i) {
    const double p_dot = (plus[i] - minus[i]) / (2 * h);
    EXPECT_NEAR(zdot[i], fy[i] - p_dot, 1e-8) << i;
  }
}

}  // namespace
}  // namespace passivearm
