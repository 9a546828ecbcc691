// Equation-error identification on simulated logs with known parameters.
#include "passivearm/identification/equation_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/fit_command.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/model/random.hpp"
#include "simulated_log.hpp"

namespace passivearm::identification {
namespace {

using experiments::DefaultConfigsDir;
using experiments::LoadedConfig;
using experiments::LoadExperimentFile;

IdentificationLog Simulated(const std::string& name) { return testing::SimulatedLog(name); }

struct PaperSet {
  Model model = Model::FromDescription(PaperArm());
  Parametrization set = RodStructuredSet(model);
  Eigen::VectorXd values = RodParametersOf(PaperArm());
};

TEST(EquationError, NoiseFreeLogRecoversTheRodParameters) {
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};  // default cut-off (8 Hz)
  Eigen::VectorXd start = s.values;
  start[s.set.IndexOf("m2")] = 1.4;  // the fit must not depend on the values it starts from
  start[s.set.IndexOf("D1")] = 1.0;
  const FitResult r = FitEquationError(s.model, s.set, start, {Simulated("excite_ideal")}, o);
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
  // Within 1e-4 relative: the torque-acceleration alignment under a zero-order hold leaves no
  // bias, and the default edge is wide enough around brake switches.
  EXPECT_NEAR(r.estimate[0] / 1.0, 1.0, 1e-4);   // m2
  EXPECT_NEAR(r.estimate[1] / 2.2, 1.0, 1e-4);   // D1
  EXPECT_NEAR(r.estimate[2] / 0.24, 1.0, 1e-4);  // JM1
  EXPECT_EQ(r.identifiability.rank, 3);
  EXPECT_GT(r.stddev.minCoeff(), 0.0);
  // m2 and J_M are correlated (both inertias), D1 nearly independent of them.
  EXPECT_GT(r.excitation[1], 0.9);
  EXPECT_LT(r.excitation[0], r.excitation[1]);
  EXPECT_GT(r.excitation.minCoeff(), 0.0);
}

TEST(EquationError, M1AndJMAreNotSeparatedWithoutAPrior) {
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"m1", "m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  const std::vector<IdentificationLog> logs = {Simulated("excite_ideal")};
  const FitResult r = FitEquationError(s.model, s.set, s.values, logs, o);
  EXPECT_EQ(r.status, FitStatus::kNotIdentifiable);
  EXPECT_NE(r.message.find("--fix"), std::string::npos);
  EXPECT_EQ(r.identifiability.rank, 3);
  // The combination J_M + m1 L²/3 (in whichever normalisation) has the true value.
  bool found = false;
  for (size_t k = 0; k < r.identifiability.base.size(); ++k) {
    const auto& terms = r.identifiability.base[k].terms;
    if (terms.size() != 2) continue;
    found = true;
    double m1_coef = 0, jm_coef = 0;
    for (const auto& [name, c] : terms) (name == "m1" ? m1_coef : jm_coef) = c;
    EXPECT_NEAR(m1_coef / jm_coef, 0.03, 1e-9);
    EXPECT_NEAR(r.combination_value[k] / (jm_coef * 0.24 + m1_coef * 2.0), 1.0, 5e-3);
    EXPECT_GT(r.combination_std[k], 0.0);
  }
  EXPECT_TRUE(found);
  // The report never prints estimates of the split.
  EXPECT_EQ(r.Report().find("estimates"), std::string::npos);
  // A prior on J_M resolves it, and so does one on m1, whichever of the two the reduction calls
  // dependent.
  o.priors["JM1"] = {0.24, 0.001};
  const FitResult p = FitEquationError(s.model, s.set, s.values, logs, o);
  ASSERT_EQ(p.status, FitStatus::kOk) << p.message;
  EXPECT_NEAR(p.estimate[0], 2.0, 0.1);  // m1, through the combination
  o.priors.clear();
  o.priors["m1"] = {2.0, 0.01};
  const FitResult pm = FitEquationError(s.model, s.set, s.values, logs, o);
  ASSERT_EQ(pm.status, FitStatus::kOk) << pm.message;
  EXPECT_NEAR(pm.estimate[3], 0.24, 0.01);  // JM1, through the combination
}

TEST(EquationError, APriorOnAnyEntryOfADependentGroupSeparatesIt) {
  // Columns a, b = 2a and c: the data sees a + 2b and c, not a and b apart.
  Random rng(3);
  Eigen::MatrixXd W(20, 3);
  for (int i = 0; i < 20; ++i) {
    W(i, 0) = rng.Uniform(-1.0, 1.0);
    W(i, 1) = 2.0 * W(i, 0);
    W(i, 2) = rng.Uniform(-1.0, 1.0);
  }
  const BaseParameterReport report = ReduceRegressor(W, {"a", "b", "c"}, "test");
  ASSERT_EQ(report.rank, 2);
  const std::pair<double, double> prior{1.0, 0.1};
  EXPECT_FALSE(PriorsResolve(report, {}));
  EXPECT_FALSE(PriorsResolve(report, {{"c", prior}}));
  EXPECT_TRUE(PriorsResolve(report, {{"a", prior}}));
  EXPECT_TRUE(PriorsResolve(report, {{"b", prior}}));
  // With a prior on either, nothing needs keeping; without, one of the pair does.
  EXPECT_TRUE(EntriesToKeep(report, {{"a", prior}}).empty());
  EXPECT_TRUE(EntriesToKeep(report, {{"b", prior}}).empty());
  const std::vector<std::string> keep = EntriesToKeep(report, {});
  ASSERT_EQ(keep.size(), 1u);
  EXPECT_TRUE(keep[0] == "a" || keep[0] == "b") << keep[0];
}

TEST(EquationError, TipPayloadInTheRodSet) {
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"mt", "m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  const FitResult r = FitEquationError(s.model, s.set, s.values, {Simulated("excite_tipload")}, o);
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
  EXPECT_NEAR(r.estimate[0], 0.5, 0.025);  // within 5%
}

TEST(EquationError, BadLogsAreRejectedWithAMessage) {
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"m2"};
  IdentificationLog good = Simulated("excite_ideal");
  IdentificationLog nan = good;
  nan.q(100, 1) = std::nan("");
  EXPECT_THROW(FitEquationError(s.model, s.set, s.values, {nan}, o), InvalidInput);
  IdentificationLog short_tau = good;
  short_tau.tau.conservativeResize(good.tau.rows() - 5, Eigen::NoChange);
  EXPECT_THROW(FitEquationError(s.model, s.set, s.values, {short_tau}, o), InvalidInput);
  IdentificationLog backwards = good;
  backwards.time[50] = backwards.time[49];
  EXPECT_THROW(FitEquationError(s.model, s.set, s.values, {backwards}, o), InvalidInput);
  // No excitation at all: the arm at rest says nothing about m2.
  IdentificationLog still = good;
  for (Eigen::Index k = 0; k < still.q.rows(); ++k) still.q.row(k) = good.q.row(0);
  still.tau.setZero();
  const FitResult r = FitEquationError(s.model, s.set, s.values, {still}, o);
  EXPECT_EQ(r.status, FitStatus::kNotIdentifiable);
  EXPECT_EQ(r.excitation[0], 0.0);
  EXPECT_THROW(FitEquationError(s.model, s.set, s.values, {good}, EquationErrorOptions{}),
               InvalidInput);
}

