#include "passivearm/experiments/budget.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/plot_command.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/model/error.hpp"
#include "text_format.hpp"
#include "worker_threads.hpp"

namespace fs = std::filesystem;

namespace passivearm::experiments {

namespace {

bool AnyNonZero(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
}

std::string Joined(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

// Whether plant.stiction names joint i (0-based) as q<i+1>.
bool Sticks(const ExperimentConfig& c, size_t i) {
  return c.plant.stiction.count("q" + std::to_string(i + 1)) > 0;
}

void ClearGear(ExperimentConfig& c) {
  c.actuator.dynamics.gear_stiffness.clear();
  c.actuator.dynamics.gear_damping.clear();
  c.actuator.dynamics.backlash.clear();
}

}  // namespace

const std::vector<ErrorSource>& ErrorSources() {
  static const std::vector<ErrorSource> sources = {
      {"encoders", "sensors.encoder_counts",
       [](const ExperimentConfig& c) { return AnyNonZero(c.sensors.encoder_counts); },
       [](ExperimentConfig& c) { c.sensors.encoder_counts = SensorOptions{}.encoder_counts; }},
      {"position_noise", "sensors.position_noise",
       [](const ExperimentConfig& c) { return AnyNonZero(c.sensors.position_noise); },
       [](ExperimentConfig& c) { c.sensors.position_noise = SensorOptions{}.position_noise; }},
      {"eccentricity", "sensors.eccentricity",
       [](const ExperimentConfig& c) { return AnyNonZero(c.sensors.eccentricity); },
       [](ExperimentConfig& c) { c.sensors.eccentricity.clear(); }},
      {"velocity_estimate", "sensors.velocity (filtered difference)",
       [](const ExperimentConfig& c) {
         return c.sensors.velocity != SensorOptions::Velocity::kIdeal;
       },
       [](ExperimentConfig& c) { c.sensors.velocity = SensorOptions::Velocity::kIdeal; }},
      {"velocity_noise", "sensors.velocity_noise",
       [](const ExperimentConfig& c) { return AnyNonZero(c.sensors.velocity_noise); },
       [](ExperimentConfig& c) { c.sensors.velocity_noise = SensorOptions{}.velocity_noise; }},
      {"dac", "actuator.quantization",
       [](const ExperimentConfig& c) { return c.actuator.options.quantization > 0.0; },
       [](ExperimentConfig& c) { c.actuator.options.quantization = 0.0; }},
      {"torque_noise", "actuator.noise",
       [](const ExperimentConfig& c) { return AnyNonZero(c.actuator.options.noise); },
       [](ExperimentConfig& c) { c.actuator.options.noise = ActuatorOptions{}.noise; }},
      {"ripple", "actuator.ripple (cogging)",
       [](const ExperimentConfig& c) { return AnyNonZero(c.actuator.dynamics.ripple); },
       [](ExperimentConfig& c) { c.actuator.dynamics.ripple.clear(); }},
      {"current_loop", "actuator.current_bandwidth",
       [](const ExperimentConfig& c) { return c.actuator.dynamics.current_bandwidth > 0.0; },
       [](ExperimentConfig& c) { c.actuator.dynamics.current_bandwidth = 0.0; }},
      // The play needs the gear's spring to act through: a gear with play is one source,
      // backlash, which carries its spring (as stiction carries its sliding level).
      {"compliance", "actuator.gear_stiffness and gear_damping of a gear without play",
       [](const ExperimentConfig& c) {
         return AnyNonZero(c.actuator.dynamics.gear_stiffness) &&
                !AnyNonZero(c.actuator.dynamics.backlash);
       },
       ClearGear},
      {"backlash", "actuator.backlash, with its gear_stiffness and gear_damping",
       [](const ExperimentConfig& c) { return AnyNonZero(c.actuator.dynamics.backlash); },
       ClearGear},
      {"delay", "actuator.delay (one sample)",
       [](const ExperimentConfig& c) { return c.actuator.delay; },
       [](ExperimentConfig& c) { c.actuator.delay = false; }},
      {"jitter", "sample_jitter", [](const ExperimentConfig& c) { return c.sample_jitter > 0.0; },
       [](ExperimentConfig& c) { c.sample_jitter = 0.0; }},
      // A sticking joint's plant.coulomb is its sliding level: part of the stiction source.
      {"friction", "plant.coulomb of the joints that do not stick",
       [](const ExperimentConfig& c) {
         for (size_t i = 0; i < c.plant.coulomb.size(); ++i)
           if (c.plant.coulomb[i] != 0.0 && !Sticks(c, i)) return true;
         return false;
       },
       [](ExperimentConfig& c) {
         for (size_t i = 0; i < c.plant.coulomb.size(); ++i)
           if (!Sticks(c, i)) c.plant.coulomb[i] = 0.0;
       }},
      {"stiction", "plant.stiction, with its joints' plant.coulomb (the sliding level)",
       [](const ExperimentConfig& c) { return !c.plant.stiction.empty(); },
       [](ExperimentConfig& c) {
         for (size_t i = 0; i < c.plant.coulomb.size(); ++i)
           if (Sticks(c, i)) c.plant.coulomb[i] = 0.0;
         c.plant.stiction.clear();
       }},
      {"model_error", "plant.scale (the plant's parameters off the model's)",
       [](const ExperimentConfig& c) { return !c.plant.scale.empty(); },
       [](ExperimentConfig& c) { c.plant.scale.clear(); }},
  };
  return sources;
}

void BudgetOptions::Validate() const {
  Require(seeds >= 1 && seeds <= 1000, "--seeds", "1 to 1000 runs per variant", seeds);
  Require(std::isfinite(load) && load >= 0.0, "--load", "a tip load >= 0 kg", load);
  Require(jobs >= 0, "--jobs", "a number of threads >= 0 (0: all cores)", jobs);
}

namespace {

struct Variant {
  std::string name;
  std::vector<std::string> on;
};

// The sources studied: those asked for (each one the config has), or all the config has.
std::vector<std::string> StudiedSources(const ExperimentConfig& config,
                                        const BudgetOptions& options) {
  std::vector<std::string> present, known;
  for (const ErrorSource& s : ErrorSources()) {
    known.push_back(s.name);
    if (s.present(config)) present.push_back(s.name);
  }
  Require(!present.empty(), "config",
          "a config with at least one error source (" + Joined(known, ", ") + ")", "an ideal one");
  if (options.sources.empty()) return present;
  std::vector<std::string> studied;
  for (const ErrorSource& s : ErrorSources()) {
    if (std::find(options.sources.begin(), options.sources.end(), s.name) != options.sources.end())
      studied.push_back(s.name);
  }
  for (const std::string& asked : options.sources) {
    Require(std::find(present.begin(), present.end(), asked) != present.end(), "--sources",
            "sources the config has (" + Joined(present, ", ") + ")", "'" + asked + "'");
  }
  return studied;
}

std::vector<Variant> Variants(const std::vector<std::string>& studied) {
  std::vector<Variant> out{{"none", {}}};
  for (const std::string& s : studied) out.push_back({"only " + s, {s}});
  if (studied.size() > 1) {
    out.push_back({"all", studied});
    for (const std::string& s : studied) {
      Variant v{"all but " + s, {}};
      for (const std::string& t : studied)
        if (t != s) v.on.push_back(t);
      if (v.on.size() > 1) out.push_back(v);  // with two sources, "all but a" is "only b"
    }
  }
  return out;
}

}  // namespace

BudgetResult RunBudget(const ExperimentConfig& config, const SourceMap& source,
                       const BudgetOptions& options) {
  options.Validate();
  BudgetResult result;
  result.sources = StudiedSources(config, options);
  const std::vector<Variant> variants = Variants(result.sources);
  std::vector<double> loads{0.0};
  if (options.load > 0.0) loads.push_back(options.load);

  struct Job {
    int row_block;  // variant x load
    ExperimentConfig config;
  };
  std::vector<Job> jobs;
  for (size_t v = 0; v < variants.size(); ++v) {
    for (size_t l = 0; l < loads.size(); ++l) {
      ExperimentConfig base = config;
      base.controller.predict = false;  // a warning only, and a second simulation
      for (const ErrorSource& s : ErrorSources()) {
        const bool studied =
            std::find(result.sources.begin(), result.sources.end(), s.name) != result.sources.end();
        const bool on =
            std::find(variants[v].on.begin(), variants[v].on.end(), s.name) != variants[v].on.end();
        if (studied && !on) s.off(base);
      }
      base.plant.tip_mass += loads[l];
      for (int k = 0; k < options.seeds; ++k) {
        Job j{static_cast<int>(v * loads.size() + l), base};
        j.config.seed = config.seed + static_cast<std::uint64_t>(k);
        jobs.push_back(std::move(j));
      }
    }
  }
  // Every run's steady-state errors (per controlled coordinate), or empty for a failed one.
  std::vector<std::vector<double>> errors(jobs.size());
  std::vector<std::vector<std::string>> names(jobs.size());
  std::atomic<size_t> next{0};
  std::mutex failure_lock;
  std::string failure;
  auto work = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      try {
        const SimulatedRun run = SimulateExperiment(jobs[i].config, source, false);
        names[i] = run.metrics.controlled;
        if (run.result.ok()) {
          const Eigen::VectorXd& e = run.metrics.steady_state_error_true;
          errors[i].assign(e.data(), e.data() + e.size());
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> hold(failure_lock);
        if (failure.empty()) failure = e.what();
      }
    }
  };
  const int workers = WorkerThreads(options.jobs, jobs.size());
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (!failure.empty()) throw InvalidInput("config", failure);

