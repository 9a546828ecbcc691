#include "passivearm/experiments/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/metrics.hpp"
#include "passivearm/model/error.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitCsvLine(const std::string& line, bool& ok) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  ok = true;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  ok = !quoted;
  return out;
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string Format(double mean, double sd, int n, const std::string& format) {
  char buf[96];
  if (n == 0) return "";
  if (n == 1 || format == "csv")
    std::snprintf(buf, sizeof(buf), n == 1 ? "%.3g" : "%.4g +- %.2g", mean, sd);
  else
    std::snprintf(buf, sizeof(buf), "%.3g ± %.2g", mean, sd);
  return buf;
}

}  // namespace

int SummaryCsv::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

SummaryCsv ReadSummaryCsv(const std::string& input) {
  SummaryCsv s;
  s.file = fs::is_directory(input) ? (fs::path(input) / "summary.csv").string() : input;
  std::ifstream in(s.file);
  if (!in)
    throw InvalidInput("RESULTS", s.file + ": expected a sweep summary.csv, got no such file");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    bool ok = true;
    std::vector<std::string> cells = SplitCsvLine(line, ok);
    if (!ok)
      throw InvalidInput("RESULTS",
                         s.file + ":" + std::to_string(line_no) + ": expected closed quotes");
    if (s.header.empty()) {
      s.header = cells;
      if (s.Column("status") < 0 || s.Column("name") < 0)
        throw InvalidInput("RESULTS",
                           s.file + ":1: expected a sweep summary header (name, status, ...)");
      continue;
    }
    if (cells.size() != s.header.size()) {
      throw InvalidInput("RESULTS", s.file + ":" + std::to_string(line_no) + ": expected " +
                                        std::to_string(s.header.size()) +
                                        " fields like the header, got " +
                                        std::to_string(cells.size()));
    }
    s.rows.push_back(std::move(cells));
  }
  if (s.header.empty())
    throw InvalidInput("RESULTS", s.file + ": expected a header, got an empty file");
  return s;
}

