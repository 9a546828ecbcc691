// Summary metrics on a hand-made recording whose every metric has a closed form.
#include "passivearm/experiments/metrics.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace passivearm::experiments
