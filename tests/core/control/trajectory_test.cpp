// Reference profiles: velocities and accelerations are the derivatives of the positions.
#include "passivearm/control/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

void ExpectConsistentDerivatives(const ScalarProfile& p, double t0, double t1) {
  const double h = 1e-5;
  for (double t = t0; t < t1; t += 0.0137) {
    const ReferenceSample a = p.Evaluate(t - h), b = p.Evaluate(t), c = p.Evaluate(t + h);
    EXPECT_NEAR(b.velocity, (c.position - a.position) / (2 * h), 1e-6) << "t = " << t;
    EXPECT_NEAR(b.acceleration, (c.velocity - a.velocity) / (2 * h), 1e-5) << "t = " << t;
  }
}

TEST(Trajectory, SinusoidStartsAtRestAndOscillatesBetweenStartAndStartPlusAmplitude) {
  const SinusoidProfile s(0.1, 0.05, 0.5, 1.0);
  EXPECT_EQ(s.Evaluate(0.5).position, 0.1);
  EXPECT_EQ(s.Evaluate(1.0).velocity, 0.0);
  EXPECT_NEAR(s.Evaluate(2.0).position, 0.15, 1e-15);  // half a period later: the top
  EXPECT_NEAR(s.Evaluate(3.0).position, 0.1, 1e-15);
  ExpectConsistentDerivatives(s, 1.01, 5.0);
  EXPECT_THROW(SinusoidProfile(0, 1, 0, 0), InvalidInput);
}

TEST(Trajectory, PolynomialDerivatives) {
  ExpectConsistentDerivatives(PolynomialProfile(0.0, 0.3, 0.5, 1.5), 0.51, 1.49);
}

// The quintic 10 s^3 - 15 s^4 + 6 s^5: rest at both ends, half way at the middle, where the
// speed peaks at 15/8 of the mean speed.
TEST(Trajectory, PolynomialClosedForm) {
  const PolynomialProfile p(0.1, 0.4, 0.5, 1.5);
  for (double t : {0.0, 0.5}) {
    EXPECT_EQ(p.Evaluate(t).position, 0.1);
    EXPECT_EQ(p.Evaluate(t).velocity, 0.0);
    EXPECT_EQ(p.Evaluate(t).acceleration, 0.0);
  }
  for (double t : {1.5, 2.0}) {
    EXPECT_NEAR(p.Evaluate(t).position, 0.4, 1e-15);
    EXPECT_NEAR(p.Evaluate(t).velocity, 0.0, 1e-15);
    EXPECT_NEAR(p.Evaluate(t).acceleration, 0.0, 1e-14);
  }
  EXPECT_NEAR(p.Evaluate(1.0).position, 0.25, 1e-15);
  EXPECT_NEAR(p.Evaluate(1.0).velocity, 15.0 / 8.0 * 0.3 / 1.0, 1e-14);
  EXPECT_NEAR(p.Evaluate(1.0).acceleration, 0.0, 1e-13);
}

// Long enough to cruise: |a| up to the cruise speed, cruise, brake; the area under the speed
// is the distance, so the cruise lasts D / v - v / a.
TEST(Trajectory, TrapezoidCruisesAtTheSpeedLimit) {
  const double D = 0.5, v = 0.2, a = 0.8, t0 = 0.3;
  const TrapezoidalProfile p(1.0, 1.0 - D, t0, v, a);  // downwards: the sign follows the goal
  EXPECT_NEAR(p.end_time(), t0 + D / v + v / a, 1e-14);
  EXPECT_EQ(p.Evaluate(0.0).position, 1.0);
  EXPECT_NEAR(p.Evaluate(t0 + 0.5 * v / a).acceleration, -a, 1e-15);
  EXPECT_NEAR(p.Evaluate(t0 + 0.5 * p.end_time()).velocity, -v, 1e-14);
  EXPECT_NEAR(p.Evaluate(p.end_time() - 0.01).acceleration, a, 1e-15);
  EXPECT_NEAR(p.Evaluate(p.end_time()).position, 1.0 - D, 1e-14);
  EXPECT_NEAR(p.Evaluate(p.end_time() + 1.0).position, 1.0 - D, 1e-14);
  EXPECT_EQ(p.Evaluate(p.end_time() + 1.0).velocity, 0.0);
  ExpectConsistentDerivatives(p, t0 + 0.001, p.end_time() - 0.001);
}

// Too short to cruise: a triangle with peak speed sqrt(D a) over 2 sqrt(D / a).
TEST(Trajectory, TrapezoidBecomesATriangleOnShortMoves) {
  const double D = 0.02, v = 0.5, a = 0.8;
  const TrapezoidalProfile p(0.0, D, 0.0, v, a);
  EXPECT_NEAR(p.end_time(), 2.0 * std::sqrt(D / a), 1e-14);
  EXPECT_NEAR(p.Evaluate(0.5 * p.end_time()).velocity, std::sqrt(D * a), 1e-12);
  EXPECT_NEAR(p.Evaluate(0.5 * p.end_time()).position, 0.5 * D, 1e-14);
  EXPECT_NEAR(p.Evaluate(p.end_time()).position, D, 1e-14);
}

TEST(Trajectory, PiecewiseLinearInterpolatesAndHoldsOutside) {
  const PiecewiseLinearProfile p({0.3, 1.1, 1.5}, {0.0, 0.08, 0.0});
  EXPECT_EQ(p.Evaluate(0.0).position, 0.0);
  EXPECT_EQ(p.Evaluate(0.0).velocity, 0.0);
  EXPECT_NEAR(p.Evaluate(0.7).position, 0.04, 1e-15);
  EXPECT_NEAR(p.Evaluate(0.7).velocity, 0.1, 1e-14);  // 0.08 m over 0.8 s
  EXPECT_NEAR(p.Evaluate(1.3).position, 0.04, 1e-15);
  EXPECT_NEAR(p.Evaluate(1.3).velocity, -0.2, 1e-14);
  EXPECT_EQ(p.Evaluate(1.3).acceleration, 0.0);
  EXPECT_EQ(p.Evaluate(2.0).position, 0.0);
  EXPECT_EQ(p.Evaluate(2.0).velocity, 0.0);
  EXPECT_THROW(PiecewiseLinearProfile({0.3, 0.3}, {0.0, 1.0}), InvalidInput);
  EXPECT_THROW(PiecewiseLinearProfile({0.3, 0.5}, {0.0}), InvalidInput);
}

}  // namespace
}  // namespace passivearm
