#include "passivearm/experiments/io/result_file.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "h5_writer.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

using h5::IntAttribute;
using h5::NumberAttribute;
using h5::StringAttribute;
using h5::StringListAttribute;
using h5::Utf8String;

H5::DataSet Dataset(H5::Group& loc, const std::string& name, const H5::PredType& mem,
                    const H5::PredType& file_type, const void* data, hsize_t rows, hsize_t cols,
                    const std::string& units) {
  return h5::Write(loc, name, mem, file_type, data, rows, cols, units);
}

H5::DataSet Doubles(H5::Group& loc, const std::string& name, const RowMatrix& m,
                    const std::string& units) {
  return h5::WriteDoubles(loc, name, m.data(), m.rows(), m.cols(), units);
}

H5::DataSet Vector1(H5::Group& loc, const std::string& name, const Eigen::VectorXd& v,
                    const std::string& units) {
  return h5::WriteDoubles(loc, name, v.data(), v.size(), 0, units);
}

std::string JointUnits(int n, const char* unit) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + std::string(unit);
  return s;
}

std::string CoordinateUnits(const std::vector<std::string>& names, bool rate = false,
                            bool accel = false) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i)
    s += (i ? ", " : "") + CoordinateUnit(names[i], rate, accel);
  return s;
}

// A Recording's extension series at its path (groups made as needed): one value per sample, or
// N x columns with the column names as attribute `names`.
void WriteSeries(h5::AtomicFile& file, const RecordedSeries& s) {
  const size_t slash = s.path.rfind('/');
  const std::string group = slash == 0 ? "/" : s.path.substr(0, slash);
  H5::Group g = file.OpenOrMakeGroup(group);
  const std::string name = s.path.substr(slash + 1);
  if (s.columns.empty()) {
    h5::WriteDoubles(g, name, s.values.data(), s.values.rows(), 0, s.unit);
    return;
  }
  H5::DataSet ds = Doubles(g, name, s.values, s.unit);
  StringListAttribute(ds, "names", s.columns);
}

void WriteMetrics(h5::AtomicFile& file, const Metrics& m) {
  H5::Group g = file.MakeGroup("/metrics");
  NumberAttribute(g, "final_window", m.final_window);
  NumberAttribute(g, "settling_band", m.settling_band);
  StringListAttribute(g, "controlled", m.controlled);
  StringListAttribute(g, "compensating", m.compensating);
  auto put = [&](const char* name, const Eigen::VectorXd& v, const std::string& units,
                 const std::string& definition, const std::vector<std::string>& over) {
    H5::DataSet ds = Vector1(g, name, v, units);
    StringAttribute(ds, "definition", definition);
    StringListAttribute(ds, "coordinates", over);
  };
  put("steady_state_error_measured", m.steady_state_error_measured, CoordinateUnits(m.controlled),
      "mean |y_d - y_measured| over the final window", m.controlled);
  put("steady_state_error_true", m.steady_state_error_true, CoordinateUnits(m.controlled),
      "mean |y_d - y_true| over the final window", m.controlled);
  put("rms_tracking_error", m.rms_tracking_error, CoordinateUnits(m.controlled),
      "sqrt(mean((y_d - y_true)^2)) over the whole run", m.controlled);
  put("settling_time", m.settling_time, "s",
      "first time after which |y_d - y_true| <= settling_band to the end; NaN if never",
      m.controlled);
  put("overshoot", m.overshoot, CoordinateUnits(m.controlled),
      "for a step (final reference more than settling_band from the start of the last phase): "
      "max(0, max sign(step) (y_true - y_d,end)) in the last phase; NaN otherwise",
      m.controlled);
  put("max_abs_torque", m.max_abs_torque, "N m", "max |tau| commanded, per joint", m.joints);
  put("max_abs_torque_applied", m.max_abs_torque_applied, "N m",
      "max |tau| that acted on the plant (after delay, limits, quantisation, noise), per joint",
      m.joints);
  put("drift_velocity", m.drift_velocity, CoordinateUnits(m.compensating, true),
      "least-squares slope of the true compensating coordinate over the final window",
      m.compensating);
  // The phases: one row per interval with the same controlled coordinates.
  const size_t P = m.phases.size(), r = m.controlled.size();
  std::vector<double> start(P), end(P), rms(P * r), final(P * r);
  std::vector<std::string> names(P);
  for (size_t i = 0; i < P; ++i) {
    const PhaseMetrics& ph = m.phases[i];
    start[i] = ph.start;
    end[i] = ph.end;
    for (size_t k = 0; k < ph.controlled.size(); ++k) {
      names[i] += (k ? "," : "") + ph.controlled[k];
      rms[i * r + k] = ph.rms_error[k];
      final[i * r + k] = ph.final_error[k];
    }
  }
  H5::Group pg = file.MakeGroup("/phases");  // beside /metrics: readers iterate its datasets
  h5::WriteDoubles(pg, "start", start.data(), P, 0, "s");
  h5::WriteDoubles(pg, "end", end.data(), P, 0, "s");
  h5::WriteStrings(pg, "controlled", names, "");
  h5::WriteMatrix(pg, "rms_error", rms.data(), P, r, "unit of each phase's coordinate");
  h5::WriteMatrix(pg, "final_error", final.data(), P, r, "unit of each phase's coordinate");
  if (!std::isnan(m.adaptation_final_error)) {
    put("adaptation_time_to_5_percent",
        Eigen::VectorXd::Constant(1, m.adaptation_time_to_5_percent), "s",
        "first time (not before the plant's last event) after which every adapted entry stays "
        "within 5% of the plant's value; NaN if never",
        {"all"});
    put("adaptation_final_error", Eigen::VectorXd::Constant(1, m.adaptation_final_error), "1",
        "largest |estimate - truth| / |truth| of the adapted entries at the end", {"all"});
  }
}

