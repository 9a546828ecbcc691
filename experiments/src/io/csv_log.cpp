#include "passivearm/experiments/io/csv_log.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../sha256.hpp"
#include "../text_format.hpp"
#include "h5_writer.hpp"
#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/runner.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

// SI per unit, for each kind of column.
const std::map<std::string, double>& Units(const std::string& kind) {
  static const std::map<std::string, std::map<std::string, double>> units = {
      {"time", {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}}},
      {"position", {{"rad", 1.0}, {"deg", M_PI / 180.0}}},
      {"velocity", {{"rad/s", 1.0}, {"deg/s", M_PI / 180.0}}},
      {"torque", {{"N m", 1.0}, {"mN m", 1e-3}, {"A", 0.0}}},  // A: times torque_constant
  };
  return units.at(kind);
}

CsvColumn ReadColumn(YamlMap m, const std::string& kind, const std::string& default_unit) {
  CsvColumn c;
  c.column = m.RequireString("column");
  if (c.column.empty()) m.Fail("column", "expected a column name, got an empty string");
  std::vector<std::string> names;
  for (const auto& [u, s] : Units(kind)) names.push_back(u);
  c.unit = m.GetChoice("unit", default_unit, names);
  c.scale = Units(kind).at(c.unit);
  if (kind == "torque") {
    const double kt = m.GetDouble("torque_constant", 0.0);
    if (c.unit == "A") {
      if (!(kt > 0.0) || !std::isfinite(kt))
        m.Fail("torque_constant", "expected N m/A > 0 for a current column, got " + NumberText(kt));
      c.scale = kt;
    } else if (m.Has("torque_constant")) {
      m.Fail("torque_constant", "expected it only with unit A, got unit " + c.unit);
    }
    const double gear = m.GetDouble("gear_ratio", 1.0);
    if (!(gear > 0.0) || !std::isfinite(gear))
      m.Fail("gear_ratio", "expected a ratio > 0, got " + NumberText(gear));
    c.scale *= gear;
  }
  c.sign = m.GetDouble("sign", 1.0);
  if (c.sign != 1.0 && c.sign != -1.0)
    m.Fail("sign", "expected 1 or -1, got " + NumberText(c.sign));
  c.offset = kind == "time" ? 0.0 : m.GetDouble("offset", 0.0);
  if (!std::isfinite(c.offset)) m.Fail("offset", "expected a finite value");
  m.Finish();
  return c;
}

std::string ReadFile(const std::string& path) { return ReadTextFile(path, "csv", kMaxCsvBytes); }

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  std::string t = s.substr(a, b - a);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

std::vector<std::string> SplitFields(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == delimiter) {
      out.push_back(Trim(cur));
      cur.clear();
    } else {
      cur.push_back(ch);
    }
  }
  out.push_back(Trim(cur));
  return out;
}

// Every column the map reads, with what it is for (for messages).
struct Wanted {
  const CsvColumn* column;
  std::string role;
};

}  // namespace

