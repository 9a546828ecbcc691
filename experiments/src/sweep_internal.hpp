// Internal: what the sweep's files share (spec, expansion, pool, MPI, summary).
#pragma once

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/source_map.hpp"
#include "passivearm/experiments/sweep.hpp"

namespace passivearm::experiments::sweep_internal {

using Clock = std::chrono::steady_clock;

// Dotted path with optional [i] indices: "sensors.encoder_counts[1]".
struct PathStep {
  std::string key;
  int index = -1;
};
// Throws ConfigError at `where` for a malformed path.
std::vector<PathStep> ParsePath(const std::string& path, const SourceMap& source,
                                const std::string& where);
// Sets (or, for a null value, removes) the key at `path`, creating maps and list entries.
void SetPath(YAML::Node root, const std::string& path, const YAML::Node& value);
// A value as YAML text and back: the spec keeps YAML out of its public header.
std::string ToText(const YAML::Node& n);
YAML::Node FromText(const std::string& text);
std::string Scalar(const YAML::Node& n);       // a scalar's text, else flow YAML
double NumberOf(const YAML::Node& n);          // NaN unless a number
double NumberOfText(const std::string& text);  // the same for a scalar's text

std::string Csv(const std::string& s);  // quoted when it holds , " or a newline
std::string Number(double v);           // %.10g, empty for NaN

// The summary metrics as "name=value" lines (the sweep_metrics attribute) and back.
std::string EncodeMetrics(const std::map<std::string, double>& m);
std::map<std::string, double> DecodeMetrics(const std::string& text);
// True when a stored row holds every metric MetricColumns writes (a file from an older
// passivearm may lack one; resume reruns it).
bool HasEveryMetric(const std::map<std::string, double>& metrics);

// A run simulated, waiting to be written.
struct Finished {
  size_t slot = 0;
  SweepRowResult row;
  std::string path, hash, config;
  Recording rec;
  Metrics metrics;
  AdaptationTruth adaptation;
  ExperimentConfig cfg;
  LoopResult loop;
  bool write = false;
};
// Builds and runs one run; never throws (a failure is the row's status).
Finished Simulate(const SweepSpec& spec, const SweepRun& run, size_t slot, const std::string& dir,
                  bool allow_large);
// Writes a finished run's file (the one thread that calls HDF5); errors become the row's.
void WriteFinished(Finished& f);
SweepSummary EmptySummary(const SweepSpec& spec, size_t runs);
// Ranks the launcher started (mpirun sets these), 1 without one.
int LauncherRanks();

}  // namespace passivearm::experiments::sweep_internal