namespace {

// A table column: one metric, or one merged from several coordinates' columns.
struct MetricColumn {
  std::string name;
  std::vector<std::string> sources;  // summary columns, first non-empty wins
};

// Each selected metric prefix is a column; a prefix whose runs each have at most one coordinate
// (e.g. y in one step and x in another) is one merged column, otherwise one per coordinate.
std::vector<MetricColumn> SelectMetricColumns(const std::vector<SummaryCsv>& summaries,
                                              const std::set<std::string>& metric_set,
                                              const std::vector<std::string>& prefixes) {
  std::vector<MetricColumn> metrics;
  for (const std::string& p : prefixes) {
    std::vector<std::string> matching;
    for (const std::string& m : metric_set) {
      if (m == p || m.rfind(p + "[", 0) == 0) matching.push_back(m);
    }
    if (matching.empty()) {
      std::string names;
      for (const auto& m : metric_set) names += (names.empty() ? "" : ", ") + m;
      ThrowExpected("--metrics", "metrics of the summary (" + names + ")", "'" + p + "'");
    }
    bool single = true;
    for (const SummaryCsv& s : summaries) {
      for (const auto& row : s.rows) {
        int present = 0;
        for (const std::string& m : matching) {
          const int c = s.Column(m);
          present += c >= 0 && !row[c].empty();
        }
        single = single && present <= 1;
      }
    }
    if (single && matching.size() > 1) {
      metrics.push_back({p, matching});
    } else {
      for (const std::string& m : matching) metrics.push_back({m, {m}});
    }
  }
  return metrics;
}

// The factor a summary column's values are shown with: with units "mm", the metrics of a
// Cartesian coordinate (x, y) in mm (mm/s for the drift); everything else as stored (SI).
double ShownScale(const std::string& column, const std::string& units) {
  if (units != "mm") return 1.0;
  const size_t open = column.find('[');
  if (open == std::string::npos) return 1.0;
  const std::string base = column.substr(0, open), coordinate = column.substr(open + 1);
  const bool length = coordinate == "x]" || coordinate == "y]";
  for (const char* m : {"steady_state_error_measured", "steady_state_error_true",
                        "rms_tracking_error", "overshoot", "drift_velocity"}) {
    if (base == m) return length ? 1e3 : 1.0;
  }
  return 1.0;
}

// The unit shown after a column's name: with units "mm" every column says its unit; with "si"
// none does (docs/results.md has them).
std::string ShownUnit(const std::vector<std::string>& sources, const std::string& units) {
  if (units != "mm" || sources.empty()) return "";
  const std::string& m = sources[0];
  bool scaled = true;
  for (const std::string& src : sources) scaled = scaled && ShownScale(src, units) != 1.0;
  if (scaled) return m.rfind("drift_velocity", 0) == 0 ? " [mm/s]" : " [mm]";
  if (m.rfind("settling_time", 0) == 0 || m.rfind("adaptation_time", 0) == 0) return " [s]";
  if (m.rfind("max_abs_torque", 0) == 0) return " [N m]";
  if (m.rfind("adaptation_final_error", 0) == 0) return " [1]";
  for (const std::string& src : sources) {
    if (src.find("[x]") != std::string::npos || src.find("[y]") != std::string::npos) return "";
  }
  return m.rfind("drift_velocity", 0) == 0 ? " [rad/s]" : " [rad]";
}

// The runs sorted into cells: (row key, column key, metric) -> values, with the paper's values
// and the run counts per row.
struct TableCells {
  struct Cell {
    std::vector<double> v;
    int failed = 0;
  };
  std::vector<std::string> row_keys, col_keys;
  std::map<std::string, std::map<std::string, std::string>> paper;  // row -> metric -> value
  std::map<std::tuple<std::string, std::string, std::string>, Cell> cells;
  std::map<std::string, std::pair<int, int>> runs_of_row;  // runs, failed
};

TableCells CollectCells(const std::vector<SummaryCsv>& summaries,
                        const std::vector<std::string>& by,
                        const std::vector<std::string>& variant_axes,
                        const std::vector<MetricColumn>& metrics, const std::string& units) {
  TableCells t;
  auto key_of = [](const SummaryCsv& s, const std::vector<std::string>& row,
                   const std::vector<std::string>& axes) {
    std::string k;
    for (const std::string& a : axes) {
      const int c = s.Column("axis:" + a);
      k += (k.empty() ? "" : " / ") + (c >= 0 ? row[c] : std::string("-"));
    }
    return k.empty() ? std::string("all") : k;
  };
  for (const SummaryCsv& s : summaries) {
    const int status = s.Column("status");
    for (const auto& row : s.rows) {
      const std::string rk = key_of(s, row, by), ck = key_of(s, row, variant_axes);
      if (std::find(t.row_keys.begin(), t.row_keys.end(), rk) == t.row_keys.end())
        t.row_keys.push_back(rk);
      if (std::find(t.col_keys.begin(), t.col_keys.end(), ck) == t.col_keys.end())
        t.col_keys.push_back(ck);
      for (size_t c = 0; c < s.header.size(); ++c) {
        if (s.header[c].rfind("paper:", 0) == 0 && !row[c].empty()) {
          const std::string metric = s.header[c].substr(6);
          const double scale = ShownScale(metric, units);
          std::string unit = ShownUnit({metric}, units);  // " [mm]" -> " mm"
          if (!unit.empty()) unit = " " + unit.substr(2, unit.size() - 3);
          t.paper[rk][metric] =
              scale == 1.0
                  ? row[c]
                  : Format(std::strtod(row[c].c_str(), nullptr) * scale, 0, 1, "md") + unit;
        }
      }
      const bool ok = row[status] == "ok";
      t.runs_of_row[rk].first += 1;
      t.runs_of_row[rk].second += !ok;
      for (const MetricColumn& m : metrics) {
        TableCells::Cell& cell = t.cells[{rk, ck, m.name}];
        if (!ok) {
          ++cell.failed;
          continue;
        }
        for (const std::string& src : m.sources) {
          const int c = s.Column(src);
          if (c >= 0 && !row[c].empty()) {
            cell.v.push_back(std::strtod(row[c].c_str(), nullptr) * ShownScale(src, units));
            break;
          }
        }
      }
    }
  }
  return t;
}

// One table row, as Markdown or as CSV (quoted where needed).
void EmitRow(std::ostream& os, const std::vector<std::string>& cells_out, bool md) {
  if (md) {
    os << "|";
    for (const auto& c : cells_out) os << " " << c << " |";
    os << "\n";
  } else {
    for (size_t i = 0; i < cells_out.size(); ++i) {
      std::string c = cells_out[i];
      if (c.find_first_of(",\"") != std::string::npos) {
        std::string q = "\"";
        for (char ch : c) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        c = q + "\"";
      }
      os << (i ? "," : "") << c;
    }
    os << "\n";
  }
}

}  // namespace