  for (size_t v = 0; v < variants.size(); ++v) {
    for (size_t l = 0; l < loads.size(); ++l) {
      const int block = static_cast<int>(v * loads.size() + l);
      std::vector<std::string> coordinates;
      for (size_t i = 0; i < jobs.size(); ++i)
        if (jobs[i].row_block == block && coordinates.empty()) coordinates = names[i];
      for (size_t c = 0; c < coordinates.size(); ++c) {
        BudgetRow row;
        row.variant = variants[v].name;
        row.sources = variants[v].on;
        row.load = loads[l];
        row.coordinate = coordinates[c];
        std::vector<double> x;
        for (size_t i = 0; i < jobs.size(); ++i) {
          if (jobs[i].row_block != block) continue;
          if (errors[i].size() == coordinates.size() && names[i] == coordinates) {
            x.push_back(errors[i][c]);
          } else {
            ++row.failed;
          }
        }
        row.runs = static_cast<int>(x.size());
        double sum = 0.0;
        for (double e : x) sum += e;
        row.mean = x.empty() ? NAN : sum / x.size();
        double ss = 0.0;
        for (double e : x) ss += (e - row.mean) * (e - row.mean);
        row.std = x.size() > 1 ? std::sqrt(ss / (x.size() - 1)) : 0.0;
        result.rows.push_back(row);
      }
    }
  }
  return result;
}

std::string BudgetCsv(const BudgetResult& r) {
  std::ostringstream os;
  os.precision(9);
  os << "variant,sources,load_kg,coordinate,mean,std,runs,failed\n";
  for (const BudgetRow& row : r.rows) {
    os << row.variant << "," << Joined(row.sources, "+") << "," << row.load << "," << row.coordinate
       << "," << row.mean << "," << row.std << "," << row.runs << "," << row.failed << "\n";
  }
  return os.str();
}

std::string BudgetMarkdown(const BudgetResult& r) {
  // One line per variant and coordinate, the loads side by side.
  std::vector<double> loads;
  for (const BudgetRow& row : r.rows)
    if (std::find(loads.begin(), loads.end(), row.load) == loads.end()) loads.push_back(row.load);
  const bool metres = std::all_of(r.rows.begin(), r.rows.end(), [](const BudgetRow& row) {
    return row.coordinate == "x" || row.coordinate == "y";
  });
  const double scale = metres ? 1e3 : 1.0;
  const char* unit = metres ? "mm" : "coordinate unit";
  std::ostringstream os;
  os << "Steady-state error of the true position (mean +- std over the seeds, " << unit
     << "); sources: " << Joined(r.sources, ", ") << "\n\n| variant | coordinate |";
  for (double l : loads) os << (l == 0.0 ? " nominal |" : Format(" +%g kg at the tip |", l));
  os << "\n|---|---|";
  for (size_t k = 0; k < loads.size(); ++k) os << "---|";
  os << "\n";
  std::map<std::pair<std::string, std::string>, std::map<double, const BudgetRow*>> cells;
  std::vector<std::pair<std::string, std::string>> order;
  for (const BudgetRow& row : r.rows) {
    const auto key = std::make_pair(row.variant, row.coordinate);
    if (!cells.count(key)) order.push_back(key);
    cells[key][row.load] = &row;
  }
  for (const auto& key : order) {
    os << "| " << key.first << " | " << key.second << " |";
    for (double l : loads) {
      const BudgetRow* row = cells[key].count(l) ? cells[key][l] : nullptr;
      if (!row) {
        os << " |";
        continue;
      }
      os << Format(" %.4g +- %.2g", scale * row->mean, scale * row->std);
      if (row->failed) os << Format(" (%d failed)", row->failed);
      os << " |";
    }
    os << "\n";
  }
  return os.str();
}

int RunBudgetCommand(const BudgetCommand& cmd, std::ostream& out, std::ostream& err) {
  BudgetOptions options = cmd.options;
  std::string dir;
  BudgetResult result;
  try {
    std::stringstream list(cmd.sources);
    for (std::string s; std::getline(list, s, ',');)
      if (!s.empty()) options.sources.push_back(s);
    options.Validate();
    const LoadedConfig lc = LoadExperimentFile(cmd.config);
    dir = cmd.output.empty() ? "out/budget_" + lc.config.name : cmd.output;
    // Refused before any run: an existing file without --overwrite, a folder not writable.
    for (const char* f : {"budget.csv", "budget.md"})
      RequireNewOrOverwrite((fs::path(dir) / f).string(), cmd.overwrite);
    RequireWritableFolderFor((fs::path(dir) / "budget.csv").string());
    result = RunBudget(lc.config, lc.source, options);
  } catch (const InvalidInput& e) {
    err << "passivearm: error: " << e.what() << "\n";
    return 2;
  }
  const std::string md = BudgetMarkdown(result);
  try {
    WriteFileAtomically((fs::path(dir) / "budget.csv").string(), BudgetCsv(result), true);
    WriteFileAtomically((fs::path(dir) / "budget.md").string(), md, true);
  } catch (const IoError& e) {
    err << "passivearm: error: " << e.what() << "\n";
    return 1;
  }
  out << md << "\n-> " << dir << "/budget.csv, budget.md\n";
  if (cmd.plot) {
    const std::string png = (fs::path(dir) / "budget.png").string();
    const std::string log = (fs::path(dir) / "budget.plot.log").string();
    if (RunPythonScript("plot.py", {"--to", png, "--", (fs::path(dir) / "budget.csv").string()},
                        log, err) == 0) {
      fs::remove(log);
      out << "plot -> " << png << "\n";
    } else {
      err << "passivearm: the plot was not made (see " << log << ")\n";
    }
  }
  int failed = 0;
  for (const BudgetRow& row : result.rows) failed += row.failed;
  return failed ? 1 : 0;
}

}  // namespace passivearm::experiments
