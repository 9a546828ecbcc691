#include "passivearm/experiments/fit_command.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "io/h5_writer.hpp"
#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/plot_command.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/identification/equation_error.hpp"
#include "passivearm/identification/output_error.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;
using identification::FitResult;

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// The paper writes J_M for joint 1's rotor: accept JM for JM1, D for D1.
std::string Canonical(const std::string& name) {
  if (name == "JM") return "JM1";
  if (name == "D") return "D1";
  return name;
}

double ParseNumber(const std::string& text, const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    ThrowExpected(field, "a number", "'" + text + "'");
  return v;
}

RobotConfig LoadModel(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  if (root.IsMap() && root["model"]) return LoadRobotFile(path);
  const LoadedConfig lc = LoadExperimentFile(path);
  return lc.config.controller.model ? *lc.config.controller.model : lc.config.robot;
}

struct Validation {
  std::vector<std::string> logs;
  identification::TorquePrediction fitted, start;
  std::string Report() const {
    std::ostringstream os;
    char buf[300];
    os << "validation on held-back data:\n";
    for (const auto& l : logs) os << "  " << l << "\n";
    os << "  torque prediction, fitted model vs the starting one; 'filtered': predicted and logged "
          "torque through the fit's filter, 'raw': before it\n";
    os << "  joint   rows   rms fitted  nrms fitted  rms start  nrms start   (filtered | raw)\n";
    for (size_t c = 0; c < fitted.joints.size(); ++c) {
      std::snprintf(
          buf, sizeof(buf),
          "  %-6s %6d %9.4g N m %8.4g %9.4g N m %8.4g | %9.4g N m %8.4g %9.4g N m %8.4g\n",
          fitted.joints[c].c_str(), fitted.count[c], fitted.rms[c], fitted.nrms[c], start.rms[c],
          start.nrms[c], fitted.raw_rms[c], fitted.raw_nrms[c], start.raw_rms[c],
          start.raw_nrms[c]);
      os << buf;
    }
    return os.str();
  }
};

// How the rows were made, for the record: the row method, each log's torque timing, and the
// entries kept at the starting model's values.
struct FitSetup {
  identification::RowMethod rows = identification::RowMethod::kParallel;
  std::vector<std::string> torque_timing;
  std::vector<std::string> from_model;
  const Parametrization* set = nullptr;
  Eigen::VectorXd start;  // the set's values before the fit
};

