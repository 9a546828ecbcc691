#include "passivearm/experiments/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "passivearm/control/singularity_map.hpp"
#include "passivearm/experiments/adaptive_study.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/fit_command.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/metrics.hpp"
#include "passivearm/experiments/plot_command.hpp"
#include "passivearm/experiments/robustness_study.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/experiments/singularity_file.hpp"
#include "passivearm/identification/equation_error.hpp"
#include "text_format.hpp"

#ifndef PASSIVEARM_SOURCE_CONFIGS
#define PASSIVEARM_SOURCE_CONFIGS ""
#endif
#ifndef PASSIVEARM_INSTALLED_CONFIGS
#define PASSIVEARM_INSTALLED_CONFIGS ""
#endif

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

std::string Mm(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g mm", metres * 1e3);
  return buf;
}

std::string Num(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g %s", v, unit);
  return buf;
}

}  // namespace

const std::vector<std::string>& PaperSet() {
  static const std::vector<std::string> kSet = {
      "fig5a_ideal",    "fig5b_ideal",   "fig6_ideal",    "fig5a_realistic", "fig5b_realistic",
      "fig6_realistic", "fig5a_tipload", "fig5b_tipload", "fig2_ptp_ideal",  "fig2_ptp_realistic"};
  return kSet;
}

std::string InstalledDataDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path share = exe.parent_path().parent_path() / "share" / "passivearm";
  return fs::is_directory(share, ec) ? share.string() : "";
}

std::string DataDir(const std::string& sub, const std::string& marker, const std::string& source,
                    const std::string& configured) {
  // An installed binary's own prefix first (whatever --prefix it was installed with), then the
  // source tree it was built from, then the prefix it was configured for.
  const std::string installed = InstalledDataDir();
  for (const std::string& dir :
       {installed.empty() ? "" : installed + "/" + sub, source, configured}) {
    if (!dir.empty() && fs::exists(fs::path(dir) / marker)) return dir;
  }
  return "";
}

std::string DefaultConfigsDir() {
  const std::string dir = DataDir("configs", "fig5a_ideal.yaml", PASSIVEARM_SOURCE_CONFIGS,
                                  PASSIVEARM_INSTALLED_CONFIGS);
  return dir.empty() ? "experiments/configs" : dir;
}

std::string DefaultSweepsDir() {
  return (fs::path(DefaultConfigsDir()).parent_path() / "sweeps").string();
}

