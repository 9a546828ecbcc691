// End-to-end runs of the shipped configs: convergence, brakes, events, determinism, accuracy of
// every integrator path, and the HDF5 round trip through the C++ reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"
#include "scratch_directory.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

LoadedConfig Shipped(const std::string& name) {
  return LoadExperimentFile(DefaultConfigsDir() + "/" + name + ".yaml");
}

Recording Simulate(const LoadedConfig& lc, LoopResult* result = nullptr) {
  Experiment e(lc.config, lc.source);
  Recording rec;
  const LoopResult r = e.Run(rec);
  if (result) *result = r;
  return rec;
}

fs::path TempDir(const std::string& name) { return passivearm::testing::ScratchDirectory(name); }

// The run's time is estimated before it starts: fig5a_ideal (3 s at CVODE's 5.5 µs a sample)
// is far below the hour; rk4 at a 20 ns fixed step for 3000 s (1.5e11 steps) is refused,
// unless allowed.
TEST(RunSize, ARunOfDaysIsRefusedUnlessAllowed) {
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  const Experiment e(lc.config, lc.source);
  EXPECT_NEAR(EstimateRunSeconds(lc.config, e), 1501 * 5.5e-6, 1e-9);
  lc.config.plant.options.integrator.method = IntegratorMethod::kRk4;
  lc.config.plant.options.integrator.fixed_step = 2e-8;
  lc.config.duration = 3000.0;
  const Experiment slow(lc.config, lc.source);
  EXPECT_GT(EstimateRunSeconds(lc.config, slow), 1e5);
  try {
    CheckRunSize(lc.config, slow, lc.source, false);
    ADD_FAILURE() << "a run of days accepted";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("estimated"), std::string::npos) << err.what();
  }
  EXPECT_NO_THROW(CheckRunSize(lc.config, slow, lc.source, true));
}

// The recording's size is estimated before anything is allocated: 2e7 samples of the paper's
// arm (about 4.3 GiB) are refused, unless allowed; the estimate counts what Allocate takes.
TEST(RecordingSize, ALargeRunIsRefusedUnlessAllowed) {
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  lc.config.sample_time = 1e-4;
  lc.config.duration = 2000.0;
  const Experiment e(lc.config, lc.source);
  EXPECT_THROW(CheckRunSize(lc.config, e, lc.source, false), InvalidInput);
  EXPECT_NO_THROW(CheckRunSize(lc.config, e, lc.source, true));
  lc.config.duration = 3.0;
  EXPECT_NO_THROW(CheckRunSize(lc.config, e, lc.source, false));
  Recording rec;
  rec.Allocate(1000, 2, 1);
  const double bytes =
      8.0 * (rec.time.size() + rec.state_q.size() + rec.state_qd.size() + rec.measured_q.size() +
             rec.measured_qd.size() + rec.tau.size() + rec.tau_applied.size() + rec.p.size() +
             rec.measured_p.size() + rec.ref_p.size() + rec.ref_pd.size() + rec.ref_pdd.size() +
             rec.singularity.size() + rec.det_m2h1.size() + rec.det_j.size() +
             rec.kinetic_energy.size() + rec.work_in.size() + rec.work_loss.size() +
             rec.lock_loss.size()) +
      rec.brake.size() + 4.0 * rec.ref_coordinate.size() + 4.0 * rec.control_status.size();
  EXPECT_DOUBLE_EQ(Recording::BytesFor(1000, 2, 1), bytes);
}

TEST(EndToEnd, Fig5aIdealConverges) {
  LoopResult r;
  const Recording rec = Simulate(Shipped("fig5a_ideal"), &r);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  ASSERT_EQ(rec.size, 1501);
  EXPECT_DOUBLE_EQ(rec.time[rec.size - 1], 3.0);
  EXPECT_LT(std::abs(rec.p(rec.size - 1, 1) - 0.05), 1e-6);  // y
  // Internal motion: x keeps drifting (docs/equations.md: about 6 mm/s).
  const double drift = (rec.p(rec.size - 1, 0) - rec.p(rec.size - 251, 0)) / 0.5;
  EXPECT_GT(std::abs(drift), 4e-3);
  EXPECT_LT(std::abs(drift), 8e-3);
}

