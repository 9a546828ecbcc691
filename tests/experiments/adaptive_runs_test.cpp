// The adaptive law in closed loop on the simulated arm, built from the shipped configs.
#include <gtest/gtest.h>

#include <cmath>

#include "passivearm/adaptive/adaptive_controller.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"

namespace passivearm::experiments {
namespace {

ExperimentConfig Config(const std::string& name) {
  return LoadExperimentFile(DefaultConfigsDir() + "/" + name + ".yaml").config;
}

// A run's record with its adaptation series and the truth they are judged against.
struct AdaptiveRun : Recording {
  RowMatrix estimate;
  Eigen::VectorXd trace, excitation, truth;
};

AdaptiveRun Simulate(const ExperimentConfig& c, std::string* status = nullptr) {
  SourceMap source;
  Experiment e(c, source);
  AdaptiveRun run;
  const LoopResult r = e.Run(run);
  if (status) {
    *status = ToString(r.status);
  } else {
    EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
  }
  if (const RecordedSeries* s = run.FindSeries(kAdaptationEstimate)) {
    run.estimate = s->values;
    run.trace = run.FindSeries(kAdaptationTrace)->values.col(0);
    run.excitation = run.FindSeries(kAdaptationExcitation)->values.col(0);
  }
  run.truth = e.adaptation().values;
  return run;
}

// Largest relative error of the estimate at sample k.
double Error(const AdaptiveRun& rec, int k) {
  return (rec.estimate.row(k).transpose() - rec.truth)
      .cwiseQuotient(rec.truth)
      .cwiseAbs()
      .maxCoeff();
}

TEST(AdaptiveControl, PersistentExcitationReachesTheTruthWithin1PercentIn5Seconds) {
  // Model 30% off in m2, J_M and D1 (the base parameters with m1 held), noise-free sensors.
  for (const std::string estimator : {"rls", "gradient"}) {
    ExperimentConfig c = Config("adaptive_param_error");
    c.controller.adaptation.estimator = estimator;
    if (estimator == "gradient") c.controller.adaptation.gain = 100.0;
    const AdaptiveRun rec = Simulate(c);
    ASSERT_EQ(rec.estimate.cols(), 3);
    EXPECT_GT(Error(rec, 0), 0.29);
    const int k5 = static_cast<int>(5.0 / c.sample_time);
    if (estimator == "rls") {
      EXPECT_LT(Error(rec, k5), 0.01) << estimator;
    } else {
      // The gradient law is far slower along the weakly excited m2 / J_M combination (it is not
      // held to the 5 s target), but with exact rows its normalised error ‖(π̂ − π) / s‖ is a
      // Lyapunov function: it never increases.
      const Eigen::Vector3d scale(1.3, 0.168, 2.86);
      double last = INFINITY, first = NAN;
      for (int k = 0; k < rec.size; ++k) {
        const double e = (rec.estimate.row(k).transpose() - rec.truth).cwiseQuotient(scale).norm();
        ASSERT_LE(e, last + 1e-6) << "t = " << rec.time[k];
        if (k == 0) first = e;
        last = e;
      }
      EXPECT_LT(last, 0.9 * first);
    }
  }
}

TEST(AdaptiveControl, JointSpaceLawAdaptsToo) {
  // The joint-space law (eq. 6) on ψ = q2 following a smooth oscillation, model 30% off.
  ExperimentConfig c = Config("adaptive_param_error");
  c.controller.type = "joint_space";
  c.controller.controlled = {"q2"};
  c.reference[0] = ProfileConfig{};
  c.reference[0].type = "sinusoid";
  c.reference[0].amplitude = 0.1;
  c.reference[0].frequency = 0.5;
  const AdaptiveRun rec = Simulate(c);
  EXPECT_LT(Error(rec, rec.size - 1), 0.01);
  ExperimentConfig fixed = c;
  fixed.controller.adaptation = AdaptationConfig{};
  const AdaptiveRun f = Simulate(fixed);
  // The adaptive law tracks ψ better than the fixed wrong model.
  auto rms = [](const Recording& r) {
    return std::sqrt((r.ref_p.col(0) - r.p.col(1)).squaredNorm() / r.size);
  };
  EXPECT_LT(rms(rec), rms(f));
}

TEST(AdaptiveControl, TipLoadFromTheStartIsLearnt) {
  const AdaptiveRun rec = Simulate(Config("adaptive_tipload_start"));
  EXPECT_NEAR(rec.truth[0], 0.5, 1e-15);
  EXPECT_LT(Error(rec, static_cast<int>(2.0 / 0.002)), 0.01);
}

TEST(AdaptiveControl, PoorExcitationNeitherDriftsNorWindsUp) {
  // The arm held at rest with quantised encoders and a filtered-difference velocity: the rows
  // carry only count flicker, the gate keeps the estimator still, and the covariance does not
  // grow. (Without the gate the flicker would move the estimates.)
  for (const double threshold : {0.01, 0.0}) {
    ExperimentConfig c = Config("adaptive_param_error");
    c.reference[0] = ProfileConfig{};
    c.reference[0].type = "step";
    c.reference[0].goal = 0.0;  // y stays where it starts
    c.sensors.encoder_counts = {400000, 10000};
    c.sensors.position_noise = {2e-6, 2e-6};
    c.sensors.velocity = SensorOptions::Velocity::kFilteredDifference;
    c.sensors.velocity_cutoff = 20;
    c.controller.adaptation.excitation_threshold = threshold;
    std::string status;
    const AdaptiveRun rec = Simulate(c, &status);
    // Without the gate the wandering model may even drive the law into a dynamic singularity.
    if (threshold > 0) {
      EXPECT_EQ(status, "ok");
    }
    const int end = rec.size - 1;
    const double moved = (rec.estimate.row(end) - rec.estimate.row(0))
                             .cwiseQuotient(rec.estimate.row(0))
                             .cwiseAbs()
                             .maxCoeff();
    if (threshold > 0) {
      EXPECT_LT(rec.excitation.maxCoeff(), threshold);
      EXPECT_EQ(moved, 0.0);
      EXPECT_EQ(rec.trace[end], rec.trace[0]);
    } else {
      EXPECT_GT(moved, 1e-3);  // the gate is what holds them
    }
    EXPECT_LE(rec.trace.maxCoeff(), 3 * c.controller.adaptation.initial_covariance);
    for (int k = 0; k < rec.size; ++k) ASSERT_GE(rec.estimate.row(k).minCoeff(), 0.0);
  }
}

TEST(AdaptiveControl, NeverNaNAndTheTorqueLimitHolds) {
  ExperimentConfig c = Config("adaptive_param_error");
  c.controller.feedback.torque_limit = {0.5};
  c.controller.adaptation.initial_covariance = 1e9;  // aggressive start
  const AdaptiveRun rec = Simulate(c);
  EXPECT_TRUE(rec.tau.allFinite());
  EXPECT_TRUE(rec.estimate.allFinite());
  EXPECT_LE(rec.tau.cwiseAbs().maxCoeff(), 0.5);
}

TEST(AdaptiveControl, SwitchedOffItEqualsTheFixedModelRunBitForBit) {
  ExperimentConfig fixed = Config("adaptive_param_error");
  fixed.controller.adaptation = AdaptationConfig{};  // no adaptation at all
  ExperimentConfig off = Config("adaptive_param_error");
  off.controller.adaptation.estimator = "off";
  const AdaptiveRun a = Simulate(fixed), b = Simulate(off);
  ASSERT_EQ(a.size, b.size);
  EXPECT_TRUE(b.estimate.size() > 0);
  for (const auto& [x, y] :
       {std::pair{&a.state_q, &b.state_q}, std::pair{&a.state_qd, &b.state_qd},
        std::pair{&a.measured_q, &b.measured_q}, std::pair{&a.measured_qd, &b.measured_qd},
        std::pair{&a.tau, &b.tau}, std::pair{&a.tau_applied, &b.tau_applied}}) {
    EXPECT_TRUE((*x).cwiseEqual(*y).all());
  }
  EXPECT_TRUE(a.brake.cwiseEqual(b.brake).all());
  // And adapting does change the run (the comparison can fail).
  const AdaptiveRun adapted = Simulate(Config("adaptive_param_error"));
  EXPECT_FALSE(adapted.tau.cwiseEqual(a.tau).all());
}

TEST(AdaptiveControl, BrakedPhasesLeaveThePassiveRowsOut) {
  // Open-loop excitation with brake cycles on the passive joint (excite_ideal), adaptation of
  // m2, J_M, D1 from a 30% error: the held joint's rows would be wrong (the brake's torque is
  // unknown); with them left out the estimates still reach the truth.
  ExperimentConfig c = Config("excite_ideal");
  c.controller.model = c.robot;
  auto& links = c.controller.model->chain.links;
  links[1].mass = 1.3;
  c.controller.model->chain.joints[0].rotor_inertia = 0.168;
  c.controller.model->chain.joints[0].viscous = 2.86;
  c.controller.adaptation.estimator = "rls";
  c.controller.adaptation.parameters = {"m2", "JM1", "D1"};
  const AdaptiveRun rec = Simulate(c);
  EXPECT_LT(Error(rec, rec.size - 1), 0.01);
}

TEST(AdaptiveControl, BadAdaptationConfigNamesTheKey) {
  const std::string base = R"(name: bad
robot: {preset: paper_arm}
controller:
  type: operational
  adaptation: {estimator: rls, parameters: [m9]}
reference: [{type: step, final: 0.05}]
initial: {tip: [0.4, 0.0]}
)";
  const auto load = [](const std::string& text) {
    const LoadedConfig lc = LoadExperimentText(text, "bad.yaml", ".");
    Experiment e(lc.config, lc.source);
  };
  try {
    load(base);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("controller.adaptation.parameters"), std::string::npos)
        << e.what();
  }
  std::string unknown = base;
  unknown.replace(unknown.find("parameters: [m9]"), 16, "parameters: [m2], forgeting: 0.9");
  EXPECT_THROW(load(unknown), InvalidInput);
  std::string bound = base;
  bound.replace(bound.find("parameters: [m9]"), 16, "parameters: [m2], lower: {m3: 0}");
  EXPECT_THROW(load(bound), InvalidInput);
}

}  // namespace
}  // namespace passivearm::experiments