namespace {

// Paper §2.2: the final passive angle of repeated point-to-point runs (seeds 1..N).
struct Repeatability {
  std::vector<double> errors;  // final passive angle - goal, per run
  double worst = 0.0, stddev = 0.0;
  int failures = 0;
};

Repeatability RunRepeatability(const LoadedConfig& ptp, int repetitions,
                               const std::string& output_dir) {
  Repeatability out;
  std::ofstream csv(fs::path(output_dir) / "repeatability.csv");
  csv << "seed,passive_angle,passive_error\n";
  for (int seed = 1; seed <= repetitions; ++seed) {
    ExperimentConfig c = ptp.config;
    c.seed = static_cast<std::uint64_t>(seed);
    Experiment e(c, ptp.source);
    Recording rec;
    const LoopResult lr = e.Run(rec);
    if (!lr.ok()) ++out.failures;
    const int j = e.plant_model().passive_joints()[0];
    const double final_angle = rec.state_q(rec.size - 1, j);
    out.errors.push_back(final_angle - e.goal()[j]);
    char line[128];
    std::snprintf(line, sizeof(line), "%d,%.10g,%.6g\n", seed, final_angle, out.errors.back());
    csv << line;
  }
  for (double e : out.errors) out.worst = std::max(out.worst, std::abs(e));
  out.stddev = MeanAndSd(out.errors).sd;
  return out;
}

// Fig. 8: the maps of the paper's arm, and how far their zero crossings lie from the analytic
// condition (bisected), away from the kinematic singularity.
struct SingularityCheck {
  std::string map_path;
  int grid = 0, crossings = 0;
  double worst_phi = 0.0;  // rad
};

SingularityCheck CheckSingularityMaps(const std::string& output_dir) {
  SingularityCheck out;
  const Model paper = Model::FromDescription(PaperArm());
  SingularityMapOptions so;
  out.grid = so.joint_grid;
  const SingularityMap map =
      ComputeSingularityMap(paper, OperationalCoordinates::Cartesian(paper), Vector::Zero(2), so);
  out.map_path = (fs::path(output_dir) / "fig8_singularity.h5").string();
  WriteSingularityMap(out.map_path, map, "paper_arm", true, Vector::Zero(2), so.joint_a,
                      so.joint_b);
  for (const CoordinateChoiceMap& c : map.choices) {
    const bool y = c.name == "y";
    for (int j = 0; j < so.joint_grid; ++j) {
      const double psi = map.axis_b[j];
      if (std::abs(std::sin(psi)) < 0.2) continue;
      for (int i = 0; i + 1 < so.joint_grid; ++i) {
        const double f0 = c.det_joint(i, j) * c.det_j_joint(i, j),
                     f1 = c.det_joint(i + 1, j) * c.det_j_joint(i + 1, j);
        if (!(f0 * f1 < 0.0)) continue;
        const double phi = map.axis_a[i] + (map.axis_a[i + 1] - map.axis_a[i]) * f0 / (f0 - f1);
        double a = map.axis_a[i], b = map.axis_a[i + 1];
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (a + b);
          if (TwoLinkSingularityCondition(paper, a, psi, y) *
                  TwoLinkSingularityCondition(paper, mid, psi, y) <=
              0)
            b = mid;
          else
            a = mid;
        }
        out.worst_phi = std::max(out.worst_phi, std::abs(phi - 0.5 * (a + b)));
        ++out.crossings;
      }
    }
  }
  return out;
}

