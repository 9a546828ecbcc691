#include "passivearm/experiments/reproduce.hpp"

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
#ifndef PASSIVEARM_PLOT_SCRIPT
#define PASSIVEARM_PLOT_SCRIPT ""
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

std::string DefaultConfigsDir() {
  for (const char* dir : {PASSIVEARM_SOURCE_CONFIGS, PASSIVEARM_INSTALLED_CONFIGS}) {
    if (*dir && fs::exists(fs::path(dir) / "fig5a_ideal.yaml")) return dir;
  }
  return "experiments/configs";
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
  double mean = 0.0, var = 0.0;
  for (double e : out.errors) {
    out.worst = std::max(out.worst, std::abs(e));
    mean += e / out.errors.size();
  }
  for (double e : out.errors)
    var += (e - mean) * (e - mean) / std::max<size_t>(1, out.errors.size() - 1);
  out.stddev = std::sqrt(var);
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
  WriteSingularityMap(out.map_path, map, "paper_arm", true);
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
  md +=
      "\n| run | controller model | rms error of the controlled coordinate | steady-state error "
      "|\n|---|---|---|---|\n";
  for (const char* name : {"fig5a_tipload", "fig5b_tipload"}) {
    LoadedConfig lc = LoadExperimentFile((fs::path(dir) / (std::string(name) + ".yaml")).string());
    for (int variant = 0; variant < 2; ++variant) {
      if (variant == 1) lc.config.controller.model = identified;
      Experiment run(lc.config, lc.source);
      Recording r2;
      run.Run(r2);
      const Metrics m = MetricsOf(run, r2);
      std::snprintf(row, sizeof(row), "| %s | %s | %.4g mm | %.3g mm |\n", name,
                    variant ? "identified" : "nominal", m.rms_tracking_error[0] * 1e3,
                    m.steady_state_error_true[0] * 1e3);
      md += row;
    }
  }
  return md;
}

// The figures, with Debian's Python; false (and a line on `problems`) if any failed.
bool MakePlots(const std::string& output_dir, const std::map<std::string, RunReport>& reports,
               const std::string& map_path, std::ostream& problems) {
  std::string cmd =
      "/usr/bin/python3 '" + std::string(PASSIVEARM_PLOT_SCRIPT) + "' --out '" + output_dir + "'";
  for (const auto& [name, r] : reports) cmd += " '" + r.output_path + "'";
  cmd += " > '" + output_dir + "/plots.log' 2>&1";
  bool plotted = fs::exists(PASSIVEARM_PLOT_SCRIPT) && std::system(cmd.c_str()) == 0;
  const std::string sing = "/usr/bin/python3 '" +
                           fs::path(PASSIVEARM_PLOT_SCRIPT).parent_path().string() +
                           "/plot_singularity.py' '" + map_path + "' '" + output_dir +
                           "/fig8_singularity.png' >> '" + output_dir + "/plots.log' 2>&1";
  plotted = plotted && std::system(sing.c_str()) == 0;
  if (!plotted)
    problems << Format("passivearm: plots not made (see %s/plots.log)\n", output_dir.c_str());
  return plotted;
}

// Everything the report is made of.
struct ReportInputs {
  const std::vector<LoadedConfig>* loaded = nullptr;
  std::map<std::string, RunReport> reports;
  Repeatability repeatability;
  SingularityCheck singularity;
  std::string identification;
  std::vector<AdaptiveRow> adaptive;
  RobustnessStudy robustness;
  bool plotted = false;
};