CsvMap LoadCsvMap(const std::string& path) {
  CsvMap map;
  map.file = path;
  map.text = ReadFile(path);
  SourceMap source(path);
  const YAML::Node root = ParseYaml(map.text, path);
  YamlMap m(root, "", &source);
  const std::string delimiter = m.GetString("delimiter", ",");
  if (delimiter.size() != 1 || delimiter == "\"")
    m.Fail("delimiter",
           "expected one character (e.g. \",\", \";\", \"\\t\"), got '" + delimiter + "'");
  map.delimiter = delimiter[0];
  map.comment = m.GetString("comment", "#");
  map.time = ReadColumn(m.GetMap("time"), "time", "s");
  std::vector<YamlMap> joints = m.GetMapList("joints");
  if (joints.size() < 1 || joints.size() > static_cast<size_t>(kMaxJoints)) {
    m.Fail("joints", "expected 1 to " + std::to_string(kMaxJoints) + " joints, got " +
                         std::to_string(joints.size()));
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    YamlMap& j = joints[i];
    CsvJoint cj;
    cj.name = j.GetString("name", "q" + std::to_string(i + 1));
    cj.active = j.GetChoice("type", "active", {"active", "passive"}) == "active";
    cj.position = ReadColumn(j.GetMap("position"), "position", "rad");
    if (j.Has("velocity")) cj.velocity = ReadColumn(j.GetMap("velocity"), "velocity", "rad/s");
    if (j.Has("torque")) cj.torque = ReadColumn(j.GetMap("torque"), "torque", "N m");
    if (j.Has("measured_torque"))
      cj.measured_torque = ReadColumn(j.GetMap("measured_torque"), "torque", "N m");
    if (cj.active && !cj.torque && !cj.measured_torque)
      j.Fail("torque",
             "expected the commanded torque (or a measured_torque) column of an active joint, "
             "got neither");
    if (!cj.active && cj.torque)
      j.Fail("torque", "expected no commanded torque on a passive joint, got one");
    if (j.Has("brake")) {
      if (cj.active) j.Fail("brake", "expected brakes on passive joints only, got one here");
      YamlMap b = j.GetMap("brake");
      cj.brake_column = b.RequireString("column");
      cj.brake_engaged_value = b.GetDouble("engaged", 1.0);
      b.Finish();
    }
    j.Finish();
    map.joints.push_back(cj);
  }
  m.Finish();
  bool any_velocity = false, all_velocity = true, any_measured = false, all_measured = true;
  for (const CsvJoint& j : map.joints) {
    any_velocity |= j.velocity.has_value();
    all_velocity &= j.velocity.has_value();
    any_measured |= j.measured_torque.has_value();
    all_measured &= j.measured_torque.has_value() || !j.active;
  }
  if (any_velocity && !all_velocity)
    source.Fail("joints", "expected a velocity column on every joint or on none");
  if (any_measured && !all_measured)
    source.Fail("joints", "expected a measured_torque column on every active joint or on none");
  return map;
}

namespace {

// The mapped columns of every file, in SI, before they become a LogData.
struct ImportedColumns {
  explicit ImportedColumns(int n) : q(n), qd(n), tau(n), mtau(n), brake(n) {}
  std::vector<double> time;
  std::vector<int> segment;
  std::vector<std::vector<double>> q, qd, tau, mtau;  // per joint
  std::vector<std::vector<std::uint8_t>> brake;       // per joint
};

// The map's columns in the order a row is read: time, then per joint position, velocity,
// torque and measured torque where mapped.
std::vector<Wanted> WantedColumns(const CsvMap& map) {
  std::vector<Wanted> wanted = {{&map.time, "time"}};
  for (size_t i = 0; i < map.joints.size(); ++i) {
    const CsvJoint& j = map.joints[i];
    const std::string p = "joints[" + std::to_string(i) + "].";
    wanted.push_back({&j.position, p + "position"});
    if (j.velocity) wanted.push_back({&*j.velocity, p + "velocity"});
    if (j.torque) wanted.push_back({&*j.torque, p + "torque"});
    if (j.measured_torque) wanted.push_back({&*j.measured_torque, p + "measured_torque"});
  }
  return wanted;
}

// One CSV file, one segment with its own clock (time increases within it); errors name the
// file, line and column.
class CsvFileReader {
 public:
  CsvFileReader(const std::string& file, const CsvMap& map, const std::vector<Wanted>& wanted)
      : file_(file),
        map_(map),
        wanted_(wanted),
        index_(wanted.size(), -1),
        brake_index_(map.joints.size(), -1) {}

  void Read(const std::string& text, int segment, ImportedColumns& cols) {
    std::istringstream in(text);
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
      ++line_no_;
      const std::string trimmed = Trim(line);
      if (trimmed.empty()) continue;
      if (!map_.comment.empty() && trimmed.rfind(map_.comment, 0) == 0) continue;
      std::vector<std::string> fields = SplitFields(line, map_.delimiter);
      if (header_.empty()) {
        ReadHeader(std::move(fields));
        continue;
      }
      AppendRow(fields, segment, cols);
      ++rows;
    }
    if (header_.empty()) Fail(0, "expected a header line and rows, got no header");
    if (rows == 0) Fail(0, "expected rows after the header, got none");
  }