// Fits a simulated tip-load excitation log, then runs the Fig. 5 tip-load steps with the nominal
// and with the identified model; the report's section. The truth is the plant the log came from.
std::string IdentificationSection(const std::string& dir) {
  const LoadedConfig ex = LoadExperimentFile((fs::path(dir) / "excite_tipload.yaml").string());
  Experiment e(ex.config, ex.source);
  Recording rec;
  e.Run(rec);
  const identification::IdentificationLog log = ToIdentificationLog(rec, "excite_tipload");
  const Model nominal = Model::FromDescription(ex.config.robot.chain);
  identification::EquationErrorOptions o;
  o.free = {"mt", "m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  const Parametrization set = RodStructuredSet(nominal);
  const identification::FitResult fit = identification::FitEquationError(
      nominal, set, RodParametersOf(ex.config.robot.chain), {log}, o);
  const Eigen::VectorXd truth = RodParametersOf(PlantChain(ex.config, ex.source));
  const RobotConfig identified = WithRodParameters(ex.config.robot, fit.full);
  char row[400];
  std::string md =
      "## Identification (equation error) and the Fig. 5 steps with the identified model\n\n"
      "excite_tipload: multi-sine torque with brake segments, 0.5 kg at the tip of the plant, "
      "ideal sensors.\n\n"
      "| parameter | true | identified | std |\n|---|---|---|---|\n";
  for (size_t k = 0; k < fit.names.size(); ++k) {
    std::snprintf(row, sizeof(row), "| %s | %.4g | %.6g | %.2g |\n", fit.names[k].c_str(),
                  truth[set.IndexOf(fit.names[k])], fit.estimate[k], fit.stddev[k]);
    md += row;
  }
  // Steps are judged by overshoot, settling and the final error (a whole-run rms of a step is
  // mostly the step itself).
  md +=
      "\n| run | controller model | overshoot | settling time (1 mm band) | steady-state error "
      "|\n|---|---|---|---|---|\n";
  for (const char* name : {"fig5a_tipload", "fig5b_tipload"}) {
    LoadedConfig lc = LoadExperimentFile((fs::path(dir) / (std::string(name) + ".yaml")).string());
    for (int variant = 0; variant < 2; ++variant) {
      if (variant == 1) lc.config.controller.model = identified;
      Experiment run(lc.config, lc.source);
      Recording r2;
      run.Run(r2);
      const Metrics m = MetricsOf(run, r2);
      std::snprintf(row, sizeof(row), "| %s | %s | %.4g mm | %.3g s | %.3g mm |\n", name,
                    variant ? "identified" : "nominal", m.overshoot[0] * 1e3, m.settling_time[0],
                    m.steady_state_error_true[0] * 1e3);
      md += row;
    }
  }
  return md;
}

// The paper's figures (paper_figures.py, each run by its role) and one content figure of every
// run (plot.py) into plots/; false (and a line on `problems`) if any failed.
bool MakePlots(const std::string& output_dir, const std::vector<LoadedConfig>& loaded,
               const std::map<std::string, RunReport>& reports, const std::string& map_path,
               std::ostream& problems) {
  auto runs = [&](const std::vector<std::string>& names) {
    std::vector<std::string> out;
    for (const auto& n : names) out.push_back(reports.at(n).output_path);
    return out;
  };
  std::vector<std::string> args = {"--out", output_dir};
  const std::vector<std::pair<std::string, std::vector<std::string>>> roles = {
      {"--fig5a", {"fig5a_ideal", "fig5a_realistic", "fig5a_tipload"}},
      {"--fig5b", {"fig5b_ideal", "fig5b_realistic", "fig5b_tipload"}},
      {"--fig6", {"fig6_ideal", "fig6_realistic"}},
      {"--fig2", {"fig2_ptp_ideal", "fig2_ptp_realistic"}}};
  for (const auto& [flag, names] : roles) {
    args.push_back(flag);
    for (const auto& path : runs(names)) args.push_back(path);
  }
  args.insert(args.end(), {"--map", map_path});
  // The experiments' start poses on Fig. 8 (joints 1 and 2), runs that share one named together.
  std::vector<std::pair<std::string, Vector>> poses;
  for (const LoadedConfig& lc : loaded) {
    if (lc.config.name.find("_ideal") == std::string::npos) continue;
    const Model model = Model::FromDescription(lc.config.robot.chain);
    const Vector q = InitialJointAngles(lc.config, model, lc.source);
    auto same = std::find_if(poses.begin(), poses.end(),
                             [&](const auto& p) { return (p.second - q).norm() < 1e-12; });
    if (same == poses.end()) {
      poses.emplace_back(lc.config.name, q);
    } else {
      same->first += "," + lc.config.name;
    }
  }
  for (const auto& [names, q] : poses) {
    args.push_back("--pose");
    args.push_back(Format("%s=%.17g,%.17g", names.c_str(), q[0], q[1]));
  }
  const std::string log = (fs::path(output_dir) / "plots.log").string();
  bool plotted = RunPythonScript("paper_figures.py", args, log, problems) == 0;
  std::vector<std::string> each = {"-o", (fs::path(output_dir) / "plots").string(), "--"};
  for (const auto& [name, r] : reports) each.push_back(r.output_path);
  const std::string each_log = (fs::path(output_dir) / "plots" / "plots.log").string();
  fs::create_directories(fs::path(output_dir) / "plots");
  plotted = RunPythonScript("plot.py", each, each_log, problems) == 0 && plotted;
  if (!plotted)
    problems << Format("passivearm: plots not made (see %s and %s)\n", log.c_str(),
                       each_log.c_str());
  return plotted;
}

// Everything the report is made of.
// The calibrated hardware profile (docs/hardware_profile.md) against the paper's measured
// numbers: the Fig. 5 steps nominal and with 0.5 kg at the tip (mean over seeds 1-5, as the
// calibration averaged them) and the point-to-point scatter of the passive joint (seeds 1-10).
std::string HardwareSection(const std::string& dir, int* failures) {
  auto run = [&](const std::string& name, double tip, std::uint64_t seed) {
    LoadedConfig lc = LoadExperimentFile((fs::path(dir) / (name + ".yaml")).string());
    lc.config.plant.tip_mass += tip;
    lc.config.seed = seed;
    lc.config.controller.predict = false;
    SimulatedRun r = SimulateExperiment(lc.config, lc.source, false);
    if (!r.result.ok()) ++*failures;
    return r;
  };
  std::string md =
      "## The calibrated hardware profile\n\n"
      "`hardware_fig5a`, `hardware_fig5b`, `hardware_fig2_ptp`: the realistic configs with error "
      "sources whose magnitudes a seeded search chose to meet the paper's numbers together "
      "(docs/hardware_profile.md: the procedure, and how sensitive each number is). Steps: mean "
      "steady-state error over seeds 1-5; point to point: the passive joint's final error over "
      "seeds 1-10.\n\n| quantity | paper (hardware) | this profile | ratio |\n|---|---|---|---|\n";
  char row[256];
  const struct {
    const char* name;
    const char* label;
    double tip, paper;
  } steps[] = {{"hardware_fig5a", "y, nominal", 0.0, 0.14},
               {"hardware_fig5a", "y, 0.5 kg at the tip", 0.5, 0.24},
               {"hardware_fig5b", "x, nominal", 0.0, 0.08},
               {"hardware_fig5b", "x, 0.5 kg at the tip", 0.5, 0.18}};
  for (const auto& st : steps) {
    double sum = 0.0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
      sum += run(st.name, st.tip, seed).metrics.steady_state_error_true[0];
    const double mm = 1e3 * sum / 5.0;
    std::snprintf(row, sizeof(row), "| steady-state error of %s | %.2f mm | %.3f mm | %.2f |\n",
                  st.label, st.paper, mm, mm / st.paper);
    md += row;
  }
  std::vector<double> e;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SimulatedRun r = run("hardware_fig2_ptp", 0.0, seed);
    const LoadedConfig lc = LoadExperimentFile((fs::path(dir) / "hardware_fig2_ptp.yaml").string());
    e.push_back(r.recording.state_q(r.recording.size - 1, 1) - lc.config.controller.ptp.goal[1]);
  }
  double worst = 0.0;
  for (double x : e) worst = std::max(worst, std::abs(x));
  const double std_dev = MeanAndSd(e).sd;
  std::snprintf(row, sizeof(row),
                "| point-to-point scatter of the passive joint (std) | 1.7e-4 rad | %.2g rad | "
                "%.2f |\n| point-to-point error of the passive joint (largest) | below 1.3e-3 "
                "rad | %.2g rad | |\n",
                std_dev, std_dev / 1.7e-4, worst);
  md += row;
  return md;
}