// The bytes of the recorded samples, what a result file mostly holds.
size_t PayloadBytes(const Recording& rec) {
  const size_t N = static_cast<size_t>(std::max(0, rec.size));
  const size_t n = rec.state_q.cols(), c = rec.p.cols(), r = rec.ref_p.cols();
  // time, six joint series, two coordinate series, three reference series and eight scalar
  // diagnostics in doubles; the brakes in bytes, the reference indices and statuses in ints.
  size_t per_sample = 8 * (1 + 6 * n + 2 * c + 3 * r + 8) + n + 4 * (r + 1);
  for (const RecordedSeries& series : rec.series) per_sample += 8 * series.values.cols();
  return N * per_sample;
}

}  // namespace

void WriteResult(const std::string& path, const Recording& rec, const Metrics& metrics,
                 const ResultAttributes& attr, bool overwrite) {
  h5::AtomicFile file(path, overwrite, PayloadBytes(rec));
  try {
    H5::Group root = file.Root();
    StringAttribute(root, "schema", kSchema);
    StringAttribute(root, "config", attr.config);
    StringAttribute(root, "version", attr.version);
    IntAttribute(root, "seed", static_cast<long long>(attr.seed));
    StringAttribute(root, "status", attr.status);
    StringAttribute(root, "message", attr.message);
    StringAttribute(root, "warnings", attr.warnings);
    for (const auto& [k, v] : attr.extra) StringAttribute(root, k, v);

    const int N = rec.size, n = static_cast<int>(rec.state_q.cols());
    const int r = static_cast<int>(rec.ref_p.cols());
    Vector1(root, "time", rec.time, "s");
    H5::Group state = file.MakeGroup("/state");
    Doubles(state, "q", rec.state_q, JointUnits(n, "rad"));
    Doubles(state, "qd", rec.state_qd, JointUnits(n, "rad/s"));
    H5::Group meas = file.MakeGroup("/measured");
    Doubles(meas, "q", rec.measured_q, JointUnits(n, "rad"));
    Doubles(meas, "qd", rec.measured_qd, JointUnits(n, "rad/s"));
    H5::DataSet mp = Doubles(meas, "p", rec.measured_p, CoordinateUnits(rec.coordinate_names));
    StringListAttribute(mp, "coordinates", rec.coordinate_names);
    H5::Group ctrl = file.MakeGroup("/control");
    Doubles(ctrl, "tau", rec.tau, JointUnits(n, "N m"));
    Doubles(ctrl, "tau_applied", rec.tau_applied, JointUnits(n, "N m"));
    Dataset(ctrl, "brake", H5::PredType::NATIVE_UINT8, H5::PredType::STD_U8LE, rec.brake.data(), N,
            n, JointUnits(n, "1"));
    H5::Group op = file.MakeGroup("/operational");
    H5::DataSet pds = Doubles(op, "p", rec.p, CoordinateUnits(rec.coordinate_names));
    StringListAttribute(pds, "coordinates", rec.coordinate_names);
    H5::Group ref = file.MakeGroup("/reference");
    std::vector<std::string> ref_names;
    for (int k = 0; k < r; ++k) {
      const int idx = N > 0 ? rec.ref_coordinate(0, k) : -1;
      ref_names.push_back(idx >= 0 ? rec.coordinate_names[idx] : "?");
    }
    H5::DataSet rp = Doubles(ref, "p", rec.ref_p, CoordinateUnits(ref_names));
    StringListAttribute(rp, "coordinates", ref_names);
    Doubles(ref, "pd", rec.ref_pd, CoordinateUnits(ref_names, true));
    Doubles(ref, "pdd", rec.ref_pdd, CoordinateUnits(ref_names, false, true));
    Dataset(ref, "coordinate", H5::PredType::NATIVE_INT32, H5::PredType::STD_I32LE,
            rec.ref_coordinate.data(), N, r, "index into /operational/p");
    H5::Group diag = file.MakeGroup("/diagnostics");
    Vector1(diag, "singularity", rec.singularity, "1");
    Vector1(diag, "det_m2h1", rec.det_m2h1, "SI (kg m for the paper's arm)");
    Vector1(diag, "det_j", rec.det_j, "SI (m^2 for the paper's arm)");
    Dataset(diag, "control_status", H5::PredType::NATIVE_INT, H5::PredType::STD_I32LE,
            rec.control_status.data(), N, 0,
            "0 ok, 1 dynamic singularity, 2 kinematic singularity, 3 invalid measurement");
    Vector1(diag, "kinetic_energy", rec.kinetic_energy, "J");
    Vector1(diag, "work_in", rec.work_in, "J");
    Vector1(diag, "work_loss", rec.work_loss, "J");
    Vector1(diag, "lock_loss", rec.lock_loss, "J");
    StringAttribute(diag, "integrator", attr.integrator);
    IntAttribute(diag, "integrator_steps", rec.integrator.steps);
    IntAttribute(diag, "rhs_evals", rec.integrator.rhs_evals);
    IntAttribute(diag, "reinits", rec.integrator.reinits);
    if (!attr.adaptation.names.empty()) {
      H5::Group ad = file.MakeGroup("/adaptation");
      StringListAttribute(ad, "names", attr.adaptation.names);
    }
    for (const RecordedSeries& s : rec.series) WriteSeries(file, s);
    if (!attr.adaptation.names.empty()) {
      H5::Group ad = file.OpenOrMakeGroup("/adaptation");
      h5::WriteDoubles(ad, "truth", attr.adaptation.values.data(), attr.adaptation.values.size(), 0,
                       "SI, per name (the plant after its last event)");
      NumberAttribute(ad, "truth_from", attr.adaptation.from);
    }
    WriteMetrics(file, metrics);
  } catch (const H5::Exception& e) {
    throw IoError(path + ": HDF5 failed while writing: " + e.getDetailMsg());
  }
  file.Commit();
}

