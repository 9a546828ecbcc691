// A 10 s fig5a_ideal run (5001 samples at 2 ms) through the digital loop, for each integrator
// path at settings that meet the 1e-8 rad accuracy of the plant tests; and the 3 s
// fig5a_stiction run (realistic sensors, LuGre stiction on both joints) on both CVODE paths,
// and the same with the switching stick/slip model.
// Reports wall time per run; the real-time factor (simulated seconds per wall second) is a
// counter, and so is every row's ratio to the hand-written closed-form loop of the ideal run of
// the same length (closed_form_arm.hpp, x_floor: the median of 7 pairs of runs timed back to
// back; also the MuJoCo user's loop's). One Recording is reused across a benchmark's runs
// (timed_runs.hpp).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "closed_form_arm.hpp"
#ifdef PASSIVEARM_WITH_MUJOCO
#include "mujoco_arm.hpp"
#endif
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "timed_runs.hpp"

namespace passivearm::experiments {
namespace {

// Every row reports x_floor: for fig5a_ideal against its own loop hand-written, for the
// realistic, stiction and switching runs against that ideal floor of the same length (no peer
// has their sensors and friction: the ratio is what they cost over it).
void RunConfig(benchmark::State& state, const char* name, double duration, const char* integrator,
               double rtol, double atol, double fixed_step, const char* restart = "continued",
               OperationalAlgorithm law = OperationalAlgorithm::kDense) {
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/" + name + ".yaml");
  if (law != OperationalAlgorithm::kDense) lc.config.controller.algorithm = law;
  lc.config.duration = duration;
  lc.config.plant.options.integrator.method = ParseIntegratorMethod(integrator, "integrator");
  lc.config.plant.options.integrator.rtol = rtol;
  lc.config.plant.options.integrator.atol = atol;
  lc.config.plant.options.integrator.fixed_step = fixed_step;
  lc.config.plant.options.integrator.restart = ParseRestartMode(restart, "restart");
  Recording rec;
  TimeRuns(state, lc, rec);
  state.counters["realtime_factor"] = benchmark::Counter(
      duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  std::unique_ptr<Experiment> experiment;
  bool ok = true;
  state.counters["x_floor"] = bench::ClosedFormArm::PairedRatio(
      duration, [&] { experiment = std::make_unique<Experiment>(lc.config, lc.source); },
      [&] {
        ok = experiment->Run(rec).ok() && ok;
        benchmark::DoNotOptimize(rec.state_q.data());
      });
  if (!ok) state.SkipWithError("a paired run failed");
}

void RunFig5a(benchmark::State& state, const char* integrator, double rtol, double atol,
              double fixed_step, const char* restart = "continued",
              OperationalAlgorithm law = OperationalAlgorithm::kDense) {
  RunConfig(state, "fig5a_ideal", 10.0, integrator, rtol, atol, fixed_step, restart, law);
}

// The floor itself: the same 10 s run, hand-written for the paper's arm (its final y checked).
void BM_Fig5a10s_ClosedFormFloor(benchmark::State& state) {
  double duration = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(duration);  // else the pure call is hoisted out of the loop
    const double y = bench::ClosedFormArm::RunFig5a(duration);
    if (!(std::abs(y - 0.05) < 1e-6)) state.SkipWithError("the closed-form loop missed y = 0.05");
    benchmark::DoNotOptimize(y);
  }
}

void BM_Fig5a10s_CvodeAdams(benchmark::State& s) { RunFig5a(s, "cvode_adams", 1e-12, 1e-12, 0.0); }
// Looser, at the accuracy the default had when issue 17 measured it (6.0e-9 rad from an exact
// solution; this 5.8e-9 from RK4 at 50 µs).
void BM_Fig5a10s_CvodeAdamsIssueAccuracy(benchmark::State& s) {
  RunFig5a(s, "cvode_adams", 1.2e-12, 1.2e-12, 0.0);
}
// Carried restarts at rtol = atol = 5e-13, where their error stays below the default's (over
// 16 starts perturbed by up to 1e-14 m: 2.3e-10 to 1.2e-9 rad; at 1e-12 it spread to 7.4e-9).
void BM_Fig5a10s_CvodeAdamsCarried(benchmark::State& s) {
  RunFig5a(s, "cvode_adams", 5e-13, 5e-13, 0.0, "carried");
}
void BM_Fig5a10s_CvodeAdamsColdRestarts(benchmark::State& s) {
  RunFig5a(s, "cvode_adams", 1e-12, 1e-12, 0.0, "cold");
}
void BM_Fig5a10s_CvodeBdf(benchmark::State& s) { RunFig5a(s, "cvode_bdf", 5e-13, 1e-14, 0.0); }
void BM_Fig5a10s_ArkodeErkFixed2ms(benchmark::State& s) {
  RunFig5a(s, "arkode_erk", 1e-6, 1e-8, 0.002);
}
void BM_Fig5a10s_Rk4(benchmark::State& s) { RunFig5a(s, "rk4", 1e-6, 1e-8, 0.001); }
// The same with eq. 14 by the recursive law, for two joints its closed form (the same outputs
// to rounding): like for like with the floor, whose law is written out for this arm.
void BM_Fig5a10s_Rk4RecursiveLaw(benchmark::State& s) {
  RunFig5a(s, "rk4", 1e-6, 1e-8, 0.001, "continued", OperationalAlgorithm::kRecursive);
}
void BM_Fig5a10s_ArkodeErkAdaptive(benchmark::State& s) {
  RunFig5a(s, "arkode_erk", 1e-9, 1e-11, 0.0);
}
// The shipped config's integrator and tolerances (cvode_bdf: the bristles are stiff), and the
// reference integrator at its default tolerances.
void BM_Fig5aStiction3s_CvodeBdf(benchmark::State& s) {
  RunConfig(s, "fig5a_stiction", 3.0, "cvode_bdf", 1e-10, 1e-10, 0.0, "cold");
}
void BM_Fig5aStiction3s_CvodeBdfCarried(benchmark::State& s) {
  RunConfig(s, "fig5a_stiction", 3.0, "cvode_bdf", 1e-10, 1e-10, 0.0, "carried");
}
void BM_Fig5aStiction3s_CvodeAdams(benchmark::State& s) {
  RunConfig(s, "fig5a_stiction", 3.0, "cvode_adams", 1e-12, 1e-12, 0.0);
}
// Realistic sensors and actuator (fig5a_realistic: quantised encoders and torque, unmodelled
// friction) at the defaults: in steady state the quantised torque often stays the same over
// samples, where a continued piece goes on without a restart.
void BM_Fig5aRealistic10s_CvodeAdams(benchmark::State& s) {
  RunConfig(s, "fig5a_realistic", 10.0, "cvode_adams", 1e-12, 1e-12, 0.0);
}
void BM_Fig5aRealistic10s_CvodeAdamsCarried(benchmark::State& s) {
  RunConfig(s, "fig5a_realistic", 10.0, "cvode_adams", 1e-12, 1e-12, 0.0, "carried");
}
void BM_Fig5aRealistic10s_CvodeAdamsColdRestarts(benchmark::State& s) {
  RunConfig(s, "fig5a_realistic", 10.0, "cvode_adams", 1e-12, 1e-12, 0.0, "cold");
}
// The same run with the stick/slip switching model (fig5a_switching), at the defaults.
void BM_Fig5aSwitching3s_CvodeAdams(benchmark::State& s) {
  RunConfig(s, "fig5a_switching", 3.0, "cvode_adams", 1e-12, 1e-12, 0.0);
}

#ifdef PASSIVEARM_WITH_MUJOCO
// The MuJoCo user's loop (mujoco_arm.hpp): its final y checked against the floor's, and its
// ratio to the floor.
void BM_Fig5a10s_MujocoRk4(benchmark::State& state) {
  const double floor_y = bench::ClosedFormArm::RunFig5a(10.0);
  bench::MujocoArm arm;
  for (auto _ : state) {
    const double y = arm.RunFig5a(10.0);
    if (!(std::abs(y - floor_y) < 1e-9)) state.SkipWithError("MuJoCo's loop left the floor's");
  }
  double sink = 0.0;
  state.counters["x_floor"] = bench::ClosedFormArm::PairedRatio(
      10.0, [] {}, [&] { sink += arm.RunFig5a(10.0); });
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_Fig5a10s_MujocoRk4)->Unit(benchmark::kMillisecond);
#endif
BENCHMARK(BM_Fig5a10s_ClosedFormFloor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_CvodeAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_CvodeAdamsIssueAccuracy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_CvodeAdamsCarried)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_CvodeAdamsColdRestarts)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_CvodeBdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_ArkodeErkFixed2ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_ArkodeErkAdaptive)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_Rk4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5a10s_Rk4RecursiveLaw)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aRealistic10s_CvodeAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aRealistic10s_CvodeAdamsCarried)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aRealistic10s_CvodeAdamsColdRestarts)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aStiction3s_CvodeBdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aStiction3s_CvodeBdfCarried)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aStiction3s_CvodeAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig5aSwitching3s_CvodeAdams)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace passivearm::experiments

BENCHMARK_MAIN();