struct ReportInputs {
  const std::vector<LoadedConfig>* loaded = nullptr;
  std::map<std::string, RunReport> reports;
  Repeatability repeatability;
  SingularityCheck singularity;
  std::string identification, hardware;
  std::vector<AdaptiveRow> adaptive;
  RobustnessStudy robustness, hardware_robustness;
  bool plotted = false;
};

const LoadedConfig& ConfigNamed(const ReportInputs& in, const std::string& name) {
  for (const LoadedConfig& lc : *in.loaded) {
    if (lc.config.name == name) return lc;
  }
  PASSIVEARM_CHECK(false);  // PaperSet() has every name asked for
  return in.loaded->front();
}

// One count of joint j's encoder in rad (0 for an ideal sensor).
double EncoderCount(const ExperimentConfig& c, int j) {
  const auto& counts = c.sensors.encoder_counts;
  if (counts.empty()) return 0.0;
  const double n = counts.size() == 1 ? counts[0] : counts[j];
  return n > 0 ? 2.0 * M_PI / n : 0.0;
}

// The largest |y_d - y| of a tracking run and when it happens, and the reference's velocity
// jumps (the corners of the ramp), from a rerun of the config.
struct TrackingPeak {
  double error = 0.0, time = 0.0, nearest_jump = NAN;
};
TrackingPeak PeakOf(const LoadedConfig& lc) {
  Experiment e(lc.config, lc.source);
  Recording rec;
  e.Run(rec);
  TrackingPeak p;
  const int c = e.controlled()[0];
  for (int s = 0; s < rec.size; ++s) {
    const double err = std::abs(rec.ref_p(s, 0) - rec.p(s, c));
    if (err > p.error) p.error = err, p.time = rec.time[s];
  }
  for (int s = 1; s < rec.size; ++s) {
    if (std::abs(rec.ref_pd(s, 0) - rec.ref_pd(s - 1, 0)) > 1e-6 &&
        !(std::abs(rec.time[s] - p.time) >= std::abs(p.nearest_jump - p.time)))
      p.nearest_jump = rec.time[s];
  }
  return p;
}

