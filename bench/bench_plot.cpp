// `passivearm plot` on every shipped config's result (target: 10 s) and `passivearm animate` of
// a 3 s run at 25 frames/s as a GIF (target: 20 s), through the same Python scripts the CLI
// starts. The results are simulated once, before the timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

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

void BM_PlotEveryShippedResult(benchmark::State& state) {
  const std::vector<std::string> results = Results();
  std::vector<std::string> args = {"-o", (Work() / "plots").string(), "--"};
  args.insert(args.end(), results.begin(), results.end());
  std::ostringstream problems;
  for (auto _ : state) {
    if (RunPythonScript("plot.py", args, (Work() / "plot.log").string(), problems) != 0)
      state.SkipWithError(("plot failed: " + problems.str()).c_str());
  }
  state.counters["figures"] = static_cast<double>(results.size());
}

void BM_Animate3SecondsGif(benchmark::State& state) {
  std::string ptp;
  for (const std::string& r : Results())
    if (r.find("fig2_ptp_ideal") != std::string::npos) ptp = r;  // a 3 s run
  const std::vector<std::string> args = {ptp, "-o", (Work() / "ptp.gif").string()};
  std::ostringstream problems;
  for (auto _ : state) {
    if (RunPythonScript("animate.py", args, (Work() / "animate.log").string(), problems) != 0)
      state.SkipWithError(("animate failed: " + problems.str()).c_str());
  }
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