namespace {

std::string ReadStringAttribute(const H5::H5Object& obj, const std::string& name) {
  if (!obj.attrExists(name)) return "";
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

// A dataset's dimensions, refusing one that claims more values than any log holds (a damaged
// or crafted file would otherwise make the reader allocate what it claims).
constexpr hsize_t kMaxDatasetValues = hsize_t{1} << 27;  // 1 GiB of doubles

std::vector<hsize_t> Dims(const H5::DataSet& ds, const std::string& name, const std::string& file) {
  H5::DataSpace sp = ds.getSpace();
  std::vector<hsize_t> d(sp.getSimpleExtentNdims());
  sp.getSimpleExtentDims(d.data());
  hsize_t values = 1;
  for (hsize_t n : d) {
    if (n != 0 && values > kMaxDatasetValues / n) {
      values = kMaxDatasetValues + 1;
      break;
    }
    values *= n;
  }
  if (values > kMaxDatasetValues) {
    throw InvalidInput(name, file + ": " + name + ": expected at most " +
                                 std::to_string(kMaxDatasetValues) + " values, got more");
  }
  return d;
}

RowMatrix ReadMatrix(H5::H5File& f, const std::string& name, const std::string& file) {
  H5::DataSet ds = f.openDataSet(name);
  const auto d = Dims(ds, name, file);
  if (d.size() != 2)
    throw InvalidInput(name, file + ": " + name + ": expected an N x n dataset, got rank " +
                                 std::to_string(d.size()));
  RowMatrix m(d[0], d[1]);
  if (m.size()) ds.read(m.data(), H5::PredType::NATIVE_DOUBLE);
  return m;
}

}  // namespace

LogData ReadLog(const std::string& path, bool extras) {
  if (!fs::exists(path))
    throw InvalidInput("log", path + ": expected an HDF5 log, got no such file");
  LogData log;
  H5::Exception::dontPrint();
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::Group root = f.openGroup("/");
    log.schema = ReadStringAttribute(root, "schema");
    if (log.schema != kSchema) {
      throw InvalidInput("schema", path + ": expected schema " + std::string(kSchema) + ", got '" +
                                       log.schema + "'");
    }
    log.config = ReadStringAttribute(root, "config");
    log.status = ReadStringAttribute(root, "status");
    log.message = ReadStringAttribute(root, "message");
    for (const char* req : {"/time", "/measured/q", "/control/tau", "/control/brake"}) {
      if (!f.nameExists(req) && !H5Lexists(f.getId(), req, H5P_DEFAULT)) {
        throw InvalidInput(req, path + ": expected dataset " + std::string(req) + ", got none");
      }
      if (f.childObjType(req) != H5O_TYPE_DATASET) {
        throw InvalidInput(req, path + ": expected dataset " + std::string(req) +
                                    ", got another kind of object (a group?)");
      }
    }
    {
      H5::DataSet ds = f.openDataSet("/time");
      const auto d = Dims(ds, "/time", path);
      if (d.size() != 1)
        throw InvalidInput(
            "/time", path + ": /time: expected a vector, got rank " + std::to_string(d.size()));
      log.time.resize(d[0]);
      if (d[0]) ds.read(log.time.data(), H5::PredType::NATIVE_DOUBLE);
    }
    log.measured_q = ReadMatrix(f, "/measured/q", path);
    log.tau = ReadMatrix(f, "/control/tau", path);
    {
      // Read as numbers, so that a 0.5 or a 2 is refused rather than converted.
      const RowMatrix values = ReadMatrix(f, "/control/brake", path);
      log.brake.resize(values.rows(), values.cols());
      for (Eigen::Index k = 0; k < values.size(); ++k) {
        const double v = values.data()[k];
        if (v != 0.0 && v != 1.0) {
          throw InvalidInput("/control/brake",
                             path + ": /control/brake: expected 0 (released) or 1 (engaged), got " +
                                 NumberText(v) + " at entry " + std::to_string(k));
        }
        log.brake.data()[k] = static_cast<uint8_t>(v);
      }
    }
    const Eigen::Index N = log.time.size();
    auto check = [&](const char* name, Eigen::Index rows, Eigen::Index cols) {
      if (rows != N) {
        throw InvalidInput(name, path + ": " + name + ": expected " + std::to_string(N) +
                                     " samples like /time, got " + std::to_string(rows));
      }
      if (cols != log.measured_q.cols()) {
        throw InvalidInput(name, path + ": " + name + ": expected " +
                                     std::to_string(log.measured_q.cols()) +
                                     " joints like /measured/q, got " + std::to_string(cols));
      }
    };
    check("/measured/q", log.measured_q.rows(), log.measured_q.cols());
    check("/control/tau", log.tau.rows(), log.tau.cols());
    check("/control/brake", log.brake.rows(), log.brake.cols());
    if (H5Lexists(f.getId(), "/segment", H5P_DEFAULT) > 0) {
      H5::DataSet ds = f.openDataSet("/segment");
      const auto d = Dims(ds, "/segment", path);
      if (d.size() != 1 || static_cast<Eigen::Index>(d[0]) != N)
        throw InvalidInput(
            "/segment", path + ": /segment: expected " + std::to_string(N) + " indices like /time");
      log.segment.resize(N);
      if (N) ds.read(log.segment.data(), H5::PredType::NATIVE_INT);
      for (Eigen::Index k = 1; k < N; ++k) {
        if (log.segment[k] < log.segment[k - 1])
          throw InvalidInput("/segment", path +
                                             ": /segment: expected non-decreasing indices, got " +
                                             std::to_string(log.segment[k]) + " after " +
                                             std::to_string(log.segment[k - 1]));
      }
    }
    if (H5Lexists(f.getId(), "/measured/tau", H5P_DEFAULT) > 0) {
      log.measured_tau = ReadMatrix(f, "/measured/tau", path);
      check("/measured/tau", log.measured_tau->rows(), log.measured_tau->cols());
    }
    if (!extras) return log;
    auto optional = [&](const char* name) -> std::optional<RowMatrix> {
      if (!H5Lexists(f.getId(), name, H5P_DEFAULT)) return std::nullopt;
      return ReadMatrix(f, name, path);
    };
    // Groups must exist for H5Lexists on nested paths.
    auto group_exists = [&](const char* g) { return H5Lexists(f.getId(), g, H5P_DEFAULT) > 0; };
    if (group_exists("/measured")) log.measured_qd = optional("/measured/qd");
    if (group_exists("/state")) {
      log.state_q = optional("/state/q");
      log.state_qd = optional("/state/qd");
    }
    log.tau_applied = optional("/control/tau_applied");
    if (group_exists("/operational") && H5Lexists(f.getId(), "/operational/p", H5P_DEFAULT) > 0) {
      log.p = ReadMatrix(f, "/operational/p", path);
      H5::DataSet ds = f.openDataSet("/operational/p");
      if (ds.attrExists("coordinates")) {
        H5::Attribute a = ds.openAttribute("coordinates");
        const hssize_t count = a.getSpace().getSimpleExtentNpoints();
        if (count < 0 || count > 64) {
          throw InvalidInput("/operational/p", path +
                                                   ": /operational/p: expected at most 64 "
                                                   "coordinate names, got " +
                                                   std::to_string(count));
        }
        std::vector<char*> ptrs(count, nullptr);
        H5::StrType t = Utf8String();
        a.read(t, ptrs.data());
        for (char* p : ptrs) {
          log.coordinate_names.emplace_back(p ? p : "");
          free(p);
        }
      }
    }
    if (group_exists("/metrics")) {
      H5::Group g = f.openGroup("/metrics");
      for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
        const std::string name = g.getObjnameByIdx(i);
        H5::DataSet ds = g.openDataSet(name);
        const auto d = Dims(ds, "/metrics/" + name, path);
        if (d.size() > 1) {
          throw InvalidInput("/metrics/" + name, path + ": /metrics/" + name +
                                                     ": expected a number or a vector, got rank " +
                                                     std::to_string(d.size()));
        }
        Eigen::VectorXd v(d.empty() ? 1 : d[0]);
        if (v.size()) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
        log.metrics[name] = v;
      }
    }
  } catch (const H5::Exception& e) {
    throw InvalidInput("log",
                       path + ": expected a readable HDF5 log, got an error: " + e.getDetailMsg());
  }
  return log;
}

std::string ReadRootAttribute(const std::string& path, const std::string& name) {
  if (!fs::exists(path)) return "";
  H5::Exception::dontPrint();
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    return ReadStringAttribute(f.openGroup("/"), name);
  } catch (const H5::Exception&) {
    return "";
  }
}

bool HasRootAttribute(const std::string& path, const std::string& name) {
  if (!fs::exists(path)) return false;
  H5::Exception::dontPrint();
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    return f.openGroup("/").attrExists(name);
  } catch (const H5::Exception&) {
    return false;
  }
}

}  // namespace passivearm::experiments
