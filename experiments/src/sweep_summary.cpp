// The summary files of a sweep: summary.csv and summary.h5.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "io/h5_writer.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/model/random.hpp"
#include "sha256.hpp"
#include "sweep_internal.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
namespace sweep_internal {

namespace fs = std::filesystem;

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string Number(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

}  // namespace sweep_internal

using namespace sweep_internal;
namespace fs = std::filesystem;

void WriteSweepSummary(const std::string& dir, const SweepSummary& summary) {
  try {
    // Columns: the union of every run's metrics and paper values, sorted.
    std::set<std::string> metric_names, paper_names;
    for (const SweepRowResult& r : summary.rows) {
      for (const auto& [k, v] : r.metrics) metric_names.insert(k);
      for (const auto& [k, v] : r.run.paper) paper_names.insert(k);
    }
    const fs::path csv_path = fs::path(dir) / "summary.csv";
    {
      std::ostringstream os;
      os << "index,name,status,message,sample,skipped,wall_seconds";
      for (size_t a = 0; a < summary.axis_names.size(); ++a)
        os << ","
           << Csv((a < summary.axis_random.size() && summary.axis_random[a] ? "draw:" : "axis:") +
                  summary.axis_names[a]);
      for (const auto& a : summary.axis_names) os << "," << Csv("value:" + a);
      for (const auto& p : paper_names) os << "," << Csv("paper:" + p);
      for (const auto& m : metric_names) os << "," << Csv(m);
      os << "\n";
      for (const SweepRowResult& r : summary.rows) {
        os << r.run.index << "," << r.run.name << "," << Csv(r.status) << "," << Csv(r.message)
           << "," << r.run.sample << "," << (r.skipped ? 1 : 0) << "," << Number(r.wall_seconds);
        for (size_t a = 0; a < summary.axis_names.size(); ++a)
          os << "," << Csv(a < r.run.labels.size() ? r.run.labels[a] : "");
        for (size_t a = 0; a < summary.axis_names.size(); ++a)
          os << "," << (a < r.run.values.size() ? Number(r.run.values[a]) : "");
        for (const auto& p : paper_names) {
          auto it = r.run.paper.find(p);
          os << "," << (it == r.run.paper.end() ? "" : Number(it->second));
        }
        for (const auto& m : metric_names) {
          auto it = r.metrics.find(m);
          os << "," << (it == r.metrics.end() ? "" : Number(it->second));
        }
        os << "\n";
      }
      WriteFileAtomically(csv_path.string(), os.str(), /*overwrite=*/true);
    }
    h5::AtomicFile file((fs::path(dir) / "summary.h5").string(), /*overwrite=*/true);
    H5::Group root = file.Root();
    h5::StringAttribute(root, "schema", "passivearm-sweep/1");
    h5::StringAttribute(root, "version", Version());
    h5::StringListAttribute(root, "axes", summary.axis_names);
    H5::Group g = file.MakeGroup("/runs");
    const size_t N = summary.rows.size();
    std::vector<std::string> names(N), status(N), message(N);
    std::vector<double> index(N), wall(N);
    for (size_t i = 0; i < N; ++i) {
      names[i] = summary.rows[i].run.name;
      status[i] = summary.rows[i].status;
      message[i] = summary.rows[i].message;
      index[i] = summary.rows[i].run.index;
      wall[i] = summary.rows[i].wall_seconds;
    }
    h5::WriteDoubles(g, "index", index.data(), N, 0, "1");
    h5::WriteStrings(g, "name", names, "");
    h5::WriteStrings(g, "status", status, "");
    h5::WriteStrings(g, "message", message, "");
    h5::WriteDoubles(g, "wall_seconds", wall.data(), N, 0, "s");
    H5::Group axes = file.MakeGroup("/axes");
    for (size_t a = 0; a < summary.axis_names.size(); ++a) {
      std::vector<std::string> labels(N);
      std::vector<double> values(N);
      for (size_t i = 0; i < N; ++i) {
        labels[i] = a < summary.rows[i].run.labels.size() ? summary.rows[i].run.labels[a] : "";
        values[i] = a < summary.rows[i].run.values.size() ? summary.rows[i].run.values[a] : NAN;
      }
      H5::Group ag = file.MakeGroup("/axes/" + std::to_string(a));
      h5::StringAttribute(ag, "name", summary.axis_names[a]);
      h5::WriteStrings(ag, "label", labels, "");
      h5::WriteDoubles(ag, "value", values.data(), N, 0, "as the key");
    }
    H5::Group mg = file.MakeGroup("/metrics");
    for (const auto& m : metric_names) {
      std::vector<double> v(N, NAN);
      for (size_t i = 0; i < N; ++i) {
        auto it = summary.rows[i].metrics.find(m);
        if (it != summary.rows[i].metrics.end()) v[i] = it->second;
      }
      h5::WriteDoubles(mg, m, v.data(), N, 0, "SI (see docs/results.md)");
    }
    file.Commit();
  } catch (const H5::Exception& e) {
    throw IoError(std::string((dir + "/summary.h5")) + ": HDF5 failed: " + e.getDetailMsg());
  }
}

}  // namespace passivearm::experiments
