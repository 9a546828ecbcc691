// The 10 s fig5a_ideal run timed the way bench_plant times it (timed_runs.hpp), in files that
// also compile against older commits: scripts/bench-against-commit.sh builds them in both trees
// and compares the two round by round.
// Rows are arguments after the benchmark flags, INTEGRATOR:TOL[:RESTART] (rtol = atol = TOL;
// rk4 at 1 ms ignores TOL); a row the build cannot run (an integrator or restart mode it does not
// know) is reported as skipped. With --once before the rows each runs once, untimed, and the
// exit status is 1 if one could not (the script counts instructions that way).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "timed_runs.hpp"

namespace passivearm::experiments {
namespace {

struct Row {
  std::string integrator, restart = "continued";
  double tol = 1e-12;
};

// The row's run; throws InvalidInput for what this build does not know.
LoadedConfig ConfigOf(const Row& row) {
  LoadedConfig lc = LoadExperimentFile(DefaultConfigsDir() + "/fig5a_ideal.yaml");
  lc.config.duration = 10.0;
  IntegratorOptions& o = lc.config.plant.options.integrator;
  o.method = ParseIntegratorMethod(row.integrator, "integrator");
  o.rtol = o.atol = row.tol;
  o.fixed_step = row.integrator == "rk4" ? 0.001 : 0.0;
  o.restart = ParseRestartMode(row.restart, "restart");
  return lc;
}

void TimeFig5a(benchmark::State& state, const Row& row) {
  try {
    const LoadedConfig lc = ConfigOf(row);
    Recording rec;
    TimeRuns(state, lc, rec);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

// One run of the row, untimed (for counting its instructions under callgrind).
int RunOnce(const Row& row, const std::string& text) {
  try {
    const LoadedConfig lc = ConfigOf(row);
    Experiment experiment(lc.config, lc.source);
    Recording rec;
    const LoopResult r = experiment.Run(rec);
    if (r.ok()) return 0;
    std::fprintf(stderr, "row '%s': %s\n", text.c_str(), r.message.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "row '%s': %s\n", text.c_str(), e.what());
  }
  return 1;
}

Row ParseRow(const std::string& text) {
  Row row;
  std::stringstream ss(text);
  std::string tol;
  std::getline(ss, row.integrator, ':');
  if (std::getline(ss, tol, ':')) row.tol = std::stod(tol);
  std::getline(ss, row.restart, ':');
  if (row.restart.empty()) row.restart = "continued";
  return row;
}

}  // namespace
}  // namespace passivearm::experiments

int main(int argc, char** argv) {
  using passivearm::experiments::ParseRow;
  using passivearm::experiments::Row;
  // --once first: each row run once, untimed, in place of the benchmarks.
  benchmark::Initialize(&argc, argv);
  std::vector<std::string> rows(argv + 1, argv + argc);
  const bool once = !rows.empty() && rows.front() == "--once";
  if (once) rows.erase(rows.begin());
  if (rows.empty()) rows.push_back("cvode_adams:1e-12:continued");
  for (const std::string& text : rows) {
    Row row;
    try {
      row = ParseRow(text);
    } catch (const std::exception&) {
      std::fprintf(stderr, "row '%s': expected INTEGRATOR:TOL[:RESTART]\n", text.c_str());
      return 2;
    }
    if (once) {
      if (passivearm::experiments::RunOnce(row, text) != 0) return 1;
      continue;
    }
    benchmark::RegisterBenchmark(text.c_str(), [row](benchmark::State& s) {
      passivearm::experiments::TimeFig5a(s, row);
    })->Unit(benchmark::kMillisecond);
  }
  if (once) return 0;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