// The results table against the paper's numbers; every row says in its last column why the
// number is what it is, with figures measured from the runs.
std::string ResultsTable(const ReportInputs& in) {
  auto metrics = [&](const std::string& name) -> const Metrics& {
    return in.reports.at(name).metrics;
  };
  auto sse = [&](const std::string& name) { return metrics(name).steady_state_error_measured[0]; };
  auto sse_true = [&](const std::string& name) { return metrics(name).steady_state_error_true[0]; };
  const ExperimentConfig& realistic = ConfigNamed(in, "fig5a_realistic").config;
  const double count2 = EncoderCount(realistic, 1);
  const double tip_count = count2 * realistic.robot.chain.links[1].length;  // m at the tip
  char row[1024];
  std::ostringstream md;
  md << "## Results table\n\n";
  md << "| experiment | paper | simulated | sensor model | run | why |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& [name, label, paper] :
       {std::tuple{"fig5a", "step, y controlled (Fig. 5a): error after convergence", "0.14 mm"},
        std::tuple{"fig5b", "step, x controlled (Fig. 5b): error after convergence", "0.08 mm"}}) {
    const std::string r = std::string(name) + "_realistic", i = std::string(name) + "_ideal";
    std::snprintf(row, sizeof(row),
                  "| %s | %s | %s measured (%s true) | realistic | %s | the arm comes to rest "
                  "within one count of joint 2's encoder (up to %s at the tip): %.2g counts "
                  "measured, %.2g true; the encoder's resolution, not the law, bounds it |\n",
                  label, paper, Mm(sse(r)).c_str(), Mm(sse_true(r)).c_str(), r.c_str(),
                  Mm(tip_count).c_str(), sse(r) / tip_count, sse_true(r) / tip_count);
    md << row;
    std::snprintf(row, sizeof(row),
                  "| %s | %s | %s | ideal | %s | differs in kind: exact sensors and model, the "
                  "integral term converges to zero error (%.2g of the realistic run's) |\n",
                  label, paper, Mm(sse(i)).c_str(), i.c_str(), sse(i) / sse(r));
    md << row;
  }
  for (const auto& [name, coordinate, paper] :
       {std::tuple{"fig5a", "y", "0.24 mm"}, std::tuple{"fig5b", "x", "0.18 mm"}}) {
    const std::string t = std::string(name) + "_tipload", i = std::string(name) + "_ideal";
    std::snprintf(row, sizeof(row),
                  "| robustness, 0.5 kg at the tip, nominal model, %s step | %s | %s | ideal | %s "
                  "| differs in kind: the arm is horizontal, so at rest the load is a constant "
                  "torque error that the integral term removes (%s without the load); the "
                  "hardware's rise with load is compared under realistic sensors in the "
                  "robustness table |\n",
                  coordinate, paper, Mm(sse(t)).c_str(), t.c_str(), Mm(sse(i)).c_str());
    md << row;
  }
  for (const char* name : {"fig6_ideal", "fig6_realistic"}) {
    const Metrics& m = metrics(name);
    const TrackingPeak peak = PeakOf(ConfigNamed(in, name));
    std::snprintf(row, sizeof(row),
                  "| tracking (Fig. 6, 7): rms error of y over the run | follows except just "
                  "after velocity jumps | %s (max \\|tau\\| %s commanded, %s applied) | %s | %s | "
                  "the largest error, %s, is at t = %.3f s, %.0f ms after the velocity jump at "
                  "%.2f s: as in the paper |\n",
                  Mm(m.rms_tracking_error[0]).c_str(), Num(m.max_abs_torque[0], "N m").c_str(),
                  Num(m.max_abs_torque_applied[0], "N m").c_str(),
                  std::string(name).find("ideal") != std::string::npos ? "ideal" : "realistic",
                  name, Mm(peak.error).c_str(), peak.time, 1e3 * (peak.time - peak.nearest_jump),
                  peak.nearest_jump);
    md << row;
  }
  {
    const Repeatability& rep = in.repeatability;
    double mean = 0.0;
    for (double e : rep.errors) mean += e / std::max<size_t>(1, rep.errors.size());
    const double count = EncoderCount(ConfigNamed(in, "fig2_ptp_realistic").config, 1);
    std::snprintf(
        row, sizeof(row),
        "| point-to-point (Fig. 2): largest passive-joint positioning error over %zu runs | < "
        "1.3e-3 rad | %.3g rad | realistic + position noise, seeds 1..%zu | fig2_ptp_realistic | "
        "all runs share a bias of %.3g rad (the mean error, %.2g counts of joint 2's encoder, "
        "one count = %.3g rad) with a scatter of %.2g rad: the bias, not the scatter, sets the "
        "largest error |\n"
        "| point-to-point (Fig. 2): std of the final passive angle over %zu runs | 1.7e-4 rad | "
        "%.3g rad | realistic + position noise | fig2_ptp_realistic | %.1f times below the "
        "paper's: the runs differ only in their seed (the random draws of the noise), so this "
        "scatter is the noise's effect alone |\n",
        rep.errors.size(), rep.worst, rep.errors.size(), mean, count > 0 ? mean / count : NAN,
        count, rep.stddev, rep.errors.size(), rep.stddev, 1.7e-4 / rep.stddev);
    md << row;
    const LoadedConfig& lc = ConfigNamed(in, "fig2_ptp_ideal");
    Experiment e(lc.config, lc.source);
    Recording rec;
    e.Run(rec);
    const int j = e.plant_model().passive_joints()[0];
    std::snprintf(row, sizeof(row),
                  "| point-to-point (Fig. 2): passive-joint positioning error | < 1.3e-3 rad | "
                  "%.3g rad | ideal | fig2_ptp_ideal | differs in kind: exact sensors, the "
                  "passive joint converges to its goal |\n",
                  std::abs(rec.state_q(rec.size - 1, j) - e.goal()[j]));
    md << row;
    std::snprintf(row, sizeof(row),
                  "| dynamic singularity (Fig. 8): det(M2H1) = 0 for y and for x controlled | the "
                  "two sets alternate | %d zero crossings on a %d x %d grid, all within %.2g rad "
                  "of the analytic curve (M21 - M22) L2 cos(phi+psi) = M22 L1 cos(phi) (sin for "
                  "x); the sets alternate (fig8_singularity.png) | model | fig8_singularity.h5 | "
                  "the same in kind: a property of the model, no sensor involved |\n",
                  in.singularity.crossings, in.singularity.grid, in.singularity.grid,
                  in.singularity.worst_phi);
    md << row;
  }
  return md.str();
}

