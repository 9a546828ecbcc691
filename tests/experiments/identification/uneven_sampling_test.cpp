// Logs with jittered timestamps and gaps fit as accurately as periodic ones.
#include <gtest/gtest.h>

#include "passivearm/identification/equation_error.hpp"
#include "passivearm/model/random.hpp"
#include "simulated_log.hpp"

namespace passivearm::identification {
namespace {

using passivearm::testing::SimulatedLog;

struct PaperFit {
  Model model = Model::FromDescription(PaperArm());
  Parametrization set = RodStructuredSet(model);
  Eigen::VectorXd values = RodParametersOf(PaperArm());
  FitResult Fit(const std::vector<IdentificationLog>& logs, double cutoff = 8.0) const {
    EquationErrorOptions o;
    o.free = {"m2", "D1", "JM1"};
    o.filter.cutoff = cutoff;
    Eigen::VectorXd start = values;
    start[set.IndexOf("m2")] = 1.4;
    return FitEquationError(model, set, start, logs, o);
  }
};

void ExpectTruth(const FitResult& r, double tolerance) {
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
  EXPECT_NEAR(r.estimate[0] / 1.0, 1.0, tolerance);   // m2
  EXPECT_NEAR(r.estimate[1] / 2.2, 1.0, tolerance);   // D1
  EXPECT_NEAR(r.estimate[2] / 0.24, 1.0, tolerance);  // JM1
}

// Drops samples [from, to): the log then jumps over a gap.
IdentificationLog WithGap(const IdentificationLog& log, Eigen::Index from, Eigen::Index to) {
  IdentificationLog out = log;
  const Eigen::Index N = log.time.size(), keep = N - (to - from);
  out.time.resize(keep);
  out.q.resize(keep, log.q.cols());
  out.tau.resize(keep, log.tau.cols());
  out.brake.resize(keep, log.brake.cols());
  for (Eigen::Index k = 0, j = 0; k < N; ++k) {
    if (k >= from && k < to) continue;
    out.time[j] = log.time[k];
    out.q.row(j) = log.q.row(k);
    out.tau.row(j) = log.tau.row(k);
    out.brake.row(j) = log.brake.row(k);
    ++j;
  }
  return out;
}

TEST(UnevenSampling, JitteredTimestampsFitWithin1e4) {
  const PaperFit s;
  // ±0.5 ms on a 2 ms period: intervals from 1 to 3 ms; the torque is held to the next sample.
  const IdentificationLog log =
      SimulatedLog("excite_ideal", [](auto& c) { c.sample_jitter = 0.0005; });
  double spread = 0;
  for (Eigen::Index k = 1; k < log.time.size(); ++k)
    spread = std::max(spread, std::abs(log.time[k] - log.time[k - 1] - 0.002));
  ASSERT_GT(spread, 4e-4);  // the log really is uneven
  ExpectTruth(s.Fit({log}), 1e-4);
}

TEST(UnevenSampling, TreatingAJitteredLogAsPeriodicIsBiased) {
  // The same log with its timestamps replaced by k T (what a fit that ignores the recorded
  // times does) is far off: the resampling above is what makes the difference.
  const PaperFit s;
  IdentificationLog log = SimulatedLog("excite_ideal", [](auto& c) { c.sample_jitter = 0.0005; });
  for (Eigen::Index k = 0; k < log.time.size(); ++k) log.time[k] = 0.002 * k;
  const FitResult r = s.Fit({log});
  ASSERT_EQ(r.status, FitStatus::kOk);
  EXPECT_GT(std::abs(r.estimate[0] - 1.0) + std::abs(r.estimate[1] / 2.2 - 1.0), 1e-3);
}

TEST(UnevenSampling, GapsSplitTheLogInsteadOfBridgingIt) {
  const PaperFit s;
  const IdentificationLog clean = SimulatedLog("excite_ideal");
  const IdentificationLog gapped = WithGap(WithGap(clean, 2300, 2400), 1200, 1260);
  ASSERT_EQ(LogSegments(gapped, 3.0).size(), LogSegments(clean, 3.0).size() + 2);
  ExpectTruth(s.Fit({gapped}), 1e-4);
  // Bridging the gaps (a threshold above them) breaks the fit.
  PaperFit bridged = s;
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  o.filter.max_gap = 1000.0;
  const FitResult b = FitEquationError(s.model, s.set, s.values, {gapped}, o);
  EXPECT_GT(std::abs(b.estimate[0] - 1.0), 1e-3);
}

TEST(UnevenSampling, JitteredAndGappedRealisticLogWithin2Percent) {
  // The identification issue's realistic case (encoder quantisation, 0.05 N m on the logged
  // torque), with jitter and a gap.
  const PaperFit s;
  IdentificationLog log = WithGap(
      SimulatedLog("excite_realistic", [](auto& c) { c.sample_jitter = 0.0005; }), 4000, 4100);
  Random rng(7);
  for (Eigen::Index k = 0; k < log.tau.rows(); ++k) log.tau(k, 0) += 0.05 * rng.Normal();
  ExpectTruth(s.Fit({log}), 0.02);
}

TEST(UnevenSampling, OptionsAreValidated) {
  const PaperFit s;
  const IdentificationLog log = SimulatedLog("excite_ideal");
  EquationErrorOptions o;
  o.free = {"m2"};
  o.filter.max_gap = 0.5;
  EXPECT_THROW(FitEquationError(s.model, s.set, s.values, {log}, o), InvalidInput);
}

}  // namespace
}  // namespace passivearm::identification
