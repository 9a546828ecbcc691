// Summary metrics on a hand-made recording whose every metric has a closed form.
#include "passivearm/experiments/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace passivearm::experiments {
namespace {

IndexList One(int i) {
  IndexList l(1);
  l << i;
  return l;
}

// 2 joints; coordinates (y, x): y follows 1 - e^{-5t} towards 1 (measured 0.002 below the truth),
// x drifts at 0.02 /s; 3 s at 10 ms.
Recording ExponentialApproach() {
  Recording rec;
  const int N = 301;
  rec.Allocate(N, 2, 1);
  rec.size = N;
  rec.coordinate_names = {"y", "x"};
  for (int k = 0; k < N; ++k) {
    const double t = 0.01 * k;
    rec.time[k] = t;
    rec.ref_p(k, 0) = 1.0;
    rec.ref_coordinate(k, 0) = 0;
    rec.p(k, 0) = 1.0 - std::exp(-5.0 * t);
    rec.measured_p(k, 0) = rec.p(k, 0) - 0.002;
    rec.p(k, 1) = rec.measured_p(k, 1) = 0.1 + 0.02 * t;
    rec.tau(k, 0) = k == 100 ? -3.5 : std::sin(t);
    rec.tau(k, 1) = 0.0;
  }
  return rec;
}

TEST(Metrics, ClosedFormsOfAnExponentialApproach) {
  const Recording rec = ExponentialApproach();
  const Metrics m = ComputeMetrics(rec, One(0), One(1), 0.5, 1e-3);
  ASSERT_EQ(m.controlled, std::vector<std::string>{"y"});
  ASSERT_EQ(m.compensating, std::vector<std::string>{"x"});
  // Final window [2.5, 3]: 51 samples of e^{-5t}.
  double mean = 0.0, sq = 0.0;
  for (int k = 250; k <= 300; ++k) mean += std::exp(-5.0 * 0.01 * k) / 51.0;
  for (int k = 0; k <= 300; ++k) sq += std::exp(-10.0 * 0.01 * k);
  EXPECT_NEAR(m.steady_state_error_true[0], mean, 1e-15);
  EXPECT_NEAR(m.steady_state_error_measured[0], mean + 0.002, 1e-15);
  EXPECT_NEAR(m.rms_tracking_error[0], std::sqrt(sq / 301.0), 1e-14);
  // e^{-5t} <= 1e-3 from t = ln(1000) / 5 = 1.3816 s: the first sample inside is 1.39 s.
  EXPECT_NEAR(m.settling_time[0], 1.39, 1e-12);
  EXPECT_NEAR(m.drift_velocity[0], 0.02, 1e-12);
  EXPECT_EQ(m.max_abs_torque[0], 3.5);
  EXPECT_EQ(m.max_abs_torque[1], 0.0);
  EXPECT_TRUE(std::isnan(m.adaptation_final_error));
}

TEST(Metrics, OvershootOfAnUnderdampedStepAndTheAppliedTorque) {
  // y = 1 - e^{-2t} cos(8t) towards 1 peaks where tan(8t) = -1/4, at t_p = (pi - atan(1/4)) / 8
  // = 0.362 s, going past the goal by e^{-2 t_p} |cos(8 t_p)|.
  Recording rec = ExponentialApproach();
  for (int k = 0; k < rec.size; ++k) {
    const double t = 0.002 * k;
    rec.time[k] = t;  // 0.6 s at 2 ms: the sampled peak is within 30 (1e-3)^2 / 2 of the true one
    rec.p(k, 0) = rec.measured_p(k, 0) = 1.0 - std::exp(-2.0 * t) * std::cos(8.0 * t);
    rec.tau_applied(k, 0) = std::max(-2.0, std::min(2.0, rec.tau(k, 0)));  // a 2 N m drive limit
  }
  const Metrics m = ComputeMetrics(rec, One(0), One(1), 0.05, 1e-3);
  const double tp = (M_PI - std::atan(0.25)) / 8.0;
  EXPECT_NEAR(m.overshoot[0], std::exp(-2.0 * tp) * std::abs(std::cos(8.0 * tp)), 2e-5);
  EXPECT_EQ(m.max_abs_torque[0], 3.5);
  EXPECT_EQ(m.max_abs_torque_applied[0], 2.0);
  // Not a step: the coordinate starts at its goal.
  for (int k = 0; k < rec.size; ++k) rec.p(k, 0) = 1.0;
  EXPECT_TRUE(std::isnan(ComputeMetrics(rec, One(0), One(1), 0.05, 1e-3).overshoot[0]));
}

TEST(Metrics, PhasesAfterASwitchNameTheCoordinateControlledInEach) {
  // y controlled until 1 s, then x (its reference 0.1 + 0.02 t, so x's error is 0 there and y
  // becomes the compensating coordinate).
  Recording rec = ExponentialApproach();
  for (int k = 0; k < rec.size; ++k) {
    if (rec.time[k] >= 1.0 - 1e-9) {
      rec.ref_coordinate(k, 0) = 1;
      rec.ref_p(k, 0) = 0.1 + 0.02 * rec.time[k];
    }
  }
  const Metrics m = ComputeMetrics(rec, One(0), One(1), 0.5, 1e-3);
  ASSERT_EQ(m.phases.size(), 2u);
  EXPECT_EQ(m.phases[0].controlled, std::vector<std::string>{"y"});
  EXPECT_EQ(m.phases[1].controlled, std::vector<std::string>{"x"});
  EXPECT_NEAR(m.phases[0].start, 0.0, 1e-12);
  EXPECT_NEAR(m.phases[0].end, 0.99, 1e-12);
  EXPECT_NEAR(m.phases[1].start, 1.0, 1e-12);
  // Phase 1: e^{-5t} over t = 0..0.99; its final error over [0.49, 0.99].
  double sq = 0.0, fin = 0.0;
  for (int k = 0; k < 100; ++k) sq += std::exp(-10.0 * 0.01 * k);
  for (int k = 49; k < 100; ++k) fin += std::exp(-5.0 * 0.01 * k) / 51.0;
  EXPECT_NEAR(m.phases[0].rms_error[0], std::sqrt(sq / 100.0), 1e-14);
  EXPECT_NEAR(m.phases[0].final_error[0], fin, 1e-15);
  EXPECT_NEAR(m.phases[1].rms_error[0], 0.0, 1e-15);
  // The run's metrics are x's, the coordinate controlled at the end; y is compensating and
  // its drift is the slope of 1 - e^{-5t} over [2.5, 3] (small, positive).
  EXPECT_EQ(m.controlled, std::vector<std::string>{"x"});
  EXPECT_EQ(m.compensating, std::vector<std::string>{"y"});
  EXPECT_NEAR(m.steady_state_error_true[0], 0.0, 1e-15);
  EXPECT_GT(m.drift_velocity[0], 0.0);
  EXPECT_LT(m.drift_velocity[0], 5.0 * std::exp(-12.5));
}

TEST(Metrics, NeverSettlingIsNaN) {
  const Recording rec = ExponentialApproach();
  const Metrics m = ComputeMetrics(rec, One(0), One(1), 0.5, 1e-9);  // e^{-15} = 3e-7 at the end
  EXPECT_TRUE(std::isnan(m.settling_time[0]));
}

TEST(Metrics, AdaptationTimeCountsFromThePlantsLastEvent) {
  Recording rec = ExponentialApproach();
  AdaptationTruth truth;
  truth.names = {"mt"};
  truth.values.setConstant(1, 0.5);
  truth.from = 1.0;
  RowMatrix& estimate = rec.series[rec.AddSeries(kAdaptationEstimate, "kg", {"mt"})].values;
  // Correct from the start; wrong by 10% between 1.0 and 1.2 s; then within 1%.
  for (int k = 0; k < rec.size; ++k) {
    const double t = rec.time[k];
    estimate(k, 0) = t < 1.0 - 1e-9 ? 0.5 : (t < 1.2 - 1e-9 ? 0.55 : 0.505);
  }
  const Metrics m = ComputeMetrics(rec, One(0), One(1), 0.5, 1e-3, truth);
  EXPECT_NEAR(m.adaptation_time_to_5_percent, 1.2, 1e-12);
  EXPECT_NEAR(m.adaptation_final_error, 0.01, 1e-12);
}

TEST(MeanAndSd, KnownValuesAndNoNoiseOnEqualOnes) {
  const SampleStatistics a = MeanAndSd({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(a.mean, 2.5);
  EXPECT_DOUBLE_EQ(a.sd, std::sqrt(5.0 / 3.0));  // Σ(x − 2.5)² = 5, over n − 1 = 3
  // Twenty runs that all hit the torque limit: exactly 0, not rounding noise.
  EXPECT_EQ(MeanAndSd(std::vector<double>(20, 25.03412796)).sd, 0.0);
  EXPECT_EQ(MeanAndSd(std::vector<double>(7, 0.1)).sd, 0.0);
  EXPECT_EQ(MeanAndSd(std::vector<double>(7, 0.1)).mean, 0.1);  // the sum of seven is not 0.7
  // Nearly equal values keep their (tiny) spread: 0.1 and its neighbour.
  EXPECT_GT(MeanAndSd({0.1, std::nextafter(0.1, 1.0)}).sd, 0.0);
  // A large offset: the spread of 1e9 + {1, 2, 3} is that of {1, 2, 3}.
  EXPECT_NEAR(MeanAndSd({1e9 + 1.0, 1e9 + 2.0, 1e9 + 3.0}).sd, 1.0, 1e-6);
  EXPECT_EQ(MeanAndSd({4.2}).sd, 0.0);
  EXPECT_DOUBLE_EQ(MeanAndSd({4.2}).mean, 4.2);
  EXPECT_TRUE(std::isnan(MeanAndSd({}).mean));
  const SampleStatistics with_nan = MeanAndSd({2.0, std::nan(""), 2.0});
  EXPECT_TRUE(std::isnan(with_nan.mean) && std::isnan(with_nan.sd));
}

}  // namespace
}  // namespace passivearm::experiments