 private:
  [[noreturn]] void Fail(int column, const std::string& what) const {
    throw InvalidInput("csv", file_ + ":" + std::to_string(line_no_) +
                                  (column > 0 ? ":" + std::to_string(column) : "") + ": " + what);
  }

  void ReadHeader(std::vector<std::string> fields) {
    header_ = std::move(fields);
    auto find = [&](const std::string& name, const std::string& role) {
      for (size_t c = 0; c < header_.size(); ++c) {
        if (header_[c] == name) return static_cast<int>(c);
      }
      std::string names;
      for (const auto& h : header_) names += (names.empty() ? "" : ", ") + h;
      Fail(0, "expected a column '" + name + "' (" + role + " in " + map_.file +
                  "), got header: " + names);
    };
    for (size_t w = 0; w < wanted_.size(); ++w)
      index_[w] = find(wanted_[w].column->column, wanted_[w].role);
    for (size_t i = 0; i < map_.joints.size(); ++i) {
      if (map_.joints[i].brake_column)
        brake_index_[i] =
            find(*map_.joints[i].brake_column, "joints[" + std::to_string(i) + "].brake");
    }
  }

  double Number(const std::vector<std::string>& fields, int c, const std::string& role) const {
    const std::string& cell = fields[c];
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0')
      Fail(c + 1,
           "column '" + header_[c] + "' (" + role + "): expected a number, got '" + cell + "'");
    if (!std::isfinite(v))
      Fail(c + 1, "column '" + header_[c] + "' (" + role + "): expected a finite number, got '" +
                      cell + "'");
    return v;
  }

  void AppendRow(const std::vector<std::string>& fields, int segment, ImportedColumns& cols) {
    if (fields.size() != header_.size()) {
      Fail(0, "expected " + std::to_string(header_.size()) + " fields like the header, got " +
                  std::to_string(fields.size()));
    }
    std::vector<double> v(wanted_.size());
    for (size_t w = 0; w < wanted_.size(); ++w)
      v[w] = wanted_[w].column->ToSI(Number(fields, index_[w], wanted_[w].role));
    if (!(v[0] > last_time_)) {
      Fail(index_[0] + 1, "column '" + header_[index_[0]] +
                              "' (time): expected increasing time, got " + NumberText(v[0]) +
                              " s after " + NumberText(last_time_) + " s");
    }
    last_time_ = v[0];
    cols.time.push_back(v[0]);
    cols.segment.push_back(segment);
    size_t w = 1;
    for (size_t i = 0; i < map_.joints.size(); ++i) {
      const CsvJoint& j = map_.joints[i];
      cols.q[i].push_back(v[w++]);
      if (j.velocity) cols.qd[i].push_back(v[w++]);
      const double commanded = j.torque ? v[w++] : NAN;
      if (j.measured_torque) cols.mtau[i].push_back(v[w++]);
      // Without a commanded column the measured torque stands in for it (what acted).
      cols.tau[i].push_back(j.torque ? commanded : (j.measured_torque ? cols.mtau[i].back() : 0.0));
      std::uint8_t b = 0;
      if (brake_index_[i] >= 0) {
        const std::string role = "joints[" + std::to_string(i) + "].brake";
        const double cell = Number(fields, brake_index_[i], role);
        const double released = j.brake_engaged_value == 0 ? 1 : 0;  // as export writes it
        if (cell != j.brake_engaged_value && cell != released) {
          Fail(brake_index_[i] + 1, "column '" + header_[brake_index_[i]] + "' (" + role +
                                        "): expected " + Format("%g", j.brake_engaged_value) +
                                        " (engaged) or " + Format("%g", released) +
                                        " (released), got " + Format("%g", cell));
        }
        b = cell == j.brake_engaged_value;
      }
      cols.brake[i].push_back(b);
    }
  }

  const std::string& file_;
  const CsvMap& map_;
  const std::vector<Wanted>& wanted_;
  std::vector<std::string> header_;
  std::vector<int> index_, brake_index_;
  int line_no_ = 0;
  double last_time_ = -INFINITY;
};