std::string ReportMarkdown(const ReproduceOptions& options, const ReportInputs& in) {
  auto drift = [&](const std::string& name) {
    return in.reports.at(name).metrics.drift_velocity.size()
               ? in.reports.at(name).metrics.drift_velocity[0]
               : NAN;
  };
  std::ostringstream md;
  md << "# passivearm reproduce: Arai & Tachi (1991), simulated\n\n";
  md << "Generated by `passivearm reproduce` (version " << Version()
     << "). Every number below comes "
     << "from the result files in this folder; the sensor model of each run is named. The paper's "
     << "numbers come from real hardware (encoders, friction, noise); an ideal simulation "
        "converges "
     << "to zero error, so only the realistic and tip-load rows are comparable in kind.\n\n";
  md << "Sensor models: **ideal** = true joint angles and velocities; **realistic** = encoder "
     << "quantisation, velocity from a filtered difference, passive-joint friction and torque "
     << "quantisation (values and reasons in experiments/configs/README.md).\n\n";
  md << ResultsTable(in);
  md << "\nrepeatability.csv lists the final passive angle of every point-to-point repetition.\n\n";
  md << "## Internal motion of the compensating coordinate\n\n";
  md << "docs/equations.md: with ideal sensors and a triple pole at -10 rad/s, x keeps drifting at "
        "about "
     << "6 mm/s after the Fig. 5a step and y at about 10 mm/s after Fig. 5b.\n\n";
  md << "| run | drift of the compensating coordinate over the final window |\n|---|---|\n";
  for (const char* name : {"fig5a_ideal", "fig5b_ideal", "fig5a_realistic", "fig5b_realistic"}) {
    md << "| " << name << " | " << Num(drift(name) * 1e3, "mm/s") << " |\n";
  }
  md << "\n" << in.identification;
  md << "\n" << AdaptiveSection(in.adaptive);
  md << "\n" << in.hardware;
  md << "\n## Robustness table (Monte Carlo, Fig. 5 steps)\n\n"
     << "The paper's robustness test (0.5 kg at the tip, nominal model), extended: the Fig. 5a "
        "(y) and 5b (x) steps with realistic sensors, on the nominal arm and with 0.5 kg at the "
        "tip, each with the nominal model, a model identified from an excitation run on the same "
        "plant (mt, m2, D1, J_M by equation error), and the adaptive law (RLS on mt). "
     << options.robustness_samples
     << " runs per cell, the second link's mass drawn within ±5% in each; mean ± std, lengths in "
        "mm. "
        "The paper's values are from hardware and are the measured steady-state error. Produced by "
        "the sweep files in robustness/ (rerun one with `passivearm sweep robustness/<file>.yaml`) "
        "and `passivearm table robustness/nominal robustness/tipload --by step,scenario --units "
        "mm`.\n\n"
     << in.robustness.table << "\n"
     << in.robustness.trend << "\n";
  md << "\n## Robustness table on the calibrated hardware profile\n\n"
     << "The same study with `hardware_fig5a` as the base (its 5b rows are that config with x "
        "controlled, as `hardware_fig5b` is), the identification's excitation run on the same "
        "plant (the profile's friction, sensors and drive); in robustness_hardware/.\n\n"
     << in.hardware_robustness.table << "\n"
     << in.hardware_robustness.trend << "\n";
  md << "\n## Runs\n\n| run | status | samples | wall time |\n|---|---|---|---|\n";
  for (const std::string& name : PaperSet()) {
    const RunReport& r = in.reports.at(name);
    md << "| " << name << " | " << ToString(r.status)
       << (r.message.empty() ? "" : " (" + r.message + ")") << " | " << r.samples << " | "
       << Num(r.wall_seconds, "s") << " |\n";
  }
  if (in.plotted) {
    md << "\n## Figures\n\n";
    for (const char* fig : {"fig2_ptp.png", "fig5_steps.png", "fig6_tracking.png", "fig7_stick.png",
                            "fig8_singularity.png"}) {
      if (fs::exists(fs::path(options.output_dir) / fig))
        md << "![" << fig << "](" << fig << ")\n\n";
    }
    md << "Every run on its own (angles, coordinates, error, torque, singularity measure): "
          "plots/<run>.png.\n";
  }
  return md.str();
}

}  // namespace

