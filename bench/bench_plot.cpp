// `passivearm plot` on every shipped config's result (target: 10 s) and `passivearm animate` of
// a 3 s run at 25 frames/s as a GIF (target: 20 s), through the same Python scripts the CLI
// starts. The results are simulated once, before the timing. Each row reports x_floor: its time
// over the least any figure costs, the interpreter started with matplotlib (Agg), pyplot and
// h5py imported and one empty figure saved, timed just after the row's run (each of the row's
// 3 repetitions a pair; the median of the 3 ratios is the row's).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "paired_timing.hpp"
#include "passivearm/experiments/plot_command.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

const fs::path& Work() {
  static const fs::path dir = fs::temp_directory_path() / "passivearm_bench_plot";
  return dir;
}

// Every shipped config run once into Work()/runs.
std::vector<std::string> Results() {
  static std::vector<std::string> results = [] {
    std::vector<std::string> out;
    fs::remove_all(Work());
    std::vector<fs::path> configs;
    for (const auto& e : fs::directory_iterator(DefaultConfigsDir()))
      if (e.path().extension() == ".yaml") configs.push_back(e.path());
    std::sort(configs.begin(), configs.end());
    for (const fs::path& c : configs) {
      RunOptions o;
      o.output_dir = (Work() / "runs").string();
      o.overwrite = true;
      out.push_back(RunExperimentFile(c.string(), o).output_path);
    }
    return out;
  }();
  return results;
}

// The floor: one figure's fixed cost; false if it failed. A fixed command line, so the shell
// sees no input.
bool Floor() {
  const std::string png = (Work() / "floor.png").string();
  const std::string command =
      "/usr/bin/python3 -c \"import matplotlib; matplotlib.use('Agg'); "
      "import matplotlib.pyplot as plt, h5py; plt.figure().savefig('" +
      png + "')\" > /dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

// The row's one iteration, timed, then the floor.
template <typename Run>
void TimeAgainstFloor(benchmark::State& state, Run&& run) {
  double seconds = 0.0;
  for (auto _ : state) seconds += bench::Seconds(run);
  bool floor_ran = false;
  const double floor = bench::Seconds([&] { floor_ran = Floor(); });
  if (!floor_ran) state.SkipWithError("the floor's python3 -c failed");
  state.counters["x_floor"] = seconds / static_cast<double>(state.iterations()) / floor;
}

void BM_PlotEveryShippedResult(benchmark::State& state) {
  const std::vector<std::string> results = Results();
  std::vector<std::string> args = {"-o", (Work() / "plots").string(), "--"};
  args.insert(args.end(), results.begin(), results.end());
  std::ostringstream problems;
  const auto plot = [&] {
    if (RunPythonScript("plot.py", args, (Work() / "plot.log").string(), problems) != 0)
      state.SkipWithError(("plot failed: " + problems.str()).c_str());
  };
  TimeAgainstFloor(state, plot);
  state.counters["figures"] = static_cast<double>(results.size());
}

void BM_Animate3SecondsGif(benchmark::State& state) {
  std::string ptp;
  for (const std::string& r : Results())
    if (r.find("fig2_ptp_ideal") != std::string::npos) ptp = r;  // a 3 s run
  const std::vector<std::string> args = {ptp, "-o", (Work() / "ptp.gif").string()};
  std::ostringstream problems;
  const auto animate = [&] {
    if (RunPythonScript("animate.py", args, (Work() / "animate.log").string(), problems) != 0)
      state.SkipWithError(("animate failed: " + problems.str()).c_str());
  };
  TimeAgainstFloor(state, animate);
}

BENCHMARK(BM_PlotEveryShippedResult)
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_Animate3SecondsGif)
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace passivearm::experiments

BENCHMARK_MAIN();