void WriteFit(const std::string& path, const FitResult& r, const std::string& set_name,
              const std::vector<std::string>& logs, const std::optional<Validation>& validation,
              const FitSetup& setup, bool overwrite) {
  // The starting value of every estimated entry (NaN for one not in the set, e.g. tau0_1).
  Eigen::VectorXd start = Eigen::VectorXd::Constant(r.names.size(), NAN);
  for (size_t k = 0; k < r.names.size(); ++k) {
    const int i = setup.set->IndexOf(r.names[k]);
    if (i >= 0) start[k] = setup.start[i];
  }
  try {
    h5::AtomicFile file(path, overwrite);
    H5::Group root = file.Root();
    h5::StringAttribute(root, "row_method", identification::ToString(setup.rows));
    h5::StringListAttribute(root, "torque_timing", setup.torque_timing);
    h5::StringListAttribute(root, "from_model", setup.from_model);
    h5::StringAttribute(root, "schema", "passivearm-fit/1");
    h5::StringAttribute(root, "version", Version());
    h5::StringAttribute(root, "status", identification::ToString(r.status));
    h5::StringAttribute(root, "message", r.message);
    h5::StringAttribute(root, "parametrization", set_name);
    h5::StringAttribute(root, "method", r.method);
    h5::StringAttribute(root, "solver_message", r.solver_message);
    h5::IntAttribute(root, "rows", r.rows);
    h5::IntAttribute(root, "samples", r.samples);
    h5::IntAttribute(root, "rows_rejected", r.rejected);
    h5::StringAttribute(root, "weighting",
                        r.cv_folds > 0 ? (r.weighted ? "cv: residual" : "cv: none")
                        : r.weighted   ? "residual"
                                       : "none");
    if (r.cv_folds > 0) {
      h5::IntAttribute(root, "cv_folds", r.cv_folds);
      h5::NumberAttribute(root, "cv_score_residual", r.cv_weighted);
      h5::NumberAttribute(root, "cv_score_none", r.cv_unweighted);
    }
    h5::StringAttribute(root, "report", r.Report());
    h5::StringListAttribute(root, "logs", logs);
    h5::StringListAttribute(root, "names", r.names);
    H5::Group g = file.MakeGroup("/estimates");
    h5::WriteDoubles(g, "value", r.estimate.data(), r.estimate.size(), 0, "SI, per name");
    h5::WriteDoubles(g, "std", r.stddev.data(), r.stddev.size(), 0, "SI, per name");
    h5::WriteDoubles(g, "start", start.data(), start.size(), 0, "SI, per name");
    const RowMatrix cov = r.covariance, corr = r.correlation;
    h5::WriteMatrix(g, "covariance", cov.data(), cov.rows(), cov.cols(), "SI");
    h5::WriteMatrix(g, "correlation", corr.data(), corr.rows(), corr.cols(), "1");
    H5::Group id = file.MakeGroup("/identifiability");
    h5::IntAttribute(id, "rank", r.identifiability.rank);
    h5::NumberAttribute(id, "condition_number", r.identifiability.condition_number);
    std::vector<std::string> combos;
    for (const auto& c : r.identifiability.base) combos.push_back(c.ToString());
    h5::StringListAttribute(id, "combinations", combos);
    h5::WriteDoubles(id, "combination_value", r.combination_value.data(),
                     r.combination_value.size(), 0, "SI");
    h5::WriteDoubles(id, "combination_std", r.combination_std.data(), r.combination_std.size(), 0,
                     "SI");
    const RowMatrix ns = r.identifiability.null_space;
    h5::WriteMatrix(id, "null_space", ns.data(), ns.rows(), ns.cols(), "1 (rows: names)");
    H5::Group res = file.MakeGroup("/residuals");
    h5::WriteDoubles(res, "weighted", r.residuals.data(), r.residuals.size(), 0, "1");
    for (const auto& [k, v] : r.residual_rms) h5::NumberAttribute(res, "rms_" + k, v);
    h5::NumberAttribute(res, "variance_inflation", r.inflation);
    H5::Group cg = file.MakeGroup("/corrections");
    h5::NumberAttribute(cg, "delay", r.corrections.delay);
    if (r.corrections.coulomb_smoothing_velocity > 0.0)
      h5::NumberAttribute(cg, "coulomb_smoothing_velocity",
                          r.corrections.coulomb_smoothing_velocity);
    const Eigen::VectorXd offsets = r.corrections.encoder_offset.size()
                                        ? r.corrections.encoder_offset
                                        : Eigen::VectorXd::Zero(r.torque_offset.size());
    h5::WriteDoubles(cg, "encoder_offset", offsets.data(), offsets.size(), 0, "rad, per joint");
    h5::WriteDoubles(cg, "torque_offset", r.torque_offset.data(), r.torque_offset.size(), 0,
                     "N m, per joint");
    h5::StringListAttribute(cg, "estimated", r.estimated.names);
    h5::WriteDoubles(cg, "estimated_value", r.estimated.value.data(), r.estimated.value.size(), 0,
                     "s or rad, per estimated name");
    h5::WriteDoubles(cg, "estimated_std", r.estimated.stddev.data(), r.estimated.stddev.size(), 0,
                     "s or rad, per estimated name");
    if (validation) {
      H5::Group vg = file.MakeGroup("/validation");
      h5::StringListAttribute(vg, "logs", validation->logs);
      h5::StringListAttribute(vg, "joints", validation->fitted.joints);
      h5::IntAttribute(vg, "samples", validation->fitted.samples);
      const Eigen::VectorXi& rows = validation->fitted.count;
      h5::Write(vg, "rows", H5::PredType::NATIVE_INT, H5::PredType::STD_I32LE, rows.data(),
                rows.size(), 0, "rows per joint");
      const auto& f = validation->fitted;
      const auto& s = validation->start;
      h5::WriteDoubles(vg, "rms_fitted", f.rms.data(), f.rms.size(), 0, "N m, per joint");
      h5::WriteDoubles(vg, "nrms_fitted", f.nrms.data(), f.nrms.size(), 0, "1, per joint");
      h5::WriteDoubles(vg, "rms_start", s.rms.data(), s.rms.size(), 0, "N m, per joint");
      h5::WriteDoubles(vg, "nrms_start", s.nrms.data(), s.nrms.size(), 0, "1, per joint");
      h5::WriteDoubles(vg, "raw_rms_fitted", f.raw_rms.data(), f.raw_rms.size(), 0,
                       "N m, per joint");
      h5::WriteDoubles(vg, "raw_nrms_fitted", f.raw_nrms.data(), f.raw_nrms.size(), 0,
                       "1, per joint");
      h5::WriteDoubles(vg, "raw_rms_start", s.raw_rms.data(), s.raw_rms.size(), 0,
                       "N m, per joint");
      h5::WriteDoubles(vg, "raw_nrms_start", s.raw_nrms.data(), s.raw_nrms.size(), 0,
                       "1, per joint");
      // Row by row, for plots: time, joint, filtered measured and predicted torque.
      H5::Group series = file.MakeGroup("/validation/series");
      h5::WriteDoubles(series, "time", f.time.data(), f.time.size(), 0, "s");
      h5::Write(series, "joint", H5::PredType::NATIVE_INT, H5::PredType::STD_I32LE, f.joint.data(),
                f.joint.size(), 0, "0-based joint index");
      h5::Write(series, "piece", H5::PredType::NATIVE_INT, H5::PredType::STD_I32LE, f.piece.data(),
                f.piece.size(), 0, "continuous piece of the row");
      h5::WriteDoubles(series, "measured", f.measured.data(), f.measured.size(), 0, "N m");
      h5::WriteDoubles(series, "predicted", f.predicted.data(), f.predicted.size(), 0, "N m");
      h5::WriteDoubles(series, "predicted_start", s.predicted.data(), s.predicted.size(), 0, "N m");
    }
    file.Commit();
  } catch (const H5::Exception& e) {
    throw IoError(std::string(path) + ": HDF5 failed: " + e.getDetailMsg());
  }
}

}  // namespace

