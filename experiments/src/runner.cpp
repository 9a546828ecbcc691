#include "passivearm/experiments/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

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
  ResultAttributes attr;
  attr.config = EmitExperiment(config);
  attr.version = Version();
  attr.seed = config.seed;
  attr.status = ToString(result.status);
  attr.message = result.message;
  attr.integrator = NameOf(config.plant.options.integrator.method);
  return attr;
}

void CheckRecordingSize(const ExperimentConfig& config, const Experiment& experiment,
                        const SourceMap& source, bool allow_large) {
  const double samples = std::floor(config.duration / config.sample_time + 0.5) + 1;
  const double bytes = Recording::BytesFor(samples, experiment.plant_model().dof(),
                                           experiment.controller_model().num_active());
  if (allow_large || bytes <= kMaxRecordingMemory) return;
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
  Experiment experiment(config, source);
  CheckRecordingSize(config, experiment, source, options.allow_large);
  RequireWritableFolderFor(report.output_path);
  if (config.controller.predict) report.warnings = PredictRun(config).warnings;
  Recording rec;
  const auto start = std::chrono::steady_clock::now();
  const LoopResult result = experiment.Run(rec, options.progress);
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.status = result.status;
  report.message = result.message;
  report.samples = result.samples;
  report.metrics = MetricsOf(experiment, rec);
  ResultAttributes attr = ResultAttributesOf(config, result);
  attr.adaptation = experiment.adaptation();
  for (const auto& w : report.warnings) attr.warnings += (attr.warnings.empty() ? "" : "\n") + w;
  WriteResult(report.output_path, rec, report.metrics, attr, options.overwrite);
  return report;
}

RunReport RunExperimentFile(const std::string& config_path, const RunOptions& options) {
  const LoadedConfig loaded = LoadExperimentFile(config_path);
  return RunExperiment(loaded.config, loaded.source, options);
}

}  // namespace passivearm::experiments
