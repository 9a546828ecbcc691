// `passivearm table`: the robustness comparison table from sweep summaries (docs/sweeps.md).
//
// Rows are scenarios: the combinations of the `by` axes' labels. Columns are controller variants
// × metrics: the combinations of the other grid axes' labels, each with every selected metric.
// A cell is mean ± sample standard deviation over the runs that share the row and the column (the
// Monte Carlo draws and seeds), over runs with status ok; failed runs are counted beside it.
// Where the sweep attached the paper's reported value to a row's runs, it is shown beside the
// row.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace passivearm::experiments {

// A sweep's summary.csv: a header and rows of cells.
struct SummaryCsv {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const;  // -1 if absent
};

// Reads summary.csv (or DIR/summary.csv); throws InvalidInput "FILE:LINE: ..." on a malformed one.
SummaryCsv ReadSummaryCsv(const std::string& path);

struct TableOptions {
  std::vector<std::string> by;       // row axes (default: the first grid axis)
  std::vector<std::string> metrics;  // metric columns or prefixes (default below)
  std::string format = "md";         // md | csv
  // si: every value as stored; mm: errors, rms, overshoot of x and y in mm, their drift in mm/s
  // (the paper's value too; the column's name says the unit).
  std::string units = "si";
};

// Default metrics: steady_state_error_true, rms_tracking_error, max_abs_torque, drift_velocity
// (every coordinate / joint of each).
std::string RobustnessTable(const std::vector<SummaryCsv>& summaries, const TableOptions& options);

struct TableCommand {
  std::vector<std::string> inputs;
  std::string by, metrics;  // comma-separated
  std::string format = "md";
  std::string units = "si";  // si | mm (TableOptions::units)
  std::string output;        // file (default: standard output)
  bool overwrite = false;    // replace an existing output file
};
int RunTableCommand(const TableCommand& command, std::ostream& out);

}  // namespace passivearm::experiments