RobotConfig WithRodParameters(const RobotConfig& robot, const Eigen::VectorXd& full) {
  RobotConfig fitted = robot;
  const int n = static_cast<int>(robot.chain.links.size());
  for (int i = 0; i < n; ++i) {
    LinkDescription& link = fitted.chain.links[i];
    const double scale = link.mass > 0 ? full[i] / link.mass : 1.0;
    if (link.inertia_com) link.inertia_com = *link.inertia_com * scale;
    link.mass = full[i];
    fitted.chain.joints[i].rotor_inertia = full[n + i];
    fitted.chain.joints[i].viscous = full[2 * n + i];
    fitted.chain.joints[i].coulomb = full[3 * n + i];
  }
  fitted.chain.tip_mass = full[4 * n];
  fitted.model_file.clear();
  return fitted;
}

std::string ModelFileText(const RobotConfig& robot, const std::string& header) {
  YAML::Emitter e;
  e.SetDoublePrecision(15);
  e << YAML::BeginMap << YAML::Key << "model" << YAML::Value << YAML::Load(EmitRobot(robot))
    << YAML::EndMap;
  return header + e.c_str() + "\n";
}

namespace {

std::string ModelYamlText(const FitCommand& cmd, const FitResult& r, const std::string& set_name,
                          const RobotConfig& fitted, const std::vector<std::string>& from_model,
                          const std::string& yaml_path) {
  std::ostringstream os;
  os << "# Identified by passivearm fit (" << r.method << ", " << set_name << " set) from:\n";
  for (const auto& l : cmd.logs) os << "#   " << l << "\n";
  if (!from_model.empty()) {
    os << "# The data cannot separate these entries; their values are the starting model's ("
       << cmd.model << "), and only the identifiable combinations below are fitted:";
    for (const auto& name : from_model) os << " " << name;
    os << "\n";
  }
  os << "# Use it with:  controller: {model: {model_file: "
     << fs::path(yaml_path).filename().string() << "}}\n";
  os << "parametrization: " << set_name << "\n";
  os << "identified:\n";
  for (size_t k = 0; k < r.names.size(); ++k) {
    os << "  " << r.names[k] << ": {value: " << r.estimate[k] << ", std: " << r.stddev[k] << "}\n";
  }
  if (!from_model.empty()) {
    os << "from_model: [";
    for (size_t k = 0; k < from_model.size(); ++k) os << (k ? ", " : "") << from_model[k];
    os << "]\n";
  }
  if (!r.identifiability.base.empty()) {
    os << "combinations:\n";
    for (size_t k = 0; k < r.identifiability.base.size(); ++k) {
      os << "  - {combination: \"" << r.identifiability.base[k].ToString()
         << "\", value: " << r.combination_value[k] << ", std: " << r.combination_std[k] << "}\n";
    }
  }
  os << ModelFileText(fitted, "");
  return os.str();
}

TorqueSource ParseTorqueSource(const std::string& s) {
  if (s == "auto") return TorqueSource::kAuto;
  if (s == "commanded") return TorqueSource::kCommanded;
  if (s == "measured") return TorqueSource::kMeasured;
  ThrowExpected("--torque", "auto, commanded or measured", "'" + s + "'");
  return TorqueSource::kAuto;
}

}  // namespace