// Splitting a log by its segments (recordings) for cross-validation: each sample lands in
// exactly one part, in order; a weighting chosen by cross-validation needs two segments.
TEST(EquationError, SegmentsSplitForCrossValidation) {
  IdentificationLog log = Simulated("excite_ideal");
  const Eigen::Index N = log.time.size();
  log.segment.resize(N);
  for (Eigen::Index k = 0; k < N; ++k) log.segment[k] = k < N / 3 ? 0 : k < 2 * N / 3 ? 2 : 5;
  EXPECT_EQ(SegmentsOf(log), (std::vector<int>{0, 2, 5}));
  const auto [rest, middle] = SplitOffSegment(log, 2);
  EXPECT_EQ(rest.time.size() + middle.time.size(), N);
  EXPECT_EQ(SegmentsOf(middle), (std::vector<int>{2}));
  EXPECT_EQ(SegmentsOf(rest), (std::vector<int>{0, 5}));
  EXPECT_EQ(middle.time[0], log.time[N / 3]);
  EXPECT_EQ(middle.q.row(0), log.q.row(N / 3));
  EXPECT_EQ(rest.tau.row(N / 3), log.tau.row(2 * N / 3));
  EXPECT_NE(middle.name.find("[segment 2]"), std::string::npos) << middle.name;
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"m2"};
  o.cross_validate_weighting = true;
  try {
    FitEquationError(s.model, s.set, s.values, {Simulated("excite_ideal")}, o);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "cross_validate_weighting");
  }
  // Three segments of a noise-free log: either weighting recovers m2; the choice is reported.
  const FitResult r = FitEquationError(s.model, s.set, s.values, {log}, o);
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
  EXPECT_EQ(r.cv_folds, 3);
  EXPECT_TRUE(std::isfinite(r.cv_weighted) && std::isfinite(r.cv_unweighted));
  EXPECT_EQ(r.weighted, r.cv_weighted < r.cv_unweighted);
  EXPECT_NEAR(r.estimate[0], 1.0, 1e-3);
  EXPECT_NE(r.Report().find("row weighting by cross-validation over 3 segments"),
            std::string::npos);
}

