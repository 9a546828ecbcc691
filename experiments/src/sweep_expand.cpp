// Expansion of a sweep into runs: grid axes crossed, seeded draws per run, one config text each.
#include <cmath>
#include <cstdio>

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

namespace passivearm::experiments {
using namespace sweep_internal;
namespace fs = std::filesystem;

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
      for (const PaperValue& pv : spec.paper) {
        bool match = true;
        for (const auto& [axis_name, label] : pv.where) {
          for (size_t a = 0; a < spec.axes.size(); ++a) {
            if (spec.axes[a].name == axis_name && run.labels[a] != label) match = false;
          }
        }
        if (match) run.paper[pv.metric] = pv.value;
      }
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

}  // namespace passivearm::experiments