namespace {

// What the user typed that needs no file: checked, and the outputs free, before any work.
// Returns the --torque choice.
TorqueSource CheckFitCommand(const FitCommand& cmd) {
  if (cmd.logs.empty()) throw InvalidInput("LOG", "expected at least one log, got none");
  // Everything the user typed is checked, and the outputs are free, before any work.
  if (!(cmd.holdout >= 0.0 && cmd.holdout < 1.0))
    ThrowExpected("--holdout", "a share in [0, 1)", cmd.holdout);
  if (cmd.method != "equation" && cmd.method != "output") {
    ThrowExpected("--method", "equation or output", "'" + cmd.method + "'");
  }
  if (cmd.rows != "parallel" && cmd.rows != "prefilter") {
    ThrowExpected("--rows", "parallel or prefilter", "'" + cmd.rows + "'");
  }
  if (cmd.weighting != "residual" && cmd.weighting != "none" && cmd.weighting != "cv") {
    ThrowExpected("--weighting", "residual, none or cv", "'" + cmd.weighting + "'");
  }
  const TorqueSource torque = ParseTorqueSource(cmd.torque);
  for (const std::string& path : {cmd.output + ".h5", cmd.output + ".yaml", cmd.output + ".png"}) {
    if (path == cmd.output + ".png" && !cmd.plot) continue;
    if (fs::exists(path) && !cmd.overwrite) {
      throw InvalidInput("output",
                         path + ": expected a new file (or --overwrite), got an existing one");
    }
  }
  RequireWritableFolderFor(cmd.output + ".h5");
  return torque;
}

// The logs to fit and the held-back ones (--holdout shares, --validate logs), validated.
struct FitLogs {
  std::vector<identification::IdentificationLog> fit, held_back;
  std::vector<std::string> held_back_names;
  std::vector<std::string> warnings;  // logs whose run did not end ok
};

FitLogs LoadFitLogs(const FitCommand& cmd, const Model& model, TorqueSource torque) {
  FitLogs out;
  auto to_log = [&](const std::string& path) {
    const LogData data = ReadLog(path, /*extras=*/false);
    if (!data.status.empty() && data.status != "ok") {
      out.warnings.push_back(path + ": the run that wrote it ended with status '" + data.status +
                             "'; its samples up to there are used");
    }
    return ToIdentificationLog(data, path, torque);
  };
  for (const auto& path : cmd.logs) {
    identification::IdentificationLog log = to_log(path);
    log.Validate(model.dof());
    if (cmd.holdout > 0.0) {
      auto [train, test] = identification::HoldOutFinalShare(log, cmd.holdout);
      out.held_back_names.push_back(test.name);
      out.held_back.push_back(std::move(test));
      log = std::move(train);
    }
    out.fit.push_back(std::move(log));
  }
  for (const auto& path : cmd.validate) {
    out.held_back.push_back(to_log(path));
    out.held_back.back().Validate(model.dof());
    out.held_back_names.push_back(path);
  }
  if (cmd.weighting == "cv") {
    size_t segments = 0;
    for (const auto& log : out.fit) segments += identification::SegmentsOf(log).size();
    if (segments < 2) {
      ThrowExpected("--weighting", "cv with at least 2 recordings (segments) in the logs fitted",
                    std::to_string(segments));
    }
  }
  return out;
}

// The equation-error options of the command line; --fix values go into `values`.
identification::EquationErrorOptions FitOptionsOf(const FitCommand& cmd, const Model& model,
                                                  const Parametrization& set, bool base,
                                                  Eigen::VectorXd& values) {
  identification::EquationErrorOptions o;
  o.filter.method = cmd.rows == "parallel" ? identification::RowMethod::kParallel
                                           : identification::RowMethod::kPrefilter;
  o.filter.cutoff = cmd.cutoff;
  o.filter.position_cutoff = cmd.position_cutoff;
  o.filter.reversal_guard = cmd.reversal_guard;
  o.filter.max_gap = cmd.max_gap;
  o.torque_offset = cmd.torque_offset;
  o.estimate_delay = cmd.estimate_delay;
  o.estimate_coulomb_smoothing = cmd.estimate_coulomb_smoothing;
  o.weighted = cmd.weighting != "none";
  o.cross_validate_weighting = cmd.weighting == "cv";
  for (const auto& name : Split(cmd.encoder_offset, ',')) {
    const int j = JointNumber(name) - 1;
    if (j < 0 || j >= model.dof()) {
      ThrowExpected("--encoder-offset", "joint names q1..q" + std::to_string(model.dof()),
                    "'" + name + "'");
    }
    o.estimate_encoder_offset.push_back(j);
  }
  o.free = base ? set.names : std::vector<std::string>{};
  if (!base) {
    for (const auto& name : Split(cmd.params, ',')) o.free.push_back(Canonical(name));
  }
  for (const std::string& f : cmd.fix) {
    const auto eq = f.find('=');
    if (eq == std::string::npos) ThrowExpected("--fix", "NAME=VALUE", "'" + f + "'");
    const std::string name = Canonical(f.substr(0, eq));
    const int k = set.IndexOf(name);
    if (k < 0)
      ThrowExpected("--fix", "a parameter name of the " + set.name + " set", "'" + name + "'");
    values[k] = ParseNumber(f.substr(eq + 1), "--fix " + name);
    o.free.erase(std::remove(o.free.begin(), o.free.end(), name), o.free.end());
  }
  for (const std::string& p : cmd.prior) {
    const auto eq = p.find('='), pm = p.find("+-");
    if (eq == std::string::npos || pm == std::string::npos || pm < eq) {
      ThrowExpected("--prior", "NAME=MEAN+-STD", "'" + p + "'");
    }
    const std::string name = Canonical(p.substr(0, eq));
    o.priors[name] = {ParseNumber(p.substr(eq + 1, pm - eq - 1), "--prior " + name),
                      ParseNumber(p.substr(pm + 2), "--prior " + name)};
  }
  if (cmd.method == "output" &&
      (o.torque_offset || o.estimate_delay || !o.estimate_encoder_offset.empty() ||
       o.estimate_coulomb_smoothing)) {
    ThrowExpected("--method",
                  "equation with --torque-offset, --estimate-delay, --encoder-offset or "
                  "--estimate-coulomb-smoothing (output error does not model them)",
                  "output");
  }
  return o;
}

// The fits the command asks for, in order: equation error; for the standard set, again with the
// entries the data cannot separate kept at the model's values; with --physical, again under the
// physical parametrisation if the free estimate is not consistent; with --method output, output
// error from the equation-error estimate. `from_model`: the entries kept.
FitResult RunFits(const FitCommand& cmd, const Model& model, const Parametrization& set, bool base,
                  const Eigen::VectorXd& values,
                  const std::vector<identification::IdentificationLog>& logs,
                  identification::EquationErrorOptions& o, std::vector<std::string>& from_model,
                  std::ostream& report) {
  FitResult r = identification::FitEquationError(model, set, values, logs, o);
  // The standard set: entries the data cannot separate keep the starting model's values (or
  // their prior's mean) and only the identifiable combinations are fitted.
  if (base && r.status == identification::FitStatus::kNotIdentifiable) {
    const FitResult full = r;
    from_model = identification::EntriesToKeep(full.identifiability, o.priors);
    for (const std::string& d : from_model)
      o.free.erase(std::remove(o.free.begin(), o.free.end(), d), o.free.end());
    r = identification::FitEquationError(model, set, values, logs, o);
    // The combinations and their uncertainty are those of the whole set.
    r.identifiability = full.identifiability;
    r.combination_value = full.combination_value;
    r.combination_std = full.combination_std;
  }
  // --physical: say whether the free estimate is physically consistent; if not, fit again with
  // the physical parametrisation (identification/equation_error.hpp).
  if (cmd.physical && r.status == identification::FitStatus::kOk) {
    const std::string violation = PhysicalViolation(set.ToStandard(r.full));
    if (violation.empty()) {
      report << "physical: the free estimate is physically consistent; kept\n";
    } else {
      report << "physical: the free estimate is not physically consistent (" << violation
             << "); fitted again with I_i >= (mx_i^2 + my_i^2) / m_i\n";
      o.physical = true;
      FitResult constrained = identification::FitEquationError(model, set, values, logs, o);
      constrained.identifiability = r.identifiability;
      constrained.combination_value = r.combination_value;
      constrained.combination_std = r.combination_std;
      r = constrained;
    }
  }
  if (cmd.method == "output" && r.status == identification::FitStatus::kOk) {
    report << Format("%s", r.Report().c_str());
    FitResult oe = identification::FitOutputError(model, set, r.full, logs, o, {});
    oe.identifiability = r.identifiability;
    oe.combination_value = r.combination_value;
    oe.combination_std = r.combination_std;
    oe.samples = r.samples;
    oe.torque_offset = Eigen::VectorXd::Zero(model.dof());
    r = oe;
  }
  return r;
}

// With --gear-ratio: the rotor inertia on the motor side.
void ReportMotorSideInertia(const FitCommand& cmd, const FitResult& r, std::ostream& report) {
  if (cmd.gear_ratio.empty() || r.status != identification::FitStatus::kOk) return;
  report << Format("motor-side rotor inertia J_M / N^2:");
  for (size_t k = 0; k < r.names.size(); ++k) {
    if (r.names[k].rfind("JM", 0) != 0) continue;
    const int j = std::atoi(r.names[k].c_str() + 2) - 1;
    if (j >= 0 && j < static_cast<int>(cmd.gear_ratio.size()))
      report << Format(" %s %.6g kg m^2 (N = %g)", r.names[k].c_str(),
                       r.estimate[k] / (cmd.gear_ratio[j] * cmd.gear_ratio[j]), cmd.gear_ratio[j]);
  }
  report << Format("\n");
}

// --plot: the fit's figure, with Debian's Python.
void PlotFit(const FitCommand& cmd, std::ostream& report, std::ostream& problems) {
  const std::string png = cmd.output + ".png", log = cmd.output + ".plot.log";
  if (RunPythonScript("plot.py", {"--to", png, "--", cmd.output + ".h5"}, log, problems) == 0) {
    fs::remove(log);
    report << Format("plot -> %s\n", png.c_str());
  } else {
    problems << Format("passivearm: the plot was not made (see %s)\n", log.c_str());
  }
}

}  // namespace

