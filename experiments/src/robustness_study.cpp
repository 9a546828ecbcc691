#include "passivearm/experiments/robustness_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/fit_command.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/experiments/table.hpp"
#include "passivearm/identification/equation_error.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
namespace fs = std::filesystem;

namespace {

// Fits mt, m2, D1, J_M (m1 held) from excite_realistic run on a plant with `tip_mass` (and, if
// given, the error sources of `plant_of`), and writes the model file.
std::string IdentifiedModel(const std::string& configs_dir, double tip_mass, const fs::path& path,
                            const ExperimentConfig* plant_of) {
  LoadedConfig ex = LoadExperimentFile((fs::path(configs_dir) / "excite_realistic.yaml").string());
  if (plant_of) {
    ex.config.plant.coulomb = plant_of->plant.coulomb;
    ex.config.plant.stiction = plant_of->plant.stiction;
    ex.config.sensors = plant_of->sensors;
    ex.config.actuator.options.quantization = plant_of->actuator.options.quantization;
    ex.config.actuator.options.noise = plant_of->actuator.options.noise;
    ex.config.actuator.dynamics = plant_of->actuator.dynamics;
  }
  ex.config.plant.tip_mass = tip_mass;
  Experiment e(ex.config, ex.source);
  Recording rec;
  e.Run(rec);
  const Model nominal = Model::FromDescription(ex.config.robot.chain);
  identification::EquationErrorOptions o;
  o.free = {"mt", "m2", "D1", "JM1"};
  const identification::FitResult fit = identification::FitEquationError(
      nominal, RodStructuredSet(nominal), RodParametersOf(ex.config.robot.chain),
      {ToIdentificationLog(rec, "excite_realistic")}, o);
  std::ofstream(path) << ModelFileText(
      WithRodParameters(ex.config.robot, fit.full),
      "# Identified by passivearm reproduce from excite_realistic with a " + NumberText(tip_mass) +
          " kg tip load (equation error: mt, m2, D1, JM1)\n");
  return path.string();
}

// Mean of a metric over the ok runs whose grid labels match `where` (axis -> label).
double MeanOf(const std::vector<SummaryCsv>& summaries, const std::string& metric,
              const std::map<std::string, std::string>& where) {
  double sum = 0.0;
  int n = 0;
  for (const SummaryCsv& s : summaries) {
    const int m = s.Column(metric), status = s.Column("status");
    if (m < 0) continue;
    for (const auto& row : s.rows) {
      bool match = row[status] == "ok" && !row[m].empty();
      for (const auto& [axis, label] : where) {
        const int c = s.Column("axis:" + axis);
        match = match && c >= 0 && row[c] == label;
      }
      if (match) sum += std::strtod(row[m].c_str(), nullptr), ++n;
    }
  }
  return n ? sum / n : NAN;
}

// The nominal model's measured error without and with the load, against the paper's trend and
// one count of joint 2's encoder at the tip (`tip_count`, m).
std::string Trend(const std::vector<SummaryCsv>& summaries, double tip_count) {
  auto mean = [&](const char* step, const char* scenario, const char* c) {
    return 1e3 * MeanOf(summaries, std::string("steady_state_error_measured[") + c + "]",
                        {{"step", step}, {"scenario", scenario}, {"model", "nominal"}});
  };
  const double a0 = mean("5a", "nominal", "y"), a1 = mean("5a", "tipload", "y"),
               b0 = mean("5b", "nominal", "x"), b1 = mean("5b", "tipload", "x");
  const double largest = std::max({a0, a1, b0, b1}), count = 1e3 * tip_count;
  const std::string resolution =
      largest < count
          ? Format(
                "Every one of these means is below one count of joint 2's encoder at the tip "
                "(%.3g mm).",
                count)
          : Format("The largest, %.3g mm, is %.2g counts of joint 2's encoder at the tip.", largest,
                   largest / count);
  const bool rises = a1 > a0 && b1 > b0;
  return Format(
      "With the nominal model the measured error goes from %.3g to %.3g mm for y (5a) and from "
      "%.3g to %.3g mm for x (5b) with 0.5 kg at the tip, against the paper's 0.14 to 0.24 and "
      "0.08 to 0.18 mm. %s The load's constant torque is removed by the integral term (the "
      "ideal-sensor tip-load rows of the results table), so what remains is where the arm comes "
      "to rest within the error sources' reach, which the load can move either way; %s\n",
      a0, a1, b0, b1, resolution.c_str(),
      rises ? "here it raises both, as on the hardware."
            : "the hardware's increase of both is not reproduced here.");
}

}  // namespace

