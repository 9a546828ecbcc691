// Identification beyond the paper's arm: a vertical, fully actuated arm with friction on every
// joint, torque offsets, a torque-to-position delay and encoder offsets; held-back validation.
#include <gtest/gtest.h>

#include "passivearm/identification/equation_error.hpp"
#include "simulated_log.hpp"

namespace passivearm::identification {
namespace {

using passivearm::testing::SimulatedLog;

// The arm of experiments/configs/excite_vertical.yaml.
ChainDescription VerticalArm() {
  ChainDescription d = UniformChain({true, true});
  d.links[0].mass = 2.0;
  d.links[1].mass = 1.0;
  d.joints[0] = {true, 0.05, 0.8, 0.3, std::nullopt};
  d.joints[1] = {true, 0.01, 0.2, 0.1, std::nullopt};
  d.gravity = Vector2(0.0, -9.81);
  d.coulomb_smoothing_velocity = 0.01;
  return d;
}

const std::vector<std::string> kRodFree = {"m1", "m2", "JM1", "JM2", "D1", "D2", "C1", "C2"};

struct VerticalFit {
  ChainDescription truth = VerticalArm();
  Model model = Model::FromDescription(truth);
  Parametrization rod = RodStructuredSet(model);
  Eigen::VectorXd values = RodParametersOf(truth);
  // Every fitted entry starts 30% off.
  Eigen::VectorXd Start() const {
    Eigen::VectorXd s = values;
    for (const auto& name : kRodFree) s[rod.IndexOf(name)] *= 1.3;
    return s;
  }
};

void ExpectRodTruth(const VerticalFit& v, const FitResult& r, double tolerance) {
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message << "\n" << r.Report();
  for (size_t k = 0; k < kRodFree.size(); ++k) {
    const double truth = v.values[v.rod.IndexOf(kRodFree[k])];
    EXPECT_NEAR(r.estimate[k] / truth, 1.0, tolerance) << kRodFree[k];
  }
}

TEST(GeneralArm, VerticalFullyActuatedArmWithFrictionOnEveryJoint) {
  // Gravity separates m1 from J_M1 (the paper's horizontal arm cannot): all eight rod entries.
  const VerticalFit v;
  EquationErrorOptions o;
  o.free = kRodFree;
  const FitResult r =
      FitEquationError(v.model, v.rod, v.Start(), {SimulatedLog("excite_vertical")}, o);
  EXPECT_EQ(r.identifiability.rank, 8);
  ExpectRodTruth(v, r, 5e-3);
}

TEST(GeneralArm, TorqueOffsetsAreEstimated) {
  const VerticalFit v;
  IdentificationLog log = SimulatedLog("excite_vertical");
  log.tau.col(0).array() += 0.15;  // a current-sensor bias on each drive
  log.tau.col(1).array() -= 0.05;
  EquationErrorOptions o;
  o.free = kRodFree;
  const FitResult biased = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  o.torque_offset = true;
  const FitResult r = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  ASSERT_EQ(r.names.size(), kRodFree.size() + 2);
  EXPECT_EQ(r.names[8], "tau0_1");
  ExpectRodTruth(v, r, 5e-3);
  EXPECT_NEAR(r.torque_offset[0], 0.15, 2e-3);
  EXPECT_NEAR(r.torque_offset[1], -0.05, 2e-3);
  // Without the offsets the same log is visibly biased.
  EXPECT_GT(std::abs(biased.estimate[6] / 0.3 - 1.0), 0.05);  // C1
}

TEST(GeneralArm, StandardSetBaseCombinationsOfTheVerticalArm) {
  // All 14 standard entries and both offsets free: the reduction finds the base set, and each
  // combination's value equals the same combination of the true θ.
  const VerticalFit v;
  const Parametrization set = StandardSet(2);
  EquationErrorOptions o;
  o.free = set.names;
  o.torque_offset = true;
  const Eigen::VectorXd theta = v.model.theta();
  const FitResult r = FitEquationError(v.model, set, theta, {SimulatedLog("excite_vertical")}, o);
  // 16 unknowns, rank 13: m1 has no effect; m2 folds into I1 + JM1 + L1² m2 and mx1 + L1 m2;
  // the others (mx1', my1, I1', mx2, my2, I2, JM2, D1, D2, C1, C2, tau0_1, tau0_2) are base.
  EXPECT_EQ(r.identifiability.rank, 13) << r.Report();
  ASSERT_EQ(r.identifiability.base.size(), r.combination_value.size());
  for (size_t k = 0; k < r.identifiability.base.size(); ++k) {
    double truth = 0.0;
    for (const auto& [name, c] : r.identifiability.base[k].terms) {
      const int i = set.IndexOf(name);
      truth += c * (i >= 0 ? theta[i] : 0.0);  // offsets are zero in this log
    }
    EXPECT_NEAR(r.combination_value[k], truth, 5e-3 * std::max(0.2, std::abs(truth)))
        << r.identifiability.base[k].ToString();
  }
}

TEST(GeneralArm, DelayBetweenTorqueAndPositionIsEstimated) {
  // The actuator's one-sample computation delay: the torque logged at t_k acts at t_{k+1}.
  const VerticalFit v;
  const IdentificationLog log =
      SimulatedLog("excite_vertical", [](auto& c) { c.actuator.delay = true; });
  EquationErrorOptions o;
  o.free = kRodFree;
  const FitResult ignored = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  o.estimate_delay = true;
  const FitResult r = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  ASSERT_EQ(r.estimated.names.size(), 1u);
  EXPECT_NEAR(r.estimated.value[0], 0.002, 2e-5);
  EXPECT_NEAR(r.corrections.delay, 0.002, 2e-5);
  ExpectRodTruth(v, r, 5e-3);
  EXPECT_GT(std::abs(ignored.estimate[4] / 0.8 - 1.0), 5e-3);  // D1 off without the delay
}

TEST(GeneralArm, EncoderOffsetsAreEstimatedInTheRodSet) {
  const VerticalFit v;
  IdentificationLog log = SimulatedLog("excite_vertical");
  log.q.col(0).array() += 0.02;  // the encoders' zero is off
  log.q.col(1).array() -= 0.01;
  EquationErrorOptions o;
  o.free = kRodFree;
  o.estimate_encoder_offset = {0, 1};
  const FitResult r = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  EXPECT_TRUE(r.estimated.identifiable);
  EXPECT_NEAR(r.estimated.value[0], 0.02, 2e-4);
  EXPECT_NEAR(r.estimated.value[1], -0.01, 2e-4);
  ExpectRodTruth(v, r, 5e-3);
}

// The fitting model's Coulomb smoothing velocity 5x the arm's (0.05 vs 0.01 rad/s): with it
// fixed the friction entries are biased; fitted, v_s comes back near 0.01 and the rod entries
// to the tolerance of the other tests.
TEST(GeneralArm, CoulombSmoothingVelocityIsEstimated) {
  VerticalFit v;
  ChainDescription wrong = v.truth;
  wrong.coulomb_smoothing_velocity = 0.05;
  v.model = Model::FromDescription(wrong);
  const IdentificationLog log = SimulatedLog("excite_vertical");
  EquationErrorOptions o;
  o.free = kRodFree;
  const FitResult fixed = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  o.estimate_coulomb_smoothing = true;
  const FitResult r = FitEquationError(v.model, v.rod, v.Start(), {log}, o);
  ASSERT_EQ(r.estimated.names, std::vector<std::string>{"coulomb_smoothing_velocity"});
  EXPECT_TRUE(r.estimated.identifiable);
  EXPECT_NEAR(r.corrections.coulomb_smoothing_velocity / 0.01, 1.0, 0.1);  // measured -5%
  EXPECT_EQ(r.estimated.value[0], r.corrections.coulomb_smoothing_velocity);
  ExpectRodTruth(v, r, 5e-3);
  EXPECT_GT(std::abs(fixed.estimate[7] / 0.1 - 1.0), 5e-3);  // C2 off with v_s fixed wrong
}

TEST(Validation, HeldBackTorquePredictionHasTheKnownError) {
  // The paper's arm (no Coulomb friction). The true model predicts a held-back noise-free log
  // almost perfectly; a model whose D1 is 0.5 N m s/rad too high is off by 0.5 q̇1 exactly, so
  // its RMS is 0.5 RMS(q̇1) over the samples used — computed here from the simulator's true
  // velocities at those samples' times, independently of the fit's filtering.
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization rod = RodStructuredSet(model);
  const Eigen::VectorXd truth = RodParametersOf(PaperArm());
  experiments::LoadedConfig lc =
      experiments::LoadExperimentFile(experiments::DefaultConfigsDir() + "/excite_ideal.yaml");
  experiments::Experiment e(lc.config, lc.source);
  Recording rec;
  ASSERT_EQ(e.Run(rec).status, RunStatus::kOk);
  const IdentificationLog log = experiments::ToIdentificationLog(rec, "excite_ideal");
  const auto [train, test] = SplitAtTime(log, 5.0);
  EXPECT_LT(train.time[train.time.size() - 1], 5.0);
  EXPECT_GE(test.time[0], 5.0);
  EXPECT_EQ(train.time.size() + test.time.size(), log.time.size());
  const FilterOptions filter;
  const TorquePrediction good = PredictTorque(model, rod, truth, {}, {test}, filter, {});
  ASSERT_EQ(good.joints, std::vector<std::string>{"tau1"});  // only the active joint
  EXPECT_LT(good.nrms[0], 1e-3);
  const TorquePrediction zero = PredictTorque(model, rod, 0 * truth, {}, {test}, filter, {});
  EXPECT_NEAR(zero.nrms[0], 1.0, 1e-12);  // predicting zero: NRMS = 1 by definition
  Eigen::VectorXd off = truth;
  off[rod.IndexOf("D1")] += 0.5;
  const TorquePrediction bad = PredictTorque(model, rod, off, {}, {test}, filter, {});
  // Before the parallel filter the error is 0.5 q̇1 on every row: compare with the simulator's
  // true velocity at the rows' times (the midpoints of the held torque's intervals).
  const RegressionRows rows = BuildRegressionRows(model, StandardSet(2), {test}, filter, {}, false);
  double s = 0;
  int count = 0;
  for (int r = 0; r < rows.rows(); ++r) {
    const Eigen::Index k =
        std::llround((rows.time[r] - 0.001) / 0.002);  // midpoint of [t_k, t_k+1]
    const double qd = 0.5 * (rec.state_qd(k, 0) + rec.state_qd(k + 1, 0));
    s += qd * qd;
    ++count;
  }
  ASSERT_EQ(count, bad.count[0]);
  EXPECT_NEAR(bad.raw_rms[0] / (0.5 * std::sqrt(s / count)), 1.0, 2e-3);
  // Through the filter the error is smaller (the filter removes nothing of a 0.2-3.3 Hz signal,
  // but q̇1 of this log has content above 8 Hz at the brake switches): at most the raw one.
  EXPECT_LE(bad.rms[0], bad.raw_rms[0] * 1.001);
  // A constant offset of 0.2 N m gives that RMS (on top of the true model's ~0).
  const TorquePrediction shifted =
      PredictTorque(model, rod, truth, Eigen::Vector2d(0.2, 0), {test}, filter, {});
  EXPECT_NEAR(shifted.rms[0], 0.2, 1e-3);
}

}  // namespace
}  // namespace passivearm::identification
