// Expansion of a sweep into runs: grid axes crossed, seeded draws per run, one config text each.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <thread>
#include <vector>

#include "io/h5_writer.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/model/random.hpp"
#include "sha256.hpp"
#include "sweep_internal.hpp"
#include "text_format.hpp"
#include "worker_threads.hpp"

namespace passivearm::experiments {
using namespace sweep_internal;
namespace fs = std::filesystem;

size_t SweepRunCount(const SweepSpec& spec) {
  size_t total = static_cast<size_t>(std::max(spec.samples, 0));
  for (const SweepAxis& axis : spec.axes) {
    if (axis.random) continue;
    const size_t n = axis.options.size();
    if (n != 0 && total > SIZE_MAX / n) return SIZE_MAX;
    total *= n;
  }
  return total;
}

void CheckSweepSize(const SweepSpec& spec, bool allow_large) {
  const size_t total = SweepRunCount(spec);
  if (allow_large || total <= kMaxSweepRuns) return;
  throw InvalidInput("samples", spec.file + ": samples: expected at most " +
                                    std::to_string(kMaxSweepRuns) +
                                    " runs (grid points x samples) unless --allow-large, got " +
                                    (total == SIZE_MAX ? "more" : std::to_string(total)));
}

void CheckSweepRuns(const SweepSpec& spec, const std::vector<SweepRun>& runs, bool allow_large,
                    int jobs) {
  // Parsing a config and building its experiment costs a few million instructions a run: on
  // `jobs` threads, as the runs themselves. The error reported is the first run's that fails,
  // whichever thread finds it: every run before a failing one is still checked.
  const int threads = WorkerThreads(jobs, runs.size());
  std::vector<double> seconds(runs.size(), 0.0);
  std::vector<std::exception_ptr> errors(runs.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  auto check = [&] {
    for (size_t i = next++; i < runs.size() && !failed; i = next++) {
      try {
        const SweepRun& run = runs[i];
        const LoadedConfig lc = LoadExperimentText(
            run.config, spec.file + " (run " + run.name + ")", spec.base_dir, YamlOrigin::kEmitted);
        Experiment e(lc.config, lc.source);
        CheckRunSize(lc.config, e, lc.source, allow_large);
        seconds[i] = EstimateRunSeconds(lc.config, e);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(check);
  check();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  double total = 0.0;
  for (double s : seconds) total += s;
  if (!allow_large && total > kMaxSweepSeconds) {
    throw InvalidInput("samples", spec.file + ": samples: expected a sweep of at most " +
                                      std::to_string(static_cast<long>(kMaxSweepSeconds)) +
                                      " s of runs estimated (--allow-large lifts it), got about " +
                                      std::to_string(static_cast<long>(total)) + " s");
  }
}

std::vector<SweepRun> ExpandSweep(const SweepSpec& spec) {
  std::vector<size_t> grid_axes;
  size_t points = 1;
  for (size_t a = 0; a < spec.axes.size(); ++a) {
    if (!spec.axes[a].random) {
      grid_axes.push_back(a);
      points *= spec.axes[a].options.size();
    }
  }
  const size_t total = points * spec.samples;
  const int width = static_cast<int>(std::to_string(std::max<size_t>(1, total - 1)).size());
  const YAML::Node base = FromText(spec.base);
  const std::uint64_t base_seed =
      base["seed"] ? base["seed"].as<std::uint64_t>() : std::uint64_t{1};
  std::vector<SweepRun> runs;
  std::vector<bool> matched(spec.paper.size(), false);
  for (size_t g = 0; g < points; ++g) {
    // Mixed-radix digits of g, the first grid axis slowest.
    std::vector<size_t> choice(spec.axes.size(), 0);
    size_t rest = g;
    for (size_t i = grid_axes.size(); i-- > 0;) {
      const size_t n = spec.axes[grid_axes[i]].options.size();
      choice[grid_axes[i]] = rest % n;
      rest /= n;
    }
    for (int s = 0; s < spec.samples; ++s) {
      SweepRun run;
      run.index = static_cast<int>(g * spec.samples + s);
      run.sample = s;
      char idx[32];
      std::snprintf(idx, sizeof(idx), "%0*d", width, run.index);
      run.name = spec.name + "_" + idx;
      YAML::Node cfg = YAML::Clone(base);
      Random rng(spec.seed ^ (0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(run.index) + 1)));
      for (size_t a = 0; a < spec.axes.size(); ++a) {
        const SweepAxis& axis = spec.axes[a];
        if (!axis.random) {
          for (const auto& [key, value] : axis.options[choice[a]])
            SetPath(cfg, key, FromText(value));
          run.labels.push_back(axis.labels[choice[a]]);
          run.values.push_back(axis.options[choice[a]].size() == 1
                                   ? NumberOf(FromText(axis.options[choice[a]][0].second))
                                   : static_cast<double>(choice[a]));
          continue;
        }
        YAML::Node v;
        if (axis.distribution == "choice") {
          const size_t k = std::min(axis.choices.size() - 1,
                                    static_cast<size_t>(rng.Uniform() * axis.choices.size()));
          v = FromText(axis.choices[k]);
        } else {
          const double x = axis.distribution == "uniform" ? rng.Uniform(axis.a, axis.b)
                                                          : rng.Normal(axis.a, axis.b);
          char buf[40];
          std::snprintf(buf, sizeof(buf), "%.17g", x);
          v = YAML::Node(std::string(buf));
        }
        SetPath(cfg, axis.key, v);
        run.labels.push_back(Scalar(v));
        run.values.push_back(NumberOf(v));
      }
      cfg["name"] = run.name;
      if (spec.samples > 1) cfg["seed"] = base_seed + static_cast<std::uint64_t>(s);
      YAML::Emitter e;
      e.SetDoublePrecision(17);
      e << cfg;
      run.config = e.c_str();
      for (size_t i = 0; i < spec.paper.size(); ++i) {
        const PaperValue& pv = spec.paper[i];
        bool match = true;
        for (const auto& [axis_name, wanted] : pv.where) {
          for (size_t a = 0; a < spec.axes.size(); ++a) {
            if (spec.axes[a].name != axis_name) continue;
            // By label, or by value: "0.0" matches the value 0 whatever its label.
            // `wanted` is a scalar's text, not YAML: read as a number directly (parsing it as
            // YAML would throw on text such as "[1" or control characters; fuzz_sweep).
            const double number = NumberOfText(wanted);
            match = match &&
                    (run.labels[a] == wanted || (std::isfinite(number) && run.values[a] == number));
          }
        }
        if (match) {
          run.paper[pv.metric] = pv.value;
          matched[i] = true;
        }
      }
      runs.push_back(std::move(run));
    }
  }
  for (size_t i = 0; i < spec.paper.size(); ++i) {
    if (matched[i]) continue;
    std::string where;
    for (const auto& [axis_name, wanted] : spec.paper[i].where)
      where += (where.empty() ? "" : ", ") + axis_name + " = " + wanted;
    throw InvalidInput("paper[" + std::to_string(i) + "].where",
                       spec.file + ": paper[" + std::to_string(i) +
                           "].where: expected axis labels or values some run has, got " + where +
                           " (matches no run)");
  }
  return runs;
}

}  // namespace passivearm::experiments