// The recursive eq. 14 in the loop: the Fig. 5a runs (ideal and with realistic sensors) and the
// three-link run track as with the dense law, joint angles within 1e-9 rad over the whole run
// (the two laws differ by rounding only), and the recorded measure is the recursion's.
TEST(EndToEnd, TheRecursiveLawRunsTheShippedRunsAsTheDenseOne) {
  for (const char* name : {"fig5a_ideal", "fig5a_realistic", "three_link_xy"}) {
    LoopResult rd, rr;
    const Recording dense = Simulate(Shipped(name), &rd);
    LoadedConfig lc = Shipped(name);
    lc.config.controller.algorithm = OperationalAlgorithm::kRecursive;
    const Recording recursive = Simulate(lc, &rr);
    ASSERT_EQ(rd.status, RunStatus::kOk) << name << ": " << rd.message;
    ASSERT_EQ(rr.status, RunStatus::kOk) << name << ": " << rr.message;
    ASSERT_EQ(dense.size, recursive.size);
    EXPECT_LT((dense.state_q - recursive.state_q).cwiseAbs().maxCoeff(), 1e-9) << name;
    EXPECT_LT((dense.tau - recursive.tau).cwiseAbs().maxCoeff(), 1e-6) << name;
    EXPECT_NE(dense.singularity[10], recursive.singularity[10]) << name;
    EXPECT_GT(recursive.singularity.minCoeff(), 1e-3) << name;
  }
}

// With no threshold the law would divide all the way onto the singular curve; it still never
// reports ok while the torque grows like 1/measure: the arm crosses det M2H1 = 0 between two
// samples and the run stops there with the singularity status, at a few hundred N m.
TEST(EndToEnd, WithoutAThresholdTheCrossingIsStillASingularity) {
  LoadedConfig lc = Shipped("singular_crossing_stop");
  lc.config.controller.singularity_threshold = 0.0;
  LoopResult r;
  const Recording rec = Simulate(lc, &r);
  EXPECT_EQ(r.status, RunStatus::kDynamicSingularity);
  EXPECT_NE(r.message.find("det M2H1 changed sign"), std::string::npos) << r.message;
  EXPECT_TRUE(rec.tau.allFinite() && rec.state_qd.allFinite());
  EXPECT_LT(rec.tau.cwiseAbs().maxCoeff(), 1e3);
  EXPECT_LT(rec.state_qd.cwiseAbs().maxCoeff(), 20.0);
}