// The results table against the paper's numbers.
std::string ResultsTable(const ReportInputs& in) {
  auto sse = [&](const std::string& name) {
    return in.reports.at(name).metrics.steady_state_error_measured[0];
  };
  auto sse_true = [&](const std::string& name) {
    return in.reports.at(name).metrics.steady_state_error_true[0];
  };
  std::ostringstream md;
  md << "## Results table\n\n";
  md << "| experiment | paper | simulated | sensor model | run |\n|---|---|---|---|---|\n";
  md << "| step, y controlled (Fig. 5a): error after convergence | 0.14 mm | "
     << Mm(sse("fig5a_realistic")) << " measured (" << Mm(sse_true("fig5a_realistic"))
     << " true) | realistic | fig5a_realistic |\n";
  md << "| step, y controlled (Fig. 5a): error after convergence | 0.14 mm | "
     << Mm(sse("fig5a_ideal")) << " | ideal | fig5a_ideal |\n";
  md << "| step, x controlled (Fig. 5b): error after convergence | 0.08 mm | "
     << Mm(sse("fig5b_realistic")) << " measured (" << Mm(sse_true("fig5b_realistic"))
     << " true) | realistic | fig5b_realistic |\n";
  md << "| step, x controlled (Fig. 5b): error after convergence | 0.08 mm | "
     << Mm(sse("fig5b_ideal")) << " | ideal | fig5b_ideal |\n";
  md << "| robustness, 0.5 kg at the tip, nominal model, y step | 0.24 mm | "
     << Mm(sse("fig5a_tipload")) << " | ideal | fig5a_tipload |\n";
  md << "| robustness, 0.5 kg at the tip, nominal model, x step | 0.18 mm | "
     << Mm(sse("fig5b_tipload")) << " | ideal | fig5b_tipload |\n";
  for (const char* name : {"fig6_ideal", "fig6_realistic"}) {
    const Metrics& m = in.reports.at(name).metrics;
    md << "| tracking (Fig. 6, 7): rms error of y over the run | follows except just after "
          "velocity jumps | "
       << Mm(m.rms_tracking_error[0]) << " (max |tau| " << Num(m.max_abs_torque[0], "N m") << ") | "
       << (std::string(name).find("ideal") != std::string::npos ? "ideal" : "realistic") << " | "
       << name << " |\n";
  }
  {
    char row[512];
    std::snprintf(
        row, sizeof(row),
        "| point-to-point (Fig. 2): largest passive-joint positioning error over %zu runs | < "
        "1.3e-3 rad | %.3g rad | realistic + position noise, seeds 1..%zu | fig2_ptp_realistic |\n"
        "| point-to-point (Fig. 2): std of the final passive angle over %zu runs | 1.7e-4 rad | "
        "%.3g rad | realistic + position noise | fig2_ptp_realistic |\n",
        in.repeatability.errors.size(), in.repeatability.worst, in.repeatability.errors.size(),
        in.repeatability.errors.size(), in.repeatability.stddev);
    md << row;
    for (const LoadedConfig& lc : *in.loaded) {
      if (lc.config.name != "fig2_ptp_ideal") continue;
      Experiment e(lc.config, lc.source);
      Recording rec;
      e.Run(rec);
      const int j = e.plant_model().passive_joints()[0];
      std::snprintf(row, sizeof(row),
                    "| point-to-point (Fig. 2): passive-joint positioning error | < 1.3e-3 rad | "
                    "%.3g rad | ideal | fig2_ptp_ideal |\n",
                    std::abs(rec.state_q(rec.size - 1, j) - e.goal()[j]));
      md << row;
    }
    std::snprintf(row, sizeof(row),
                  "| dynamic singularity (Fig. 8): det(M2H1) = 0 for y and for x controlled | the "
                  "two sets alternate | %d zero crossings on a %d x %d grid, all within %.2g rad "
                  "of the analytic curve (M21 - M22) L2 cos(phi+psi) = M22 L1 cos(phi) (sin for "
                  "x); the sets alternate (fig8_singularity.png) | model | fig8_singularity.h5 |\n",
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
  md << "\n## Robustness table (Monte Carlo, Fig. 5 steps)\n\n"
     << "The paper's robustness test (0.5 kg at the tip, nominal model), extended: the Fig. 5a "
        "(y) and 5b (x) steps with realistic sensors, on the nominal arm and with 0.5 kg at the "
        "tip, each with the nominal model, a model identified from an excitation run on the same "
        "plant (mt, m2, D1, J_M by equation error), and the adaptive law (RLS on mt). "
     << options.robustness_samples
     << " runs per cell, the second link's mass drawn within ±5% in each; mean ± std in SI (m). "
        "The paper's values are from hardware and are the measured steady-state error. Produced by "
        "the sweep files in robustness/ (rerun one with `passivearm sweep robustness/<file>.yaml`) "
        "and `passivearm table robustness/nominal robustness/tipload --by step,scenario`.\n\n"
     << in.robustness.table;
  md << "\n## Runs\n\n| run | status | samples | wall time |\n|---|---|---|---|\n";
  for (const std::string& name : PaperSet()) {
    const RunReport& r = in.reports.at(name);
    md << "| " << name << " | " << ToString(r.status)
       << (r.message.empty() ? "" : " (" + r.message + ")") << " | " << r.samples << " | "
       << Num(r.wall_seconds, "s") << " |\n";
  }
  if (in.plotted) {
    md << "\n## Figures\n\n";
    for (const char* fig :
         {"fig5_steps.png", "fig6_tracking.png", "fig7_stick.png", "stick_fig2_ptp_ideal.png",
          "stick_fig2_ptp_realistic.png", "fig8_singularity.png", "torque_singularity.png"}) {
      if (fs::exists(fs::path(options.output_dir) / fig))
        md << "![" << fig << "](" << fig << ")\n\n";
    }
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
  // Adaptive control: fixed, adaptive and true models on the three adaptive experiments.
  in.adaptive = RunAdaptiveStudy(dir, options.output_dir, options.overwrite);
  for (const AdaptiveRow& r : in.adaptive) failures += r.status != "ok";
  report << Format("adaptive: %zu runs\n", in.adaptive.size());
  // The robustness table, extended: a Monte Carlo sweep of the Fig. 5 steps.
  in.robustness = RunRobustnessStudy(dir, options.output_dir, options.robustness_samples, 0);
  failures += in.robustness.failures;
  report << Format("robustness: %d runs, %d failed, %.1f s\n", in.robustness.runs,
                   in.robustness.failures, in.robustness.wall_seconds);
  if (options.plots)
    in.plotted = MakePlots(options.output_dir, in.reports, in.singularity.map_path, problems);
  std::ofstream(fs::path(options.output_dir) / "report.md") << ReportMarkdown(options, in);
  report << Format("report: %s\n", (fs::path(options.output_dir) / "report.md").string().c_str());
  return failures ? 1 : 0;
}

}  // namespace passivearm::experiments
