#include "passivearm/experiments/robustness_study.hpp"

#include <filesystem>
#include <fstream>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/fit_command.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/experiments/table.hpp"
#include "passivearm/identification/equation_error.hpp"

namespace passivearm::experiments {
namespace fs = std::filesystem;

namespace {

// Fits mt, m2, D1, J_M (m1 held) from excite_realistic run on a plant with `tip_mass`, and
// writes the model file.
std::string IdentifiedModel(const std::string& configs_dir, double tip_mass, const fs::path& path) {
  LoadedConfig ex = LoadExperimentFile((fs::path(configs_dir) / "excite_realistic.yaml").string());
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
      "# Identified by passivearm reproduce from excite_realistic with a " +
          std::to_string(tip_mass) + " kg tip load (equation error: mt, m2, D1, JM1)\n");
  return path.string();
}

}  // namespace

RobustnessStudy RunRobustnessStudy(const std::string& configs_dir, const std::string& output_dir,
                                   int samples, int jobs) {
  RobustnessStudy study;
  const fs::path dir = fs::path(output_dir) / "robustness";
  fs::create_directories(dir);
  study.folder = dir.string();
  const std::string base = fs::absolute(fs::path(configs_dir) / "fig5a_realistic.yaml").string();
  std::vector<SummaryCsv> summaries;
  for (const auto& [scenario, mass] : {std::pair{"nominal", 0.0}, std::pair{"tipload", 0.5}}) {
    const std::string model = IdentifiedModel(
        configs_dir, mass, fs::absolute(dir / ("identified_" + std::string(scenario) + ".yaml")));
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
  t.metrics = {"steady_state_error_measured", "rms_tracking_error"};
  study.table = RobustnessTable(summaries, t);
  return study;
}

}  // namespace passivearm::experiments