double FitMemoryEstimate(long long samples, int n, int p, bool output_error) {
  // Per sample and joint: a regressor row of p and its torque, raw and filtered, and a QR
  // workspace of the same size; output error: the states (2n) enter every row's Jacobian.
  const double columns = p + 1.0 + (output_error ? 2.0 * n : 0.0);
  return 4.0 * 8.0 * static_cast<double>(samples) * n * columns;
}

double FitSecondsEstimate(long long samples, int n, bool output_error) {
  return static_cast<double>(samples) * (output_error ? 1.9e-3 : 8.6e-6) * (n / 2.0) * (n / 2.0);
}

void CheckFitSize(long long samples, int n, int p, bool output_error, bool allow_large) {
  if (allow_large) return;
  const double seconds = FitSecondsEstimate(samples, n, output_error);
  if (seconds > kMaxFitSeconds) {
    ThrowExpected(
        "logs",
        Format("a fit of at most %.0f s estimated (--allow-large lifts it)", kMaxFitSeconds),
        Format("%lld samples x %d joints by %s error, about %.3g s", samples, n,
               output_error ? "output" : "equation", seconds));
  }
  const double bytes = FitMemoryEstimate(samples, n, p, output_error);
  if (bytes <= kMaxFitMemory) return;
  ThrowExpected(
      "logs",
      Format("a regression of at most %.0f MiB (--allow-large lifts it)", kMaxFitMemory / 1048576),
      Format("%lld samples x %d joints x %d parameters, about %.0f MiB", samples, n, p,
             bytes / 1048576));
}

