// YAML <-> ExperimentConfig. Loading is strict (unknown keys, wrong types and out-of-range values
// are errors with file and line); emitting writes every field, defaults included, so that the
// saved config reproduces the run on its own.
#pragma once

#include <string>

#include "passivearm/experiments/config.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"

namespace passivearm::experiments {

struct LoadedConfig {
  ExperimentConfig config;
  SourceMap source;
};

// From a file; relative model_file paths are resolved against the file's directory.
LoadedConfig LoadExperimentFile(const std::string& path);
// From text (`file` names it in errors; `base_dir` resolves model_file; `origin` as ParseYaml's).
LoadedConfig LoadExperimentText(const std::string& text, const std::string& file,
                                const std::string& base_dir, YamlOrigin origin = YamlOrigin::kUser);

// A robot / model section on its own (a model file written by `passivearm fit`).
RobotConfig LoadRobotFile(const std::string& path);
RobotConfig ReadRobot(YamlMap map, const std::string& base_dir);

// A controller.adaptation section on its own (the Python AdaptiveController's keywords), with
// the same checks; `file` names it in errors.
AdaptationConfig LoadAdaptationText(const std::string& text, const std::string& file);

// The fully resolved config as YAML text.
std::string EmitExperiment(const ExperimentConfig& config);
std::string EmitRobot(const RobotConfig& robot);

}  // namespace passivearm::experiments