// The columns as a log (one segment per file when there are several).
void AssembleLog(ImportedColumns& cols, const CsvMap& map, size_t files, ImportedLog& out) {
  const int n = static_cast<int>(map.joints.size());
  const Eigen::Index N = static_cast<Eigen::Index>(cols.time.size());
  LogData& log = out.log;
  log.schema = kSchema;
  log.time = Eigen::Map<Eigen::VectorXd>(cols.time.data(), N);
  if (files > 1) log.segment = Eigen::Map<Eigen::VectorXi>(cols.segment.data(), N);
  log.measured_q.resize(N, n);
  log.tau.resize(N, n);
  log.brake.resize(N, n);
  const bool has_qd = map.joints[0].velocity.has_value();
  bool has_mtau = false;
  for (const CsvJoint& j : map.joints) has_mtau |= j.measured_torque.has_value();
  if (has_qd) log.measured_qd = RowMatrix(N, n);
  if (has_mtau) log.measured_tau = RowMatrix::Zero(N, n);
  for (int i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < N; ++k) {
      log.measured_q(k, i) = cols.q[i][k];
      log.tau(k, i) = cols.tau[i][k];
      log.brake(k, i) = cols.brake[i][k];
      if (has_qd) (*log.measured_qd)(k, i) = cols.qd[i][k];
      if (map.joints[i].measured_torque) (*log.measured_tau)(k, i) = cols.mtau[i][k];
    }
    out.joint_names.push_back(map.joints[i].name);
    out.active.push_back(map.joints[i].active);
  }
}

}  // namespace

ImportedLog ImportCsv(const std::vector<std::string>& files, const CsvMap& map) {
  if (files.empty()) throw InvalidInput("CSV", "expected at least one CSV file, got none");
  const std::vector<Wanted> wanted = WantedColumns(map);
  ImportedColumns cols(static_cast<int>(map.joints.size()));
  ImportedLog out;
  for (const std::string& file : files) {
    const std::string text = ReadFile(file);
    out.files.push_back(fs::path(file).filename().string());
    out.sha256.push_back(Sha256Hex(text));
    CsvFileReader(file, map, wanted).Read(text, static_cast<int>(out.files.size()) - 1, cols);
  }
  AssembleLog(cols, map, files.size(), out);
  return out;
}

void WriteImported(const std::string& path, const ImportedLog& im, const CsvMap& map,
                   bool overwrite) {
  try {
    const LogData& log = im.log;
    h5::AtomicFile file(path, overwrite);
    H5::Group root = file.Root();
    h5::StringAttribute(root, "schema", kSchema);
    h5::StringAttribute(root, "config", "");
    h5::StringAttribute(root, "version", Version());
    h5::IntAttribute(root, "seed", 0);
    h5::StringAttribute(root, "status", "ok");
    h5::StringAttribute(root, "message", "imported by passivearm import");
    h5::StringAttribute(root, "warnings", "");
    h5::StringAttribute(root, "map", map.text);
    h5::StringListAttribute(root, "source_files", im.files);
    h5::StringListAttribute(root, "source_sha256", im.sha256);
    h5::StringListAttribute(root, "joint_names", im.joint_names);
    std::vector<std::string> types;
    for (bool a : im.active) types.push_back(a ? "active" : "passive");
    h5::StringListAttribute(root, "joint_types", types);
    const hsize_t N = log.time.size(), n = log.measured_q.cols();
    H5::Group top = file.Root();
    h5::WriteDoubles(top, "time", log.time.data(), N, 0, "s");
    H5::Group measured = file.MakeGroup("/measured");
    h5::WriteDoubles(measured, "q", log.measured_q.data(), N, n, "rad");
    if (log.measured_qd) h5::WriteDoubles(measured, "qd", log.measured_qd->data(), N, n, "rad/s");
    if (log.measured_tau) h5::WriteDoubles(measured, "tau", log.measured_tau->data(), N, n, "N m");
    if (log.segment.size()) {
      H5::Group top_again = file.Root();
      h5::Write(top_again, "segment", H5::PredType::NATIVE_INT, H5::PredType::STD_I32LE,
                log.segment.data(), N, 0,
                "index into source_files; each segment has its own clock");
    }
    H5::Group control = file.MakeGroup("/control");
    h5::WriteDoubles(control, "tau", log.tau.data(), N, n, "N m");
    h5::Write(control, "brake", H5::PredType::NATIVE_UINT8, H5::PredType::STD_U8LE,
              log.brake.data(), N, n, "1 = engaged");
    file.Commit();
  } catch (const H5::Exception& e) {
    throw IoError(std::string(path) + ": HDF5 failed: " + e.getDetailMsg());
  }
}

