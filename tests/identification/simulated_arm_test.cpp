// Identification on logs made here with core's simulator alone (no config, no file): the paper's
// arm driven open loop by a multi-sine torque with brake ON/OFF phases, ideal sensors. The
// truth is the arm the log came from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "passivearm/control/excitation.hpp"
#include "passivearm/identification/equation_error.hpp"
#include "passivearm/identification/output_error.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/sim/digital_loop.hpp"

namespace passivearm::identification {
namespace {

// `phases`: the passive brakes' schedule (on the paper's arm joint 2 braked while the mask is
// 0b10); `passive`: the mask of the arm's passive joints.
IdentificationLog ExcitationLog(const std::vector<BrakePhase>& phases, double duration,
                                const ChainDescription& description = PaperArm(),
                                JointMask passive = 0b10,
                                const std::vector<double>& amplitude = {1.5}) {
  const Model arm = Model::FromDescription(description);
  const int n = arm.dof();
  ExcitationController::Options eo;
  eo.amplitude = amplitude;
  eo.frequencies = {0.2, 0.45, 0.8, 1.3, 2.1, 3.3};
  ExcitationController law(arm, eo);
  BrakeSchedule brakes(phases, passive);
  Vector q0 = Vector::Zero(n);
  for (int i = 1; i < n; ++i) q0[i] = 1.0 / i;
  Plant plant(arm, PlantOptions{}, 0.0, q0, Vector::Zero(n), brakes.EngagedAt(0.0));
  Sensors sensors(n, SensorOptions{}, 0.002);
  Actuator actuator(n, ActuatorOptions{});
  const OperationalCoordinates coordinates = OperationalCoordinates::Cartesian(arm);
  LoopParts parts;
  parts.plant = &plant;
  parts.sensors = &sensors;
  parts.actuator = &actuator;
  parts.released = &law;
  parts.coordinates = &coordinates;
  parts.num_controlled = 1;
  parts.brakes = brakes;
  LoopOptions lo;
  lo.duration = duration;
  Recording rec;
  EXPECT_EQ(DigitalLoop(lo, std::move(parts)).Run(rec).status, RunStatus::kOk);
  IdentificationLog log;
  log.name = "simulated";
  log.time = rec.time;
  log.q = rec.measured_q;
  log.tau = rec.tau;
  log.brake = rec.brake;
  return log;
}

// White angle noise of standard deviation `sigma` on every joint, sample by sample (the order
// fixes the draws of a seed).
void AddAngleNoise(IdentificationLog& log, double sigma, std::uint64_t seed) {
  Random rng(seed);
  for (int k = 0; k < log.q.rows(); ++k) {
    for (int i = 0; i < log.q.cols(); ++i) log.q(k, i) += sigma * rng.Normal();
  }
}

const std::vector<BrakePhase> kOnOff = {{0.0, 0b10}, {2.0, 0}, {4.0, 0b10}, {6.0, 0}, {8.0, 0b10}};

struct PaperSet {
  Model model = Model::FromDescription(PaperArm());
  Parametrization set = RodStructuredSet(model);
  Eigen::VectorXd values = RodParametersOf(PaperArm());
  Eigen::VectorXd Start() const {  // the fitted entries well off the truth
    Eigen::VectorXd start = values;
    start[set.IndexOf("m2")] = 1.4;
    start[set.IndexOf("D1")] = 1.0;
    start[set.IndexOf("JM1")] = 0.3;
    return start;
  }
};

TEST(SimulatedArm, EquationThenOutputErrorRecoverTheArm) {
  const PaperSet s;
  const std::vector<IdentificationLog> logs = {ExcitationLog(kOnOff, 10.0)};
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  const FitResult ee = FitEquationError(s.model, s.set, s.Start(), logs, o);
  ASSERT_EQ(ee.status, FitStatus::kOk) << ee.message;
  const double truth[3] = {1.0, 2.2, 0.24};  // m2, D1, JM1 (docs/equations.md, Table 1)
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ee.estimate[k] / truth[k], 1.0, 1e-4) << k;
  EXPECT_EQ(ee.identifiability.rank, 3);
  // Simulating the arm (no differentiated signals) takes the last of the filter's bias away.
  const FitResult oe = FitOutputError(s.model, s.set, ee.full, logs, o, OutputErrorOptions{});
  ASSERT_EQ(oe.status, FitStatus::kOk) << oe.message;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(oe.estimate[k] / truth[k], 1.0, 1e-6) << k;
}

// The Schur complement against Ceres' dense QR of the whole Jacobian (the independent
// reference): on a noisy 4 s log from a start well off the truth, so that the steps are large
// and the minimum is not the truth, both solvers reach the same minimum. The Schur path solves
// normal equations (the condition number squared) where QR works on the Jacobian itself, so
// the last digits of each step differ: measured, 1e-5 of a standard deviation at most (5e-8
// relative on m2), the same five iterations and final cost. Each window adds four columns to
// the dense system, and its time grows as their cube (bench_fit, dense_qr_over_ours).
TEST(SimulatedArm, OutputErrorsSchurComplementReachesTheDenseQrsMinimum) {
  const PaperSet s;
  IdentificationLog log = ExcitationLog(kOnOff, 4.0);
  AddAngleNoise(log, 1e-4, 5);
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  const Eigen::VectorXd start = s.Start();  // from the start itself, not equation error's
  OutputErrorOptions schur, dense;
  dense.linear_solver = OutputErrorSolver::kDenseQr;
  const FitResult a = FitOutputError(s.model, s.set, start, {log}, o, schur);
  const FitResult b = FitOutputError(s.model, s.set, start, {log}, o, dense);
  ASSERT_EQ(a.status, FitStatus::kOk) << a.message;
  ASSERT_EQ(b.status, FitStatus::kOk) << b.message;
  const double truth[3] = {1.0, 2.2, 0.24};
  for (int k = 0; k < 3; ++k) {
    const double fitted = start[s.set.IndexOf(o.free[k])];
    EXPECT_GT(std::abs(a.estimate[k] / fitted - 1.0), 0.1) << k;  // a long way from the start
    EXPECT_GT(std::abs(a.estimate[k] - truth[k]), 0.1 * a.stddev[k]) << k;  // not the truth
    EXPECT_LT(std::abs(a.estimate[k] - b.estimate[k]), 1e-4 * a.stddev[k]) << k;
    EXPECT_NEAR(a.stddev[k] / b.stddev[k], 1.0, 1e-4) << k;
  }
  EXPECT_NEAR(a.residual_rms.at("angle") / b.residual_rms.at("angle"), 1.0, 1e-9);
  EXPECT_EQ(a.solver_message, b.solver_message);  // iterations, initial and final cost
  OutputErrorOptions bad;
  bad.linear_solver = static_cast<OutputErrorSolver>(7);
  EXPECT_THROW(FitOutputError(s.model, s.set, start, {log}, o, bad), InvalidInput);
}

// Angle noise of known correlation on a simulated log: white, where output error's variance
// needs no inflation, and a first-order autoregression x_k = 0.8 x_(k−1) + e_k (the variance
// factor of its mean is (1 + φ)/(1 − φ) = 9), where the estimates scatter about three times
// wider than uncorrelated residuals would say. Over seeds, the inflated standard deviations
// must cover the truth as a calibrated ±2σ does (95%), the uninflated ones far less often. The
// inflation comes from the residuals, from which each window's fitted initial state has taken
// the noise's slowest part, so it is biased low (about 6.6 against 9 here).
TEST(SimulatedArm, OutputErrorStandardDeviationsAllowForCorrelatedNoise) {
  const PaperSet s;
  const IdentificationLog clean = ExcitationLog(kOnOff, 6.0);
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  const FitResult ee = FitEquationError(s.model, s.set, s.Start(), {clean}, o);
  ASSERT_EQ(ee.status, FitStatus::kOk) << ee.message;
  const double truth[3] = {1.0, 2.2, 0.24};
  for (const double phi : {0.0, 0.8}) {
    int covered = 0, covered_uninflated = 0, total = 0;
    for (int seed = 1; seed <= 24; ++seed) {
      IdentificationLog log = clean;
      Random rng(seed);
      for (int i = 0; i < 2; ++i) {
        double previous = 0.0;
        for (int k = 0; k < log.q.rows(); ++k)
          log.q(k, i) += previous = phi * previous + 1e-5 * rng.Normal();
      }
      const FitResult oe = FitOutputError(s.model, s.set, ee.full, {log}, o, OutputErrorOptions{});
      ASSERT_EQ(oe.status, FitStatus::kOk) << oe.message;
      if (phi == 0.0) {
        EXPECT_LT(oe.inflation, 1.1) << seed;
      }
      for (int k = 0; k < 3; ++k) {
        const double error = std::abs(oe.estimate[k] - truth[k]);
        covered += error < 2.0 * oe.stddev[k];
        covered_uninflated += error < 2.0 * oe.stddev[k] / std::sqrt(oe.inflation);
        ++total;
      }
    }
    // 72 estimates: a calibrated ±2σ covers 95%, 80% is six of its binomial deviations below;
    // σ 2.6 times too small (the factor √6.6) covers about half.
    EXPECT_GE(covered, 0.8 * total) << "phi " << phi;
    if (phi > 0.0) {
      EXPECT_LE(covered_uninflated, 0.7 * total);
    }
    std::printf("phi %g: %d of %d within 2 sigma (%d uninflated)\n", phi, covered, total,
                covered_uninflated);
  }
}

// A prior on m2 meets the data as two Gaussians do: with the data's estimate θ ± σ and a prior
// μ ± τ, the posterior mean is (θ/σ² + μ/τ²) / (1/σ² + 1/τ²) and its variance 1 / (1/σ² + 1/τ²),
// whatever the angle noise's level (here 1e-5 rad; the prior is weighed by the residuals' own).
TEST(SimulatedArm, OutputErrorCombinesAPriorWithTheDataAsGaussiansDo) {
  const PaperSet s;
  IdentificationLog log = ExcitationLog(kOnOff, 10.0);
  AddAngleNoise(log, 1e-5, 21);
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  const FitResult ee = FitEquationError(s.model, s.set, s.Start(), {log}, o);
  ASSERT_EQ(ee.status, FitStatus::kOk) << ee.message;
  const FitResult data = FitOutputError(s.model, s.set, ee.full, {log}, o, OutputErrorOptions{});
  ASSERT_EQ(data.status, FitStatus::kOk) << data.message;
  const double theta = data.estimate[0], sigma = data.stddev[0];
  ASSERT_GT(sigma, 0.0);
  for (const double tau_over_sigma : {0.01, 1.0, 100.0}) {
    const double tau = tau_over_sigma * sigma, mu = theta + 3.0 * sigma;
    EquationErrorOptions with_prior = o;
    with_prior.priors["m2"] = {mu, tau};
    const FitResult post =
        FitOutputError(s.model, s.set, ee.full, {log}, with_prior, OutputErrorOptions{});
    ASSERT_EQ(post.status, FitStatus::kOk) << post.message;
    const double precision = 1.0 / (sigma * sigma) + 1.0 / (tau * tau);
    const double mean = (theta / (sigma * sigma) + mu / (tau * tau)) / precision;
    const double deviation = 1.0 / std::sqrt(precision);
    EXPECT_NEAR(post.estimate[0], mean, 0.1 * deviation) << "tau/sigma " << tau_over_sigma;
    EXPECT_NEAR(post.stddev[0] / deviation, 1.0, 0.1) << "tau/sigma " << tau_over_sigma;
  }
}

// The same on a three-joint chain (joints 1 and 2 active, joint 3 passive and braked in
// phases): the simulation's right-hand side takes the general articulated-body recursion there,
// not the two-joint closed form.
TEST(SimulatedArm, OutputErrorRecoversAThreeJointChain) {
  ChainDescription chain = UniformChain({true, true, false}, 1.0, 0.3);
  chain.joints[0].rotor_inertia = 0.2;
  chain.joints[0].viscous = 1.5;
  chain.joints[1].viscous = 0.4;
  chain.links[2].mass = 0.6;
  const Model model = Model::FromDescription(chain);
  const Parametrization set = RodStructuredSet(model);
  const Eigen::VectorXd truth = RodParametersOf(chain);
  const std::vector<IdentificationLog> logs = {ExcitationLog(
      {{0.0, 0b100}, {2.0, 0}, {4.0, 0b100}, {6.0, 0}}, 8.0, chain, 0b100, {1.2, 0.4})};
  EquationErrorOptions o;
  o.free = {"m3", "D1", "D2"};
  Eigen::VectorXd start = truth;
  for (const char* name : {"m3", "D1", "D2"}) start[set.IndexOf(name)] *= 1.3;
  const FitResult ee = FitEquationError(model, set, start, logs, o);
  ASSERT_EQ(ee.status, FitStatus::kOk) << ee.message;
  const FitResult oe = FitOutputError(model, set, ee.full, logs, o, OutputErrorOptions{});
  ASSERT_EQ(oe.status, FitStatus::kOk) << oe.message;
  for (int k = 0; k < 3; ++k) {
    const double value = truth[set.IndexOf(o.free[k])];
    EXPECT_NEAR(oe.estimate[k] / value, 1.0, 1e-6) << o.free[k];
  }
}

// With the passive joint braked throughout, link 2 only adds to the rotor's inertia about
// joint 1: m2 and J_M are one combination, and the fit says so instead of splitting it.
TEST(SimulatedArm, ALogWithTheBrakeAlwaysOnCannotSeparateM2FromJM) {
  const PaperSet s;
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  const FitResult r =
      FitEquationError(s.model, s.set, s.Start(), {ExcitationLog({{0.0, 0b10}}, 4.0)}, o);
  EXPECT_EQ(r.status, FitStatus::kNotIdentifiable) << r.message;
  EXPECT_EQ(r.identifiability.rank, 2);
}

// Timestamps 1e-11 s apart used to overflow the filters' lengths (a crash); now the log is
// refused with the interval, and a piece much shorter than its filter is skipped, not indexed.
TEST(SimulatedArm, AnImplausibleSampleIntervalIsRefusedNotACrash) {
  const PaperSet s;
  IdentificationLog log = ExcitationLog(kOnOff, 1.0);
  log.time *= 5e-9;  // 2 ms -> 1e-11 s
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  try {
    FitEquationError(s.model, s.set, s.values, {log}, o);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("at least 1e-6 s, got 1e-11"), std::string::npos)
        << e.what();
  }
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(50, 0.0, 1.0);
  const Eigen::VectorXd y = ZeroPhaseLowPass(x, 1e-9, 0.002);  // a filter far longer than x
  EXPECT_EQ(y.size(), x.size());
  EXPECT_TRUE(y.allFinite());
}

TEST(SimulatedArm, ALogWithoutTorqueIsNotIdentifiable) {
  const PaperSet s;
  IdentificationLog log = ExcitationLog(kOnOff, 4.0);
  log.tau.setZero();
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  const FitResult r = FitEquationError(s.model, s.set, s.Start(), {log}, o);
  EXPECT_EQ(r.status, FitStatus::kNotIdentifiable);
  EXPECT_NE(r.message.find("zero throughout"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace passivearm::identification