std::string RobustnessTable(const std::vector<SummaryCsv>& summaries, const TableOptions& o) {
  Require(o.format == "md" || o.format == "csv", "--format", "md or csv", o.format);
  // Grid axes (in the first summary's order) and metric columns present anywhere.
  std::vector<std::string> grid;
  std::set<std::string> metric_set;
  for (const SummaryCsv& s : summaries) {
    for (const std::string& h : s.header) {
      if (h.rfind("axis:", 0) == 0) {
        const std::string a = h.substr(5);
        if (std::find(grid.begin(), grid.end(), a) == grid.end()) grid.push_back(a);
      } else if (h.find('[') != std::string::npos || h.rfind("adaptation_", 0) == 0) {
        metric_set.insert(h);
      }
    }
  }
  std::vector<std::string> by = o.by;
  if (by.empty() && !grid.empty()) by = {grid[0]};
  for (const std::string& b : by) {
    if (std::find(grid.begin(), grid.end(), b) == grid.end()) {
      std::string names;
      for (const auto& g : grid) names += (names.empty() ? "" : ", ") + g;
      ThrowExpected("--by", "a grid axis of the sweep (" + names + ")", "'" + b + "'");
    }
  }
  std::vector<std::string> variant_axes;
  for (const std::string& g : grid) {
    if (std::find(by.begin(), by.end(), g) == by.end()) variant_axes.push_back(g);
  }
  const std::vector<std::string> prefixes =
      o.metrics.empty() ? std::vector<std::string>{"steady_state_error_true", "rms_tracking_error",
                                                   "max_abs_torque", "drift_velocity"}
                        : o.metrics;
  const std::vector<MetricColumn> metrics = SelectMetricColumns(summaries, metric_set, prefixes);
  Require(o.units == "si" || o.units == "mm", "--units", "si or mm", o.units);
  const TableCells t = CollectCells(summaries, by, variant_axes, metrics, o.units);
  const bool md = o.format == "md";
  std::ostringstream os;
  std::string by_name;
  for (const auto& b : by) by_name += (by_name.empty() ? "" : " / ") + b;
  const bool has_paper = !t.paper.empty();
  std::vector<std::string> header = {by_name.empty() ? "scenario" : by_name};
  if (has_paper) header.push_back("paper");
  for (const std::string& ck : t.col_keys) {
    for (const MetricColumn& m : metrics)
      header.push_back((t.col_keys.size() > 1 || ck != "all" ? ck + ": " : "") + m.name +
                       ShownUnit(m.sources, o.units));
  }
  header.push_back("runs");
  EmitRow(os, header, md);
  if (md) {
    os << "|";
    for (size_t i = 0; i < header.size(); ++i) os << "---|";
    os << "\n";
  }
  for (const std::string& rk : t.row_keys) {
    std::vector<std::string> out = {rk};
    if (has_paper) {
      std::string p;
      if (const auto row = t.paper.find(rk); row != t.paper.end()) {
        for (const auto& [m, v] : row->second) p += (p.empty() ? "" : "; ") + m + " = " + v;
      }
      out.push_back(p.empty() ? "-" : p);
    }
    for (const std::string& ck : t.col_keys) {
      for (size_t mi = 0; mi < metrics.size(); ++mi) {
        const auto it = t.cells.find({rk, ck, metrics[mi].name});
        if (it == t.cells.end()) {
          out.push_back("");
          continue;
        }
        const TableCells::Cell& c = it->second;
        const SampleStatistics st = MeanAndSd(c.v);
        std::string text = Format(st.mean, st.sd, static_cast<int>(c.v.size()), o.format);
        if (c.failed) text += " (" + std::to_string(c.failed) + " failed)";
        out.push_back(text);
      }
    }
    const auto [runs, failed] = t.runs_of_row.at(rk);
    // The row's runs, and (Markdown) how many fall in each column when they split evenly.
    const int columns = static_cast<int>(t.col_keys.size());
    std::string count = std::to_string(runs);
    if (md && columns > 1 && runs % columns == 0)
      count += " (" + std::to_string(runs / columns) + " per column)";
    out.push_back(count + (failed ? " (" + std::to_string(failed) + " failed)" : ""));
    EmitRow(os, out, md);
  }
  return os.str();
}

int RunTableCommand(const TableCommand& cmd, std::ostream& report) {
  if (cmd.inputs.empty()) throw InvalidInput("RESULTS", "expected at least one summary, got none");
  std::vector<SummaryCsv> s;
  for (const auto& in : cmd.inputs) s.push_back(ReadSummaryCsv(in));
  TableOptions o;
  o.by = SplitList(cmd.by);
  o.metrics = SplitList(cmd.metrics);
  o.format = cmd.format;
  o.units = cmd.units;
  if (!cmd.output.empty()) {
    RequireNewOrOverwrite(cmd.output, cmd.overwrite);
    RequireWritableFolderFor(cmd.output);
  }
  const std::string table = RobustnessTable(s, o);
  if (cmd.output.empty()) {
    report << Format("%s", table.c_str());
  } else {
    WriteFileAtomically(cmd.output, table, cmd.overwrite);
    report << Format("table -> %s\n", cmd.output.c_str());
  }
  return 0;
}

}  // namespace passivearm::experiments
