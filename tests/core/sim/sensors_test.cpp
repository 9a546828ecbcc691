// Sensors, actuator, random generator and brake schedule.
#include "passivearm/sim/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "passivearm/control/brake_schedule.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/sim/actuator.hpp"

namespace passivearm {
namespace {

TEST(Random, MatchesAnIndependentXoshiro256StarStar) {
  // Values from a separate implementation of SplitMix64 seeding + xoshiro256** (seed 42).
  Random rng(42);
  EXPECT_EQ(rng.NextU64(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.NextU64(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.NextU64(), 0xae17533239e499a1ULL);
  Random again(42);
  EXPECT_DOUBLE_EQ(again.Uniform(), 0.08386297105988216);
}

TEST(Random, NormalHasUnitVariance) {
  Random rng(7);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = rng.Normal();
    sum += x;
    sq += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
}

TEST(Sensors, IdealSensorsReturnTheStateAndDrawNothing) {
  Sensors s(3, SensorOptions{}, 0.002);
  Random rng(5), untouched(5);
  Vector q(3), qd(3), qm, qdm;
  q << 0.25, -1e-300, 7.5;
  qd << -0.0, 3.0, -2.5;
  s.Measure(q, qd, rng, qm, qdm);
  ASSERT_EQ(qm.size(), 3);
  ASSERT_EQ(qdm.size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(qm[i], q[i]);
    EXPECT_EQ(qdm[i], qd[i]);
  }
  EXPECT_FALSE(std::signbit(qdm[0]));  // −0 + 0.0, as a noise-free velocity reads
  EXPECT_EQ(rng.Normal(), untouched.Normal());
}

TEST(Sensors, EncoderQuantisesToTheNearestCount) {
  SensorOptions o;
  o.encoder_counts = {1000.0};
  Sensors s(2, o, 0.002);
  Random rng(1);
  Vector q(2), qd = Vector::Zero(2), qm, qdm;
  const double step = 2 * M_PI / 1000;
  q << 10.4 * step, -3.6 * step;
  s.Measure(q, qd, rng, qm, qdm);
  EXPECT_NEAR(qm[0], 10 * step, 1e-15);
  EXPECT_NEAR(qm[1], -4 * step, 1e-15);
}

TEST(Sensors, FilteredDifferenceConvergesToAConstantVelocity) {
  SensorOptions o;
  o.velocity = SensorOptions::Velocity::kFilteredDifference;
  o.velocity_cutoff = 20.0;
  const double T = 0.002;
  Sensors s(2, o, T);
  Random rng(1);
  Vector q(2), qd(2), qm, qdm;
  qd << 0.5, -1.0;
  for (int k = 0; k < 400; ++k) {
    q = qd * (k * T);
    s.Measure(q, Vector::Constant(2, 99.0), rng, qm, qdm);  // the true velocity is not used
  }
  EXPECT_NEAR(qdm[0], 0.5, 1e-9);
  EXPECT_NEAR(qdm[1], -1.0, 1e-9);
}

TEST(Sensors, EccentricityIsOncePerRevolutionBeforeTheCounts) {
  // An eccentric disc: q + e sin(q + φ), then rounded to the counts; a whole revolution later
  // the same reading (one period per revolution), and zero error where q + φ = 0.
  SensorOptions o;
  o.eccentricity = {0.002, 0.0};
  o.eccentricity_phase = {0.3, 0.0};
  o.encoder_counts = {0, 4096};
  Sensors s(2, o, 0.002);
  Random rng(1);
  Vector q(2), qd(2), mq, mqd;
  q << 1.2, 0.7;
  qd.setZero();
  s.Measure(q, qd, rng, mq, mqd);
  EXPECT_DOUBLE_EQ(mq[0], 1.2 + 0.002 * std::sin(1.5));
  const double count = 2 * M_PI / 4096;
  EXPECT_DOUBLE_EQ(mq[1], std::round(0.7 / count) * count);
  q[0] = 1.2 + 2 * M_PI;
  s.Measure(q, qd, rng, mq, mqd);
  EXPECT_NEAR(mq[0] - 2 * M_PI, 1.2 + 0.002 * std::sin(1.5), 1e-15);
  q[0] = -0.3;
  s.Measure(q, qd, rng, mq, mqd);
  EXPECT_DOUBLE_EQ(mq[0], -0.3);
  EXPECT_FALSE(o.ideal());
  SensorOptions bad;
  bad.eccentricity = {1.5};
  EXPECT_THROW(bad.Validate(2, 0.002), InvalidInput);
  bad.eccentricity = {-0.1};
  EXPECT_THROW(bad.Validate(2, 0.002), InvalidInput);
}

TEST(Sensors, RejectsBadOptions) {
  SensorOptions o;
  o.encoder_counts = {100, 200, 300};
  EXPECT_THROW(Sensors(2, o, 0.002), InvalidInput);
  o = {};
  o.velocity_cutoff = 300.0;  // above Nyquist at 2 ms
  EXPECT_THROW(Sensors(2, o, 0.002), InvalidInput);
}

TEST(Actuator, LimitQuantiseAndZeroOnPassive) {
  ActuatorOptions o;
  o.torque_limit = {1.0};
  o.quantization = 0.1;
  Actuator a(2, o);
  Random rng(1);
  Vector u(2), out;
  u << 0.44, 5.0;
  a.Apply(u, 0b01, rng, out);
  EXPECT_NEAR(out[0], 0.4, 1e-15);
  EXPECT_EQ(out[1], 0.0);
  u << -7.0, 0.0;
  a.Apply(u, 0b11, rng, out);
  EXPECT_EQ(out[0], -1.0);
}

TEST(BrakeSchedule, PhasesTakeEffectAtTheirStart) {
  BrakeSchedule s({{0.0, 0b10}, {0.3, 0}}, 0b10);
  EXPECT_EQ(s.EngagedAt(0.0), 0b10u);
  EXPECT_EQ(s.EngagedAt(0.298), 0b10u);
  EXPECT_EQ(s.EngagedAt(150 * 0.002), 0u);  // 0.30000000000000004 and 0.3
  EXPECT_THROW(BrakeSchedule({{0.0, 0b01}}, 0b10), InvalidInput);
  EXPECT_THROW(BrakeSchedule({{0.5, 0b10}, {0.2, 0}}, 0b10), InvalidInput);
}

}  // namespace
}  // namespace passivearm
