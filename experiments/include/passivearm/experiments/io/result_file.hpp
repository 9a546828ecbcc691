// HDF5 result files, schema "passivearm/1" (docs/results.md has the layout and the
// schema-version policy). Files are written atomically (a temporary file in the same folder,
// then a rename) with object time tracking off, so the same run gives the same bytes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "passivearm/experiments/metrics.hpp"
#include "passivearm/sim/recording.hpp"

namespace passivearm::experiments {

inline constexpr const char* kSchema = "passivearm/1";

struct ResultAttributes {
  std::string config;   // fully resolved YAML
  std::string version;  // passivearm version
  std::uint64_t seed = 0;
  std::string status = "ok";
  std::string message;
  std::string integrator;
  std::string warnings;                      // newline-separated, from the prediction
  std::map<std::string, std::string> extra;  // further root attributes (e.g. a sweep's config_hash)
  AdaptationTruth adaptation;  // with online adaptation: /adaptation's names, truth, truth_from
};

// The string root attribute `name` of an HDF5 file ("" if absent or unreadable).
std::string ReadRootAttribute(const std::string& path, const std::string& name);

// Throws InvalidInput("output", ...) if `path` exists and !overwrite; std::runtime_error if
// HDF5 fails (the temporary file is removed and nothing is left under `path`).
void WriteResult(const std::string& path, const Recording& recording, const Metrics& metrics,
                 const ResultAttributes& attributes, bool overwrite);

// What any log holds (simulated or imported), plus the simulator's extras when present.
struct LogData {
  std::string schema, config, status, message;
  Eigen::VectorXd time;
  RowMatrix measured_q, tau;
  RowMatrixU8 brake;
  // Recording segment per sample (/segment, e.g. one per imported file, each with its own
  // clock); empty: one segment.
  Eigen::VectorXi segment;
  std::optional<RowMatrix> measured_tau;  // /measured/tau (a torque sensor or motor current)
  std::optional<RowMatrix> measured_qd, state_q, state_qd, tau_applied, p;
  std::vector<std::string> coordinate_names;
  std::map<std::string, Eigen::VectorXd> metrics;
};

// Reads a log; throws InvalidInput("<file>: ...") naming a missing dataset, a wrong shape,
// mismatched lengths or a wrong schema.
// With `extras` false only the required datasets are read (what `fit` may use).
LogData ReadLog(const std::string& path, bool extras = true);

// True if `path` is an HDF5 file whose root has the given attribute (e.g. a complete result).
bool HasRootAttribute(const std::string& path, const std::string& name);

}  // namespace passivearm::experiments
