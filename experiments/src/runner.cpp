#include "passivearm/experiments/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/prediction.hpp"

#ifndef PASSIVEARM_VERSION
#define PASSIVEARM_VERSION "0.0.0"
#endif

namespace passivearm::experiments {

const char* Version() { return PASSIVEARM_VERSION; }

ResultAttributes ResultAttributesOf(const ExperimentConfig& config, const LoopResult& result) {
  return ResultAttributesOf(config, EmitExperiment(config), result);
}

ResultAttributes ResultAttributesOf(const ExperimentConfig& config, std::string emitted_config,
                                    const LoopResult& result) {
  ResultAttributes attr;
  attr.config = std::move(emitted_config);
  attr.version = Version();
  attr.seed = config.seed;
  attr.status = ToString(result.status);
  attr.message = result.message;
  attr.integrator = NameOf(config.plant.options.integrator.method);
  return attr;
}

double EstimateRunSeconds(const ExperimentConfig& config, const Experiment& experiment) {
  const double samples = std::floor(config.duration / config.sample_time + 0.5) + 1;
  const IntegratorOptions& integrator = config.plant.options.integrator;
  double per_sample = integrator.method == IntegratorMethod::kCvodeBdf ? 17e-6 : 5.5e-6;
  if (integrator.fixed_step > 0.0)
    per_sample = std::ceil(config.sample_time / integrator.fixed_step) * 0.9e-6;
  const double n = experiment.plant_model().dof();
  return samples * per_sample * (n / 2) * (n / 2);
}

void CheckRunSize(const ExperimentConfig& config, const Experiment& experiment,
                  const SourceMap& source, bool allow_large) {
  if (allow_large) return;
  const double seconds = EstimateRunSeconds(config, experiment);
  if (seconds > kMaxRunSeconds) {
    char what[240];
    std::snprintf(what, sizeof(what),
                  "expected a run of at most %.0f s estimated (--allow-large lifts it), got about "
                  "%.3g s: shorten duration or lengthen sample_time or plant.fixed_step",
                  kMaxRunSeconds, seconds);
    source.Fail("duration", what);
  }
  const double samples = std::floor(config.duration / config.sample_time + 0.5) + 1;
  const double bytes = Recording::BytesFor(samples, experiment.plant_model().dof(),
                                           experiment.controller_model().num_active());
  if (bytes <= kMaxRecordingMemory) return;
  char what[200];
  std::snprintf(what, sizeof(what),
                "expected a recording of at most %.0f MiB (--allow-large lifts it), got %.0f "
                "samples taking %.0f MiB: shorten duration or lengthen sample_time",
                kMaxRecordingMemory / 1048576, samples, bytes / 1048576);
  source.Fail("duration", what);
}

RunReport RunExperiment(const ExperimentConfig& config, const SourceMap& source,
                        const RunOptions& options) {
  RunReport report;
  report.config_path = source.file();
  report.output_path = (std::filesystem::path(options.output_dir) / (config.name + ".h5")).string();
  RemoveStaleTemporaries(report.output_path);  // a killed run's leftovers, even when refusing
  if (std::filesystem::exists(report.output_path) && !options.overwrite) {
    throw InvalidInput(
        "output",
        report.output_path + ": expected a new file (or --overwrite), got an existing result");
  }
  RequireWritableFolderFor(report.output_path);
  SimulatedRun run = SimulateExperiment(config, source, options.allow_large, options.progress);
  report.wall_seconds = run.wall_seconds;
  report.status = run.result.status;
  report.message = run.result.message;
  report.samples = run.result.samples;
  report.metrics = run.metrics;
  report.warnings = run.warnings;
  WriteResult(report.output_path, run.recording, run.metrics, run.attributes, options.overwrite);
  return report;
}

SimulatedRun SimulateExperiment(const ExperimentConfig& config, const SourceMap& source,
                                bool allow_large, const std::function<void(double)>& progress) {
  SimulatedRun run;
  Experiment experiment(config, source);
  CheckRunSize(config, experiment, source, allow_large);
  if (config.controller.predict) run.warnings = PredictRun(config).warnings;
  const auto start = std::chrono::steady_clock::now();
  run.result = experiment.Run(run.recording, progress);
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.metrics = MetricsOf(experiment, run.recording);
  run.attributes = ResultAttributesOf(config, run.result);
  run.attributes.adaptation = experiment.adaptation();
  for (const auto& w : run.warnings)
    run.attributes.warnings += (run.attributes.warnings.empty() ? "" : "\n") + w;
  return run;
}

RunReport RunExperimentFile(const std::string& config_path, const RunOptions& options) {
  const LoadedConfig loaded = LoadExperimentFile(config_path);
  return RunExperiment(loaded.config, loaded.source, options);
}

}  // namespace passivearm::experiments
