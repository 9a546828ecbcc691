// CSV recordings from a lab's logger, and the map that says how their columns become a
// passivearm/1 log (docs/import.md has the map's keys and an example).
//
// Every column value v becomes an SI value sign · v · scale + offset, where scale comes from the
// unit (deg → π/180, ms → 1e-3, A → torque_constant, ...) times the gear ratio for torques
// measured on the motor side. Several CSV files are one recording cut into pieces (a logger that
// rotates its files): they are read in order and their rows concatenated; time must increase
// across them, and a jump longer than the fit's gap threshold is a gap (fitted as separate
// segments). Bad input names the file, the line and the column.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "passivearm/experiments/io/result_file.hpp"

namespace passivearm::experiments {

struct CsvColumn {
  std::string column;   // header name in the CSV
  std::string unit;     // as written in the map
  double scale = 1.0;   // SI per CSV unit (including gear ratio and torque constant)
  double sign = 1.0;    // +1 or -1
  double offset = 0.0;  // SI, added after scaling
  double ToSI(double v) const { return sign * v * scale + offset; }
  double FromSI(double si) const { return (si - offset) / (sign * scale); }
};

struct CsvJoint {
  std::string name;  // label (default "q<i>")
  bool active = true;
  CsvColumn position;                 // required
  std::optional<CsvColumn> velocity;  // measured velocity
  // Commanded torque; on an active joint this or measured_torque is required. With only a
  // measured torque, it is also written as /control/tau (the torque that acted).
  std::optional<CsvColumn> torque;
  std::optional<CsvColumn> measured_torque;  // e.g. from a torque sensor
  std::optional<std::string> brake_column;   // passive joints; absent: released
  double brake_engaged_value = 1.0;          // cell value meaning "engaged"
};

struct CsvMap {
  std::string file;  // where it was read from (for messages)
  std::string text;  // the map file as written (recorded in the output)
  char delimiter = ',';
  std::string comment = "#";  // lines starting with it are skipped
  CsvColumn time;
  std::vector<CsvJoint> joints;
};

// Reads and validates a map (strict YAML: unknown keys, bad units, a torque on a passive joint
// or none on an active one are errors with FILE:LINE: key).
CsvMap LoadCsvMap(const std::string& path);

// A recording after import, in SI; `files` and `sha256` name its sources.
struct ImportedLog {
  // time, measured_q, tau, brake, segment (several files), and measured_qd / measured_tau
  // when the map has those columns
  LogData log;
  std::vector<std::string> files, sha256;
  std::vector<std::string> joint_names;
  std::vector<bool> active;
};

// Reads the files with the map. Throws InvalidInput "FILE:LINE:COLUMN: ..." for a missing
// column, a non-numeric or non-finite cell, a row with another number of fields than the
// header, non-increasing time; nothing is returned then.
ImportedLog ImportCsv(const std::vector<std::string>& files, const CsvMap& map);

// Writes the passivearm/1 layout (atomically; InvalidInput if `path` exists and !overwrite):
// the required datasets, /measured/qd and /measured/tau when present, and root attributes
// `source_files`, `source_sha256`, `map` besides the usual ones.
void WriteImported(const std::string& path, const ImportedLog& imported, const CsvMap& map,
                   bool overwrite);

// The inverse of the import: a log written the way the map describes, with `digits`
// significant digits per value (time with enough decimals to keep its jitter). Commanded torques
// of passive joints and velocities the log does not have are not written.
void ExportCsv(const LogData& log, const CsvMap& map, std::ostream& out, int digits = 9);

struct ImportCommand {
  std::vector<std::string> files;
  std::string map;
  std::string output;  // default: the first file with .h5
  bool overwrite = false;
};
// The commands report to `out`. 0, or throws InvalidInput (exit 2).
int RunImportCommand(const ImportCommand& command, std::ostream& out);

struct ExportCommand {
  std::string log, map, output;
  int digits = 9;
  bool overwrite = false;
};
int RunExportCommand(const ExportCommand& command, std::ostream& out);

}  // namespace passivearm::experiments