int RunFitCommand(const FitCommand& cmd, std::ostream& report, std::ostream& problems) {
  const TorqueSource torque = CheckFitCommand(cmd);
  const RobotConfig robot = LoadModel(cmd.model);
  const Model model = Model::FromDescription(robot.chain);
  const FitLogs logs = LoadFitLogs(cmd, model, torque);
  for (const std::string& w : logs.warnings) problems << "passivearm: warning: " << w << "\n";
  if (!cmd.gear_ratio.empty() && static_cast<int>(cmd.gear_ratio.size()) != model.dof()) {
    ThrowExpected("--gear-ratio", "one ratio per joint (" + std::to_string(model.dof()) + ")",
                  std::to_string(cmd.gear_ratio.size()) + " values");
  }
  for (double g : cmd.gear_ratio) {
    if (!(g > 0.0)) ThrowExpected("--gear-ratio", "ratios > 0", g);
  }
  const bool base = cmd.params == "base";
  const Parametrization set = base ? StandardSet(model.dof()) : RodStructuredSet(model);
  Eigen::VectorXd values(set.size());
  if (base) {
    values = model.theta();
  } else {
    values = RodParametersOf(robot.chain);  // throws for a link that is not a uniform rod
  }
  long long samples = 0;
  for (const auto& log : logs.fit) samples += log.time.size();
  CheckFitSize(samples, model.dof(), set.size(), cmd.method == "output", cmd.allow_large);
  identification::EquationErrorOptions o = FitOptionsOf(cmd, model, set, base, values);
  const Eigen::VectorXd start_values = values;
  std::vector<std::string> from_model;
  const FitResult r = RunFits(cmd, model, set, base, values, logs.fit, o, from_model, report);
  report << Format("%s", r.Report().c_str());
  if (!from_model.empty()) {
    report << Format("not separable from these logs, kept at the starting model's values:");
    for (const auto& name : from_model) report << Format(" %s", name.c_str());
    report << Format(" (only the combinations above are identified)\n");
  }
  ReportMotorSideInertia(cmd, r, report);
  const bool usable = r.status == identification::FitStatus::kOk ||
                      r.status == identification::FitStatus::kNoConvergence;
  std::optional<Validation> validation;
  if (!logs.held_back.empty() && usable) {
    validation.emplace();
    validation->logs = logs.held_back_names;
    validation->fitted = identification::PredictTorque(model, set, r.full, r.torque_offset,
                                                       logs.held_back, o.filter, r.corrections);
    validation->start = identification::PredictTorque(model, set, start_values, {}, logs.held_back,
                                                      o.filter, o.corrections);
    report << Format("%s", validation->Report().c_str());
  }
  if (r.status == identification::FitStatus::kSolverFailure) {
    problems << Format("passivearm: fit failed: %s\n", r.message.c_str());
    return 1;
  }
  if (r.status == identification::FitStatus::kNotIdentifiable) {
    problems << Format("passivearm: %s\n", r.message.c_str());
    return 2;
  }
  // The model file: the rod set always maps back to rods; the standard set where the estimate is
  // physically consistent.
  RobotConfig fitted = robot;
  std::string unphysical;
  if (base) {
    const Eigen::VectorXd theta = set.ToStandard(r.full);
    unphysical = PhysicalViolation(theta);
    if (unphysical.empty()) fitted.chain = DescriptionOfStandard(robot.chain, theta);
  } else {
    fitted = WithRodParameters(robot, r.full);
  }
  if (r.corrections.coulomb_smoothing_velocity > 0.0)
    fitted.chain.coulomb_smoothing_velocity = r.corrections.coulomb_smoothing_velocity;
  fitted.model_file.clear();
  FitSetup setup;
  setup.rows = o.filter.method;
  for (const auto& log : logs.fit)
    setup.torque_timing.push_back(identification::ToString(log.timing));
  setup.from_model = from_model;
  setup.set = &set;
  setup.start = start_values;
  WriteFit(cmd.output + ".h5", r, set.name, cmd.logs, validation, setup, cmd.overwrite);
  report << Format("fit -> %s.h5\n", cmd.output.c_str());
  if (cmd.plot) PlotFit(cmd, report, problems);
  const std::string yaml_path = cmd.output + ".yaml";
  if (unphysical.empty()) {
    WriteFileAtomically(yaml_path, ModelYamlText(cmd, r, set.name, fitted, from_model, yaml_path),
                        /*overwrite=*/true);  // checked before any work
    report << Format("model -> %s\n", yaml_path.c_str());
  } else {
    problems << Format(
        "passivearm: no model file: the estimate is not physically consistent (%s), so "
        "no arm has these parameters\n",
        unphysical.c_str());
  }
  if (r.status == identification::FitStatus::kNoConvergence) {
    problems << Format("passivearm: %s\n", r.message.c_str());
    return 1;
  }
  return 0;
}

}  // namespace passivearm::experiments