// The fit's memory is estimated from the samples before any row is made: 32 bytes per regressor
// entry (raw, filtered, workspace) on n (p + 1) columns per sample, plus 2n state columns for
// output error. Five real recordings (24 938 samples, 2 joints, 11 combinations) take 19 MB;
// a log of 10^8 samples is refused unless allowed.
TEST(FitSize, EstimatedBeforeAnyRowAndRefusedAboveTheLimit) {
  EXPECT_DOUBLE_EQ(experiments::FitMemoryEstimate(24938, 2, 11, false), 32.0 * 24938 * 2 * 12);
  EXPECT_DOUBLE_EQ(experiments::FitMemoryEstimate(1000, 2, 11, true), 32.0 * 1000 * 2 * 16);
  EXPECT_NO_THROW(experiments::CheckFitSize(24938, 2, 11, true, false));
  try {
    experiments::CheckFitSize(100000000, 2, 11, false, false);
    ADD_FAILURE() << "10^8 samples accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "logs");
    EXPECT_NE(std::string(e.what()).find("--allow-large"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(experiments::CheckFitSize(100000000, 2, 11, false, true));
  // Time: output error at about 1.9 ms a sample (bench_fit's five recordings: 46.5 s for
  // 24 938 samples) passes those recordings and refuses 10⁷ samples (about 5 h).
  EXPECT_NEAR(experiments::FitSecondsEstimate(24938, 2, true), 46.5, 2.0);
  EXPECT_NO_THROW(experiments::CheckFitSize(24938, 2, 11, true, false));
  try {
    experiments::CheckFitSize(10000000, 2, 11, true, false);
    ADD_FAILURE() << "a five-hour output-error fit accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("estimated"), std::string::npos) << e.what();
  }
}

TEST(ZeroPhaseLowPass, PassesSlowSignalsWithoutLag) {
  const int N = 2000;
  const double T = 0.002;
  Eigen::VectorXd x(N);
  for (int k = 0; k < N; ++k) x[k] = std::sin(2 * M_PI * 1.0 * k * T);
  const Eigen::VectorXd y = ZeroPhaseLowPass(x, 30.0, T);
  EXPECT_LT((y - x).segment(100, N - 200).cwiseAbs().maxCoeff(), 1e-4);  // no phase lag
  for (int k = 0; k < N; ++k) x[k] = std::sin(2 * M_PI * 120.0 * k * T);
  EXPECT_LT(ZeroPhaseLowPass(x, 10.0, T).segment(100, N - 200).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace passivearm::identification

#include "passivearm/identification/output_error.hpp"

namespace passivearm::identification {
namespace {

TEST(OutputError, NoiseFreeLogToHighAccuracyFromTheEquationErrorStart) {
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  const std::vector<IdentificationLog> logs = {Simulated("excite_ideal")};
  const FitResult ee = FitEquationError(s.model, s.set, s.values, logs, o);
  ASSERT_EQ(ee.status, FitStatus::kOk);
  const FitResult oe = FitOutputError(s.model, s.set, ee.full, logs, o, OutputErrorOptions{});
  ASSERT_EQ(oe.status, FitStatus::kOk) << oe.message;
  EXPECT_NEAR(oe.estimate[0] / 1.0, 1.0, 1e-6);
  EXPECT_NEAR(oe.estimate[1] / 2.2, 1.0, 1e-6);
  EXPECT_NEAR(oe.estimate[2] / 0.24, 1.0, 1e-6);
}

}  // namespace
}  // namespace passivearm::identification

namespace passivearm::identification {
namespace {

// The m2, D1, J_M fit of an excite_realistic log (the realistic encoders' quantisation) with
// 0.05 N m of Gaussian noise added to the logged torque.
FitResult FitRealistic(std::uint64_t seed, std::uint64_t noise_seed) {
  const PaperSet s;
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/excite_realistic.yaml");
  lc.config.seed = seed;
  experiments::Experiment e(lc.config, lc.source);
  Recording rec;
  EXPECT_EQ(e.Run(rec).status, RunStatus::kOk);
  IdentificationLog log = experiments::ToIdentificationLog(rec, "excite_realistic");
  Random rng(noise_seed);
  for (Eigen::Index k = 0; k < log.tau.rows(); ++k) log.tau(k, 0) += 0.05 * rng.Normal();
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  return FitEquationError(s.model, s.set, s.values, {log}, o);
}

TEST(EquationError, TheRealisticLogReallyHasQuantisedEncoders) {
  // The accuracy claims below are about quantised encoders: 10000 counts per turn on joint 2.
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/excite_realistic.yaml");
  experiments::Experiment e(lc.config, lc.source);
  Recording rec;
  ASSERT_EQ(e.Run(rec).status, RunStatus::kOk);
  const double count = 2 * M_PI / 10000;
  int off_grid = 0;
  for (Eigen::Index k = 0; k < rec.measured_q.rows(); ++k) {
    const double c = rec.measured_q(k, 1) / count;
    off_grid += std::abs(c - std::round(c)) > 1e-6;
  }
  EXPECT_EQ(off_grid, 0);
  EXPECT_GT((rec.measured_q.col(1) - rec.state_q.col(1)).cwiseAbs().maxCoeff(), 0.2 * count);
}

TEST(EquationError, RealisticEncodersAndLoggedTorqueNoise) {
  for (int seed = 1; seed <= 5; ++seed) {
    const FitResult r = FitRealistic(seed, 100 + seed);
    ASSERT_EQ(r.status, FitStatus::kOk);
    // The base parameters (m2, D1, J_M + m1 L²/3 with m1 fixed) within 2%.
    EXPECT_NEAR(r.estimate[0], 1.0, 0.02) << "seed " << seed;
    EXPECT_NEAR(r.estimate[1], 2.2, 0.044) << "seed " << seed;
    EXPECT_NEAR(r.estimate[2], 0.24, 0.0048) << "seed " << seed;
  }
}

TEST(EquationError, StandardDeviationsAreCalibratedOver50Seeds) {
  // The share of estimates within ±2σ of the truth lies between 85% and 99% for every
  // parameter (a Gaussian gives 95%).
  const double truth[3] = {1.0, 2.2, 0.24};
  int inside[3] = {0, 0, 0};
  const int runs = 50;
  double worst[3] = {0, 0, 0};
  for (int seed = 1; seed <= runs; ++seed) {
    const FitResult r = FitRealistic(seed, 1000 + seed);
    ASSERT_EQ(r.status, FitStatus::kOk);
    for (int k = 0; k < 3; ++k) {
      inside[k] += std::abs(r.estimate[k] - truth[k]) <= 2 * r.stddev[k];
      worst[k] = std::max(worst[k], std::abs(r.estimate[k] / truth[k] - 1.0));
      EXPECT_LT(std::abs(r.estimate[k] / truth[k] - 1.0), 0.02) << "seed " << seed << " k " << k;
    }
  }
  // The numbers docs/identification.md quotes.
  std::printf(
      "realistic encoders, 50 seeds: worst |error| m2 %.2f%%, D1 %.2f%%, JM1 %.2f%%; "
      "within 2 sigma %d, %d, %d of %d\n",
      100 * worst[0], 100 * worst[1], 100 * worst[2], inside[0], inside[1], inside[2], runs);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(inside[k], 0.85 * runs) << "parameter " << k;
    EXPECT_LE(inside[k], 0.99 * runs) << "parameter " << k;
  }
}

}  // namespace
}  // namespace passivearm::identification

namespace passivearm::identification {
namespace {

TEST(EquationError, StandardSetGivesTheBaseCombinations) {
  // All 14 standard entries free: m1, mx1, my1 have no effect, J_M + I1o + m2 L² is one
  // combination, and the fit reports the base values (the paper's arm: 0.24 + 0.06 + 0.09).
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization set = StandardSet(2);
  EquationErrorOptions o;
  o.free = set.names;
  const FitResult r =
      FitEquationError(model, set, Eigen::VectorXd(model.theta()), {Simulated("excite_ideal")}, o);
  EXPECT_EQ(r.status, FitStatus::kNotIdentifiable);  // the split is not, the combinations are
  bool found = false;
  for (size_t k = 0; k < r.identifiability.base.size(); ++k) {
    const auto& terms = r.identifiability.base[k].terms;
    double jm = 0, i1 = 0, m2 = 0;
    for (const auto& [name, c] : terms) {
      if (name == "JM1") jm = c;
      if (name == "I1") i1 = c;
      if (name == "m2") m2 = c;
    }
    if (terms.size() == 3 && jm != 0 && i1 != 0 && m2 != 0) {
      found = true;
      const double lead = terms[0].second;  // combination = lead-normalised
      const double truth = (jm * 0.24 + i1 * 2.0 * 0.09 / 3.0 + m2 * 1.0) / lead;
      EXPECT_NEAR(r.combination_value[k] / lead / truth, 1.0, 1e-3);
    }
  }
  EXPECT_TRUE(found);
}

// The relative std keeps two significant digits when small, one decimal when large.
TEST(FitReport, RelativeStdIsReadableAtEveryScale) {
  FitResult r;
  r.status = FitStatus::kOk;
  r.names = {"mt", "D1"};
  r.estimate = Eigen::Vector2d(0.5, 1.0);
  r.stddev = Eigen::Vector2d(1.18e-5, 1.5);
  r.correlation = Eigen::Matrix2d::Identity();
  const std::string report = r.Report();
  EXPECT_NE(report.find("mt     = 0.5 +- 1.18e-05 (0.0024%)"), std::string::npos) << report;
  EXPECT_NE(report.find("D1     = 1 +- 1.5 (150.0%)"), std::string::npos) << report;
}

}  // namespace
}  // namespace passivearm::identification