TEST(EndToEnd, Fig5aTipLoadConvergesWithTheNominalModel) {
  LoopResult r;
  const Recording rec = Simulate(Shipped("fig5a_tipload"), &r);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  EXPECT_LT(std::abs(rec.p(rec.size - 1, 1) - 0.05), 1e-6);
  // The load is really there: the transient differs from the nominal run.
  const Recording nominal = Simulate(Shipped("fig5a_ideal"));
  EXPECT_GT((rec.p - nominal.p).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(EndToEnd, BrakePhasesAreRespected) {
  const Recording rec = Simulate(Shipped("fig6_ideal"));
  int braked = 0;
  for (int k = 0; k < rec.size; ++k) {
    const bool expect = rec.time[k] < 0.3 - 1e-9;
    EXPECT_EQ(rec.brake(k, 1), expect ? 1 : 0) << "t " << rec.time[k];
    EXPECT_EQ(rec.brake(k, 0), 0);  // active joints never carry a brake flag
    if (expect) {
      ++braked;
      EXPECT_EQ(rec.state_qd(k, 1), 0.0);
      EXPECT_EQ(rec.state_q(k, 1), rec.state_q(0, 1));
      EXPECT_TRUE(std::isnan(rec.det_m2h1[k]));
    }
    EXPECT_EQ(rec.tau(k, 1), 0.0);
  }
  EXPECT_EQ(braked, 150);
  // After release the passive joint moves.
  EXPECT_NE(rec.state_q(rec.size - 1, 1), rec.state_q(0, 1));
}

TEST(EndToEnd, PayloadAttachedMidRunChangesThePlantAtThatSample) {
  LoadedConfig plain = Shipped("fig5a_ideal");
  LoadedConfig loaded = plain;
  loaded.config.events.push_back({1.0, "attach_payload", 0.5});
  const Recording a = Simulate(plain), b = Simulate(loaded);
  const int k_event = 500;  // t = 1.0 s
  for (int k = 0; k <= k_event; ++k) {
    ASSERT_EQ(a.state_q.row(k), b.state_q.row(k)) << "k " << k;
  }
  // The torque at t_k acts on the new plant over [t_k, t_k+1): the state differs at k + 1.
  EXPECT_GT((a.state_qd.row(k_event + 1) - b.state_qd.row(k_event + 1)).cwiseAbs().maxCoeff(),
            1e-9);
  EXPECT_GT(std::abs(a.kinetic_energy[k_event] - b.kinetic_energy[k_event]), 0.0);
}

TEST(EndToEnd, DelayShiftsTheAppliedTorqueByOneSample) {
  LoadedConfig lc = Shipped("fig5a_ideal");
  lc.config.actuator.delay = true;
  const Recording rec = Simulate(lc);
  EXPECT_EQ(rec.tau_applied(0, 0), 0.0);
  for (int k = 1; k < 50; ++k) EXPECT_EQ(rec.tau_applied(k, 0), rec.tau(k - 1, 0));
}

TEST(Determinism, SameConfigAndSeedGiveIdenticalFiles) {
  const LoadedConfig lc = Shipped("fig5a_realistic");
  const fs::path d1 = TempDir("det1"), d2 = TempDir("det2");
  RunOptions o1, o2;
  o1.output_dir = d1.string();
  o2.output_dir = d2.string();
  const RunReport r1 = RunExperiment(lc.config, lc.source, o1);
  const RunReport r2 = RunExperiment(lc.config, lc.source, o2);
  std::ifstream f1(r1.output_path, std::ios::binary), f2(r2.output_path, std::ios::binary);
  const std::string b1((std::istreambuf_iterator<char>(f1)), {}),
      b2((std::istreambuf_iterator<char>(f2)), {});
  EXPECT_GT(b1.size(), 1000u);
  EXPECT_EQ(b1, b2);
  // A different seed changes the measured data.
  LoadedConfig other = lc;
  other.config.seed = 2;
  other.config.sensors.position_noise = {1e-4};
  LoadedConfig same_noise = lc;
  same_noise.config.sensors.position_noise = {1e-4};
  EXPECT_NE(Simulate(other).measured_q, Simulate(same_noise).measured_q);
}

TEST(Result, RoundTripThroughTheCppReader) {
  const LoadedConfig lc = Shipped("fig6_realistic");
  const fs::path d = TempDir("roundtrip");
  RunOptions o;
  o.output_dir = d.string();
  const RunReport report = RunExperiment(lc.config, lc.source, o);
  const Recording rec = Simulate(lc);
  const LogData log = ReadLog(report.output_path);
  EXPECT_EQ(log.schema, "passivearm/1");
  EXPECT_EQ(log.status, "ok");
  EXPECT_EQ(log.time, rec.time);
  EXPECT_EQ(log.measured_q, rec.measured_q);
  EXPECT_EQ(log.tau, rec.tau);
  EXPECT_EQ(log.brake, rec.brake);
  ASSERT_TRUE(log.state_q.has_value());
  EXPECT_EQ(*log.state_q, rec.state_q);
  EXPECT_EQ(log.coordinate_names, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(log.metrics.at("steady_state_error_measured")[0],
            report.metrics.steady_state_error_measured[0]);
  // The stored config reproduces the run on its own.
  const LoadedConfig again = LoadExperimentText(log.config, "stored", "");
  EXPECT_EQ(Simulate(again).state_q, rec.state_q);
  // Never overwritten without permission.
  EXPECT_THROW(RunExperiment(lc.config, lc.source, o), InvalidInput);
}

// The resolved config that a result stores must reproduce the run on its own, for every shipped
// config and for plant perturbations whose meaning depends on what the robot left unset (a
// uniform rod's inertia follows a scaled mass).
TEST(Result, TheResolvedConfigReproducesEveryShippedRun) {
  std::vector<LoadedConfig> configs;
  for (const auto& entry : fs::directory_iterator(DefaultConfigsDir())) {
    if (entry.path().extension() == ".yaml") configs.push_back(LoadExperimentFile(entry.path()));
  }
  ASSERT_GE(configs.size(), 20u);
  LoadedConfig scaled = Shipped("fig5a_realistic");
  scaled.config.plant.scale = {{"mass2", 0.9}, {"inertia1", 1.1}, {"mass1", 1.2}};
  scaled.config.plant.tip_mass = 0.2;
  configs.push_back(scaled);
  for (LoadedConfig& lc : configs) {
    lc.config.duration = std::min(lc.config.duration, 0.3);
    const std::string text = EmitExperiment(lc.config);
    const LoadedConfig again = LoadExperimentText(text, "stored", "");
    EXPECT_EQ(EmitExperiment(again.config), text) << lc.config.name;
    EXPECT_EQ(Simulate(again).state_q, Simulate(lc).state_q) << lc.config.name;
  }
}

TEST(Result, ReaderRejectsAFileWithoutTheRequiredDatasets) {
  EXPECT_THROW(ReadLog("/nonexistent/file.h5"), InvalidInput);
}

// A 10 s Fig. 5a run with the given plant integrator settings.
Recording Fig5a10s(const std::string& integrator, double rtol, double atol, double fixed_step,
                   const std::string& restart = "continued") {
  LoadedConfig lc = Shipped("fig5a_ideal");
  lc.config.duration = 10.0;
  lc.config.plant.options.integrator.method = ParseIntegratorMethod(integrator, "integrator");
  lc.config.plant.options.integrator.rtol = rtol;
  lc.config.plant.options.integrator.atol = atol;
  lc.config.plant.options.integrator.fixed_step = fixed_step;
  lc.config.plant.options.integrator.restart = ParseRestartMode(restart, "restart");
  return Simulate(lc);
}

// Max |q - q_ref| over a 10 s Fig. 5a run.
double StateError(const std::string& integrator, double rtol, double atol, double fixed_step,
                  const RowMatrix& reference, const std::string& restart = "continued") {
  return (Fig5a10s(integrator, rtol, atol, fixed_step, restart).state_q - reference)
      .cwiseAbs()
      .maxCoeff();
}

TEST(PlantAccuracy, EveryPathWithin1e8RadOfTheTightReference) {
  // The reference is our RK4 at 50 µs: the torque is held over each sample, so within a
  // sample it integrates a smooth ODE, with an error of order h⁴. Halving its step changes it
  // by 9e-14 rad, so it is within about 1e-14 of the exact solution.
  const RowMatrix reference = Fig5a10s("rk4", 1e-6, 1e-8, 5e-5).state_q;
  EXPECT_LT(StateError("rk4", 1e-6, 1e-8, 1e-4, reference), 1e-12);
  const IntegratorOptions defaults;
  EXPECT_EQ(defaults.restart, RestartMode::kContinued);
  const char* method = NameOf(defaults.method);
  EXPECT_LT(StateError(method, defaults.rtol, defaults.atol, 0.0, reference), 1e-8);
  EXPECT_LT(StateError(method, defaults.rtol, defaults.atol, 0.0, reference, "cold"), 1e-8);
  EXPECT_LT(StateError(method, defaults.rtol, defaults.atol, 0.0, reference, "carried"), 1e-8);
  // CVODE in its classic set-up, cold restarts at rtol 1e-12, atol 1e-14 (the reference
  // until 2026-12-24: 2.2e-9 rad off this one).
  EXPECT_LT(StateError("cvode_adams", 1e-12, 1e-14, 0.0, reference, "cold"), 1e-8);
  // The other paths at the settings bench_plant times.
  EXPECT_LT(StateError("rk4", 1e-6, 1e-8, 0.001, reference), 1e-8);
  EXPECT_LT(StateError("arkode_erk", 1e-6, 1e-8, 0.002, reference), 1e-8);
  // BDF with continued restarts needs a tighter rtol for the same accuracy (1.7e-8 at 1e-12).
  EXPECT_LT(StateError("cvode_bdf", 5e-13, 1e-14, 0.0, reference), 1e-8);
  EXPECT_LT(StateError("cvode_bdf", 1e-12, 1e-14, 0.0, reference, "cold"), 1e-8);
  EXPECT_LT(StateError("cvode_bdf", 5e-13, 1e-14, 0.0, reference, "carried"), 1e-8);
  // An independent integrator agrees with the reference too.
  EXPECT_LT(StateError("arkode_erk", 1e-12, 1e-14, 0.0, reference), 1e-8);
  EXPECT_GT(StateError("cvode_adams", 1e-6, 1e-8, 0.0, reference), 1e-8);
}

// Carried restarts' error depends on where their checks happen to fall: over starts moved by
// up to 1e-14 m it spread from 3.8e-10 to 7.4e-9 rad at the default tolerances, while the continued
// path's stayed at 3.9e-9. At rtol = atol = 5e-13 (the setting docs/config.md recommends with
// them) it stayed below 1.3e-9 over 16 such starts: below the continued default's on each.
TEST(PlantAccuracy, CarriedRestartsAtTheirToleranceBeatTheDefaultFromPerturbedStarts) {
  LoadedConfig lc = Shipped("fig5a_ideal");
  lc.config.duration = 10.0;
  lc.config.plant.options.integrator.rtol = lc.config.plant.options.integrator.atol = 5e-13;
  lc.config.plant.options.integrator.restart = RestartMode::kCarried;
  const RowMatrix exact = Fig5a10s("rk4", 1e-6, 1e-8, 5e-5).state_q;
  const IntegratorOptions d;
  const double continued =
      (Fig5a10s(NameOf(d.method), d.rtol, d.atol, 0.0).state_q - exact).cwiseAbs().maxCoeff();
  ASSERT_EQ(lc.config.initial.tip.size(), 2u);
  const double y0 = lc.config.initial.tip[1];
  for (int k = 1; k <= 4; ++k) {
    lc.config.initial.tip[1] = y0 + 7e-16 * k;  // the exact solution moves by about as much
    const Recording carried = Simulate(lc);
    const double error = (carried.state_q - exact).cwiseAbs().maxCoeff();
    EXPECT_LT(error, continued) << "start moved by " << 7e-16 * k << " m";
    EXPECT_LT(error, 2e-9) << "start moved by " << 7e-16 * k << " m";
  }
}

// Quantised torque that saturates leaves the torque unchanged over some samples, so the
// integrator continues without a restart; and pieces that end in tiny steps hand on a noisy
// history. Either once made continued restarts fail ("too much accuracy requested") on some
// of these runs.
TEST(PlantAccuracy, ContinuedAndCarriedRestartsRunEveryRealisticFig5aVariant) {
  LoadedConfig lc = Shipped("fig5a_realistic");
  for (RestartMode mode : {RestartMode::kContinued, RestartMode::kCarried}) {
    lc.config.plant.options.integrator.restart = mode;
    for (int k = 0; k <= 40; ++k) {
      lc.config.plant.scale = {{"mass2", 0.8 + 0.01 * k}};
      LoopResult r;
      Simulate(lc, &r);
      EXPECT_EQ(r.status, RunStatus::kOk)
          << NameOf(mode) << ", mass2 x " << 0.8 + 0.01 * k << ": " << r.message;
    }
  }
  lc.config.plant.options.integrator.restart = RestartMode::kContinued;
  lc.config.plant.scale = {{"mass2", 1.0036360964989106}};  // a run that failed
  LoopResult r;
  Simulate(lc, &r);
  EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
}

// Continued, carried and cold restarts integrate the same ODE: on every shipped config with
// ideal sensors (brakes locking moving joints, payload events, singular crossings, three links)
// they agree to the accuracy of the tolerances, and the runs end the same way.
TEST(PlantAccuracy, ContinuedCarriedAndColdRestartsAgreeOnEveryIdealShippedConfig) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(DefaultConfigsDir())) {
    if (entry.path().extension() != ".yaml") continue;
    LoadedConfig lc = LoadExperimentFile(entry.path());
    const SensorOptions ideal;
    if (lc.config.sensors.encoder_counts != ideal.encoder_counts ||
        lc.config.sensors.velocity != ideal.velocity) {
      continue;  // quantised encoders turn tiny differences into whole counts
    }
    LoopResult continued_result, cold_result, carried_result;
    const Recording continued = Simulate(lc, &continued_result);
    lc.config.plant.options.integrator.restart = RestartMode::kCold;
    const Recording cold = Simulate(lc, &cold_result);
    lc.config.plant.options.integrator.restart = RestartMode::kCarried;
    const Recording carried = Simulate(lc, &carried_result);
    EXPECT_EQ(continued_result.status, cold_result.status) << entry.path().filename();
    EXPECT_EQ(carried_result.status, cold_result.status) << entry.path().filename();
    ASSERT_EQ(continued.state_q.rows(), cold.state_q.rows()) << entry.path().filename();
    ASSERT_EQ(carried.state_q.rows(), cold.state_q.rows()) << entry.path().filename();
    EXPECT_LT((continued.state_q - cold.state_q).cwiseAbs().maxCoeff(), 1e-8)
        << entry.path().filename();
    EXPECT_LT((carried.state_q - cold.state_q).cwiseAbs().maxCoeff(), 1e-8)
        << entry.path().filename();
    ++compared;
  }
  EXPECT_GE(compared, 15);  // 18 when this was written
}

TEST(PlantAccuracy, ContinuedRestartsTakeFewerStepsThanColdOnes) {
  const IntegratorOptions d;
  const IntegratorStats continued = Fig5a10s(NameOf(d.method), d.rtol, d.atol, 0.0).integrator;
  const IntegratorStats cold = Fig5a10s(NameOf(d.method), d.rtol, d.atol, 0.0, "cold").integrator;
  EXPECT_EQ(continued.reinits, cold.reinits);  // a restart at every sample either way
  EXPECT_LT(continued.steps, 0.9 * cold.steps);
  EXPECT_LT(continued.rhs_evals, 0.8 * cold.rhs_evals);
  // Carried restarts go on through most samples (the closed loop's torque moves smoothly
  // after the step): a quarter of the continued path's steps when this was written.
  const IntegratorStats carried =
      Fig5a10s(NameOf(d.method), d.rtol, d.atol, 0.0, "carried").integrator;
  EXPECT_GT(carried.carried, 4000);
  EXPECT_LT(carried.steps, 0.4 * continued.steps);
  EXPECT_LT(carried.rhs_evals, 0.6 * continued.rhs_evals);
}

}  // namespace
}  // namespace passivearm::experiments
