// 1000 runs of the Fig. 5a length (3 s at 2 ms, realistic sensors, CVODE, one HDF5 file each
// plus the summary), a Monte Carlo over the second link's mass, with 1 and 2 worker threads,
// and by rk4 at 0.1 ms; and the writer thread's part of one run, its file. Each row reports
// x_floor: its time per run and worker thread over the closed-form floor's 3 s run
// (closed_form_arm.hpp) timed just before and just after it, so that a row from a slow phase of
// the machine can be told from a slow sweep.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "closed_form_arm.hpp"
#include "paired_timing.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/experiments/sweep.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

// The median time of the floor's 3 s run (the sweep's run length), over 51 runs.
double FloorSeconds() {
  std::vector<double> t(51);
  volatile double sink = 0.0;
  for (double& s : t)
    s = bench::Seconds([&] { sink = sink + bench::ClosedFormArm::RunFig5a(3.0); });
  return bench::Median(t);
}

// x_floor of a row whose timed loop ran `per_run` s per run and worker, from the floor timed
// before (`before`) and now.
void ReportFloor(benchmark::State& state, double per_run, double before) {
  const double floor = 0.5 * (before + FloorSeconds());
  state.counters["x_floor"] = per_run / floor;
  state.counters["floor_ms"] = floor * 1e3;
}

// The sweep with the base config as it is, or with `plant` set on every run (an axis of one
// option: the runs keep their draws and seeds).
void TimeSweep(benchmark::State& state, const std::string& plant = "") {
  const fs::path dir = fs::temp_directory_path() / "passivearm_bench_sweep";
  fs::create_directories(dir);
  const std::string file = (dir / "sweep.yaml").string();
  std::ofstream(file) << "name: bench\nbase: " << DefaultConfigsDir()
                      << "/fig5a_realistic.yaml\nsamples: 1000\naxes:\n"
                         "  - {key: plant.scale.mass2, uniform: [0.8, 1.2]}\n"
                      << (plant.empty()
                              ? ""
                              : "  - {name: plant, options: [{label: set, set: " + plant + "}]}\n");
  const SweepSpec spec = LoadSweepFile(file);
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  SweepOptions o;
  o.jobs = static_cast<int>(state.range(0));
  const double before = FloorSeconds();
  double seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir / "out");  // no resume: every run is simulated and written
    o.output_dir = (dir / "out").string();
    state.ResumeTiming();
    SweepSummary s;
    seconds += bench::Seconds([&] { s = RunSweep(spec, runs, o); });
    if (s.failures) state.SkipWithError("runs failed");
  }
  state.counters["runs"] = static_cast<double>(runs.size());
  ReportFloor(state, seconds / state.iterations() * o.jobs / static_cast<double>(runs.size()),
              before);
}

void BM_Sweep1000RunsFig5a(benchmark::State& state) { TimeSweep(state); }
// The same runs by rk4 at 0.1 ms, whose table means stay within 3.4e-8 m of a fine reference
// (docs/sweeps.md, "Speed against accuracy").
void BM_Sweep1000RunsFig5aRk4(benchmark::State& state) {
  TimeSweep(state, "{plant.integrator: rk4, plant.fixed_step: 0.0001}");
}

// The writer thread's share of a run: one 3 s fig5a_realistic result (simulated once, outside
// the timing) written as the sweep writes it, a new file each time.
void BM_WriteResultFig5aRealistic(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "passivearm_bench_write";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_realistic.yaml");
  Experiment e(lc.config, lc.source);
  Recording rec;
  const LoopResult r = e.Run(rec);
  const Metrics metrics = MetricsOf(e, rec);
  const ResultAttributes attr = ResultAttributesOf(lc.config, r);
  long k = 0;
  const double before = FloorSeconds();
  const double seconds = bench::Seconds([&] {
    for (auto _ : state)
      WriteResult((dir / ("run_" + std::to_string(k++) + ".h5")).string(), rec, metrics, attr,
                  true);
  });
  fs::remove_all(dir);  // after the timed loop
  ReportFloor(state, seconds / static_cast<double>(state.iterations()), before);
}

BENCHMARK(BM_WriteResultFig5aRealistic)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep1000RunsFig5a)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_Sweep1000RunsFig5aRk4)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace passivearm::experiments

BENCHMARK_MAIN();