RobustnessStudy RunRobustnessStudy(const std::string& configs_dir, const std::string& output_dir,
                                   int samples, int jobs, const std::string& base_name,
                                   const std::string& folder, bool excite_on_base) {
  RobustnessStudy study;
  const fs::path dir = fs::path(output_dir) / folder;
  fs::create_directories(dir);
  study.folder = dir.string();
  const std::string base = fs::absolute(fs::path(configs_dir) / (base_name + ".yaml")).string();
  const LoadedConfig base_config = LoadExperimentFile(base);
  std::vector<SummaryCsv> summaries;
  for (const auto& [scenario, mass] : {std::pair{"nominal", 0.0}, std::pair{"tipload", 0.5}}) {
    const std::string model = IdentifiedModel(
        configs_dir, mass, fs::absolute(dir / ("identified_" + std::string(scenario) + ".yaml")),
        excite_on_base ? &base_config.config : nullptr);
    const fs::path sweep = dir / (std::string(scenario) + ".yaml");
    {
      std::ofstream os(sweep);
      os << "# Written by passivearm reproduce: the Fig. 5 steps, " << scenario << " plant.\n"
         << "name: robustness_" << scenario << "\nbase: " << base << "\nsamples: " << samples
         << "\nseed: 1\naxes:\n"
         << "  - name: step\n    options:\n"
         << "      - {label: 5a}\n"
         << "      - {label: 5b, set: {controller.controlled: [x], reference: [{type: step, "
            "initial: start, final: 0.45, time: 0.0}]}}\n"
         << "  - name: scenario\n    options:\n"
         << "      - {label: " << scenario << ", set: {plant.tip_mass: " << mass << "}}\n"
         << "  - name: model\n    options:\n"
         << "      - {label: nominal}\n"
         << "      - {label: identified, set: {controller.model: {model_file: " << model << "}}}\n"
         << "      - {label: adaptive, set: {controller.adaptation: {estimator: rls, parameters: "
            "[mt]}}}\n"
         << "  - {key: plant.scale.mass2, uniform: [0.95, 1.05]}\n"
         << "paper:\n";
      const bool nominal = mass == 0.0;
      os << "  - {where: {step: 5a, scenario: " << scenario
         << "}, metric: \"steady_state_error_measured[y]\", value: "
         << (nominal ? 0.14e-3 : 0.24e-3) << "}\n"
         << "  - {where: {step: 5b, scenario: " << scenario
         << "}, metric: \"steady_state_error_measured[x]\", value: "
         << (nominal ? 0.08e-3 : 0.18e-3) << "}\n";
    }
    const SweepSpec spec = LoadSweepFile(sweep.string());
    SweepOptions o;
    o.jobs = jobs;
    o.output_dir = (dir / scenario).string();
    const SweepSummary s = RunSweep(spec, ExpandSweep(spec), o);
    study.runs += static_cast<int>(s.rows.size());
    study.failures += s.failures;
    study.wall_seconds += s.wall_seconds;
    summaries.push_back(ReadSummaryCsv(o.output_dir));
  }
  TableOptions t;
  t.by = {"step", "scenario"};
  t.metrics = {"steady_state_error_measured", "overshoot", "settling_time"};
  t.units = "mm";
  study.table = RobustnessTable(summaries, t);
  // One count of joint 2's encoder at the tip, for the realistic sensors of the base config.
  const auto& counts = base_config.config.sensors.encoder_counts;
  const double n2 = counts.empty() ? 0.0 : counts.size() == 1 ? counts[0] : counts[1];
  study.trend = Trend(
      summaries, n2 > 0 ? 2 * M_PI / n2 * base_config.config.robot.chain.links[1].length : NAN);
  return study;
}

}  // namespace passivearm::experiments