int Reproduce(const ReproduceOptions& options, std::ostream& report, std::ostream& problems) {
  const std::string dir = options.configs_dir.empty() ? DefaultConfigsDir() : options.configs_dir;
  // Load all configs first, so a bad one stops before anything runs.
  std::vector<LoadedConfig> loaded;
  for (const std::string& name : PaperSet()) {
    loaded.push_back(LoadExperimentFile((fs::path(dir) / (name + ".yaml")).string()));
  }
  fs::create_directories(options.output_dir);
  ReportInputs in;
  in.loaded = &loaded;
  int failures = 0;
  const LoadedConfig* ptp = nullptr;
  for (const LoadedConfig& lc : loaded) {
    RunOptions ro;
    ro.output_dir = options.output_dir;
    ro.overwrite = options.overwrite;
    const RunReport r = RunExperiment(lc.config, lc.source, ro);
    report << Format("%-18s %-6s %6.3f s  %s\n", lc.config.name.c_str(), ToString(r.status),
                     r.wall_seconds, r.output_path.c_str());
    if (r.status != RunStatus::kOk) ++failures;
    in.reports[lc.config.name] = r;
    if (lc.config.name == "fig2_ptp_realistic") ptp = &lc;
  }
  PASSIVEARM_CHECK(ptp != nullptr);  // PaperSet() has it
  in.repeatability = RunRepeatability(*ptp, options.repetitions, options.output_dir);
  failures += in.repeatability.failures;
  report << Format("repeatability: %zu runs, largest passive error %.3g rad, std %.3g rad\n",
                   in.repeatability.errors.size(), in.repeatability.worst, in.repeatability.stddev);
  in.singularity = CheckSingularityMaps(options.output_dir);
  in.identification = IdentificationSection(dir);
  in.hardware = HardwareSection(dir, &failures);
  // Adaptive control: fixed, adaptive and true models on the three adaptive experiments.
  in.adaptive = RunAdaptiveStudy(dir, options.output_dir, options.overwrite);
  for (const AdaptiveRow& r : in.adaptive) failures += r.status != "ok";
  report << Format("adaptive: %zu runs\n", in.adaptive.size());
  // The robustness table, extended: a Monte Carlo sweep of the Fig. 5 steps.
  in.robustness = RunRobustnessStudy(dir, options.output_dir, options.robustness_samples, 0);
  in.hardware_robustness =
      RunRobustnessStudy(dir, options.output_dir, options.robustness_samples, 0, "hardware_fig5a",
                         "robustness_hardware", /*excite_on_base=*/true);
  failures += in.robustness.failures + in.hardware_robustness.failures;
  report << Format("robustness: %d runs, %d failed, %.1f s\n", in.robustness.runs,
                   in.robustness.failures, in.robustness.wall_seconds);
  report << Format("robustness on the hardware profile: %d runs, %d failed, %.1f s\n",
                   in.hardware_robustness.runs, in.hardware_robustness.failures,
                   in.hardware_robustness.wall_seconds);
  if (options.plots)
    in.plotted =
        MakePlots(options.output_dir, loaded, in.reports, in.singularity.map_path, problems);
  std::ofstream(fs::path(options.output_dir) / "report.md") << ReportMarkdown(options, in);
  report << Format("report: %s\n", (fs::path(options.output_dir) / "report.md").string().c_str());
  return failures ? 1 : 0;
}

}  // namespace passivearm::experiments
