// Reference profiles: velocities and accelerations are the derivatives of the positions.
#include "passivearm/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "passivearm/error.hpp"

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

}  // namespace
}  // namespace passivearm