void ExportCsv(const LogData& log, const CsvMap& map, std::ostream& out, int digits) {
  const int n = static_cast<int>(map.joints.size());
  if (log.segment.size() && log.segment.minCoeff() != log.segment.maxCoeff()) {
    ThrowExpected(
        "log", "a log of one segment (a CSV file has one clock)",
        std::to_string(log.segment.maxCoeff() - log.segment.minCoeff() + 1) + " segments");
  }
  if (log.measured_q.cols() != n) {
    ThrowExpected("map", std::to_string(log.measured_q.cols()) + " joints like the log",
                  std::to_string(n));
  }
  const char d = map.delimiter;
  out << map.time.column;
  for (const CsvJoint& j : map.joints) {
    out << d << j.position.column;
    if (j.velocity && log.measured_qd) out << d << j.velocity->column;
    if (j.torque) out << d << j.torque->column;
    if (j.brake_column) out << d << *j.brake_column;
  }
  out << "\n";
  char buf[64];
  auto put = [&](double v, int prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    out << buf;
  };
  for (Eigen::Index k = 0; k < log.time.size(); ++k) {
    put(map.time.FromSI(log.time[k]), digits + 3);
    for (int i = 0; i < n; ++i) {
      const CsvJoint& j = map.joints[i];
      out << d;
      put(j.position.FromSI(log.measured_q(k, i)), digits);
      if (j.velocity && log.measured_qd) {
        out << d;
        put(j.velocity->FromSI((*log.measured_qd)(k, i)), digits);
      }
      if (j.torque) {
        out << d;
        put(j.torque->FromSI(log.tau(k, i)), digits);
      }
      if (j.brake_column) {
        out << d;
        put(log.brake(k, i) ? j.brake_engaged_value : (j.brake_engaged_value == 0 ? 1 : 0), 6);
      }
    }
    out << "\n";
  }
}

int RunImportCommand(const ImportCommand& cmd, std::ostream& report) {
  const CsvMap map = LoadCsvMap(cmd.map);
  const std::string out =
      cmd.output.empty() ? fs::path(cmd.files[0]).replace_extension(".h5").string() : cmd.output;
  RequireNewOrOverwrite(out, cmd.overwrite);
  RequireWritableFolderFor(out);
  const ImportedLog im = ImportCsv(cmd.files, map);
  WriteImported(out, im, map, cmd.overwrite);
  double span = 0.0;
  Eigen::Index first = 0;
  for (Eigen::Index k = 0; k < im.log.time.size(); ++k) {
    const bool end = k + 1 == im.log.time.size() ||
                     (im.log.segment.size() && im.log.segment[k + 1] != im.log.segment[k]);
    if (end) {
      span += im.log.time[k] - im.log.time[first];
      first = k + 1;
    }
  }
  report << Format(
      "imported %zu file(s) as %zu segment(s), %lld samples of %zu joints, %.3f s -> %s\n",
      cmd.files.size(), cmd.files.size(), static_cast<long long>(im.log.time.size()),
      map.joints.size(), span, out.c_str());
  return 0;
}

int RunExportCommand(const ExportCommand& cmd, std::ostream& report) {
  const CsvMap map = LoadCsvMap(cmd.map);
  const LogData log = ReadLog(cmd.log);
  RequireNewOrOverwrite(cmd.output, cmd.overwrite);
  RequireWritableFolderFor(cmd.output);
  std::ostringstream os;
  ExportCsv(log, map, os, cmd.digits);
  WriteFileAtomically(cmd.output, os.str(), cmd.overwrite);
  report << Format("exported %lld samples -> %s\n", static_cast<long long>(log.time.size()),
                   cmd.output.c_str());
  return 0;
}

}  // namespace passivearm::experiments
