#include "passivearm/experiments/adaptive_study.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/metrics.hpp"
#include "passivearm/experiments/runner.hpp"

namespace passivearm::experiments {
namespace fs = std::filesystem;

std::vector<AdaptiveRow> RunAdaptiveStudy(const std::string& configs_dir,
                                          const std::string& output_dir, bool overwrite) {
  std::vector<AdaptiveRow> rows;
  for (const std::string& name : AdaptiveSet()) {
    const LoadedConfig lc = LoadExperimentFile((fs::path(configs_dir) / (name + ".yaml")).string());
    // The plant's true model, for the third variant: the robot with the plant's perturbations
    // and every event's payload.
    RobotConfig truth = lc.config.robot;
    truth.chain = PlantChain(lc.config, lc.source);
    for (const EventConfig& ev : lc.config.events) truth.chain.tip_mass += ev.mass;
    Recording reference_run;
    std::vector<AdaptiveRow> block;
    for (const char* variant : {"true model", "fixed", "adaptive"}) {
      ExperimentConfig c = lc.config;
      const std::string v = variant;
      if (v != "adaptive") c.controller.adaptation = AdaptationConfig{};
      if (v == "true model") {
        c.controller.model = truth;
        // A payload attached mid-run: the true model before it is the unloaded arm. The
        // comparison uses the final plant throughout, as a controller that knew it would.
      }
      Experiment e(c, lc.source);
      Recording rec;
      const LoopResult lr = e.Run(rec);
      const Metrics m = MetricsOf(e, rec);
      AdaptiveRow row;
      row.experiment = name;
      row.variant = v;
      row.status = ToString(lr.status);
      row.final_error = m.steady_state_error_true[0];
      row.rms_error = m.rms_tracking_error[0];
      row.time_to_5_percent = m.adaptation_time_to_5_percent;
      if (v == "true model") reference_run = rec;
      const int x = e.compensating()[0];
      const int N = std::min(rec.size, reference_run.size);
      for (int k = 0; k < N; ++k)
        row.stray = std::max(row.stray, std::abs(rec.p(k, x) - reference_run.p(k, x)));
      if (v == "adaptive") {
        ResultAttributes attr = ResultAttributesOf(c, lr);
        attr.adaptation = e.adaptation();
        WriteResult((fs::path(output_dir) / (name + ".h5")).string(), rec, m, attr, overwrite);
      }
      block.push_back(row);
    }
    // Report order: fixed, adaptive, true model.
    rows.push_back(block[1]);
    rows.push_back(block[2]);
    rows.push_back(block[0]);
  }
  return rows;
}

std::string AdaptiveSection(const std::vector<AdaptiveRow>& rows) {
  std::string md = "## Adaptive control (eq. 14 with an online estimate)\n\n";
  md +=
      "Each experiment runs three ways: the controller's fixed starting model, the adaptive law "
      "(recursive least squares on the filtered momentum rows, adaptive/), and the plant's true "
      "model. y follows a 5 cm oscillation at 0.5 Hz from rest; ideal sensors. *stray*: the "
      "largest distance of the compensating coordinate x from its path in the true-model run; "
      "*within 5%*: the time after which every adapted entry stays within 5% of the plant's "
      "value (in the mid-run case: after the payload is attached at 4 s, so 7 s means 3 s "
      "after the load). The mid-run case's true-model run uses the loaded model from the start "
      "(a config names one model), so before 4 s it is that run whose model is wrong.\n\n";
  md +=
      "| experiment | model | final-window error of y | rms error of y | stray of x | within 5% | "
      "status |\n|---|---|---|---|---|---|---|\n";
  char row[512];
  for (const AdaptiveRow& r : rows) {
    std::snprintf(row, sizeof(row), "| %s | %s | %.3g mm | %.3g mm | %.3g mm | %s | %s |\n",
                  r.experiment.c_str(), r.variant.c_str(), r.final_error * 1e3, r.rms_error * 1e3,
                  r.stray * 1e3,
                  r.variant != "adaptive"
                      ? "-"
                      : (std::isnan(r.time_to_5_percent)
                             ? "never"
                             : (std::to_string(r.time_to_5_percent).substr(0, 5) + " s").c_str()),
                  r.status.c_str());
    md += row;
  }
  md += "\n";
  return md;
}

}  // namespace passivearm::experiments
