// 1000 runs of the Fig. 5a length (3 s at 2 ms, realistic sensors, CVODE, one HDF5 file each
// plus the summary), a Monte Carlo over the second link's mass, with 1 and 2 worker threads.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/sweep.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

void BM_Sweep1000RunsFig5a(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "passivearm_bench_sweep";
  fs::create_directories(dir);
  const std::string file = (dir / "sweep.yaml").string();
  std::ofstream(file) << "name: bench\nbase: " << DefaultConfigsDir()
                      << "/fig5a_realistic.yaml\nsamples: 1000\naxes:\n"
                         "  - {key: plant.scale.mass2, uniform: [0.8, 1.2]}\n";
  const SweepSpec spec = LoadSweepFile(file);
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  SweepOptions o;
  o.jobs = static_cast<int>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir / "out");  // no resume: every run is simulated and written
    o.output_dir = (dir / "out").string();
    state.ResumeTiming();
    const SweepSummary s = RunSweep(spec, runs, o);
    if (s.failures) state.SkipWithError("runs failed");
  }
  state.counters["runs"] = static_cast<double>(runs.size());
}

BENCHMARK(BM_Sweep1000RunsFig5a)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace passivearm::experiments

BENCHMARK_MAIN();
