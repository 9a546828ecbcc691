// Runs one experiment config end to end: load, build, simulate, compute metrics, write HDF5.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "passivearm/experiments/config.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/metrics.hpp"
#include "passivearm/experiments/source_map.hpp"
#include "passivearm/sim/digital_loop.hpp"

namespace passivearm::experiments {

// Runs whose recording would take more than this are refused unless allowed (--allow-large).
inline constexpr double kMaxRecordingMemory = 2.0 * 1024 * 1024 * 1024;  // 2 GiB

struct RunOptions {
  std::string output_dir = "out";
  bool overwrite = false;
  bool allow_large = false;              // no limit on the recording's size
  std::function<void(double)> progress;  // fraction done, may be empty
};

struct RunReport {
  std::string config_path;
  std::string output_path;
  RunStatus status = RunStatus::kOk;  // how the run ended (ToString: its name in the file)
  std::string message;
  Metrics metrics;
  double wall_seconds = 0.0;
  int samples = 0;
  std::vector<std::string> warnings;  // from the prediction before the run
};

// Version string of this build.
const char* Version();

// Bad input (config, or an existing output without overwrite) throws InvalidInput/ConfigError
// before anything is written. A run that stops early still writes its file (status says why).
RunReport RunExperimentFile(const std::string& config_path, const RunOptions& options);
// The root attributes of a run's result file: its resolved config, version, seed, integrator
// and the loop's status and message.
ResultAttributes ResultAttributesOf(const ExperimentConfig& config, const LoopResult& result);
// The same with the config already emitted (EmitExperiment(config)): a sweep emits it once per
// run, for its hash, and yaml-cpp's emitter costs as much as writing the run's HDF5 datasets.
ResultAttributes ResultAttributesOf(const ExperimentConfig& config, std::string emitted_config,
                                    const LoopResult& result);

// The run's wall time, estimated from its config before it starts: samples × the plant's cost
// per sample, from bench_plant's rates on the paper's arm (fixed steps: 0.9 µs a step,
// sample_time / fixed_step steps a sample; adaptive: 5.5 µs a sample, cvode_bdf 17 µs), times
// (n / 2)² for n joints. An order of magnitude, meant to catch a config that would run for
// days, not to predict.
double EstimateRunSeconds(const ExperimentConfig& config, const Experiment& experiment);
inline constexpr double kMaxRunSeconds = 3600.0;

// Throws ConfigError at `duration` if the run's recording would exceed kMaxRecordingMemory or
// its estimated time kMaxRunSeconds, unless allow_large (before anything is allocated).
void CheckRunSize(const ExperimentConfig& config, const Experiment& experiment,
                  const SourceMap& source, bool allow_large);

RunReport RunExperiment(const ExperimentConfig& config, const SourceMap& source,
                        const RunOptions& options);

// A run held in memory: what RunExperiment writes, before it is written (the Python module's
// `run`). WriteResult(path, recording, metrics, attributes, overwrite) makes the same file.
struct SimulatedRun {
  Recording recording;
  LoopResult result;
  Metrics metrics;
  ResultAttributes attributes;
  std::vector<std::string> warnings;
  double wall_seconds = 0.0;
};
// Checks the size as RunExperiment does (ConfigError), predicts when the config asks, runs.
SimulatedRun SimulateExperiment(const ExperimentConfig& config, const SourceMap& source,
                                bool allow_large, const std::function<void(double)>& progress = {});

}  // namespace passivearm::experiments
