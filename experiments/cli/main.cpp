// passivearm: the command-line interface (CLI11 lives in this file only).
//
// Exit status: 0 success, 1 a run failed (its status is not "ok"), 2 bad input.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>

#include "passivearm/experiments/budget.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/fit_command.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/csv_log.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/plot_command.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/experiments/singularity_file.hpp"
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/experiments/table.hpp"

namespace {

using namespace passivearm::experiments;

void ProgressBar(const std::string& name, double fraction) {
  if (!isatty(fileno(stderr))) return;
  const int width = 30, filled = static_cast<int>(fraction * width);
  std::fprintf(stderr, "\r  %-24s [%.*s%*s] %3d%%", name.c_str(), filled,
               "##############################", width - filled, "",
               static_cast<int>(fraction * 100));
  if (fraction >= 1.0) std::fprintf(stderr, "\r%*s\r", width + 40, "");
  std::fflush(stderr);
}

// A sweep's progress on a terminal: runs done, failures, the time left at the pace so far.
std::function<void(size_t, size_t, int)> SweepProgressBar(const std::string& name) {
  if (!isatty(fileno(stderr))) return {};
  const auto start = std::chrono::steady_clock::now();
  return [name, start](size_t done, size_t total, int failures) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = done ? elapsed * static_cast<double>(total - done) / done : NAN;
    const int width = 30, filled = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r  %s [%.*s%*s] %zu/%zu runs, %d failed, ETA %.0f s   ", name.c_str(),
                 filled, "##############################", width - filled, "", done, total,
                 failures, eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

// The first comment line of a file (a sweep's description), without its '#'.
std::string FirstComment(const std::string& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) != 0) break;
    const size_t text = line.find_first_not_of("# ");
    if (text != std::string::npos) return line.substr(text);
  }
  return "";
}

// `passivearm list`: the shipped configs and sweeps, each with its description.
int List() {
  namespace fs = std::filesystem;
  auto sorted = [](const std::string& dir) {
    std::vector<fs::path> files;
    if (fs::is_directory(dir)) {
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".yaml") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
  };
  const std::string configs = DefaultConfigsDir(), sweeps = DefaultSweepsDir();
  std::printf("configs (%s; passivearm run FILE):\n", configs.c_str());
  for (const fs::path& f : sorted(configs)) {
    const LoadedConfig lc = LoadExperimentFile(f.string());
    std::printf("  %-28s %s\n", f.stem().c_str(), lc.config.description.c_str());
  }
  std::printf("sweeps (%s; passivearm sweep FILE):\n", sweeps.c_str());
  for (const fs::path& f : sorted(sweeps))
    std::printf("  %-28s %s\n", f.stem().c_str(), FirstComment(f.string()).c_str());
  return 0;
}

// `run --dump-config`: every config loaded and built as a run would be (models, laws, sizes),
// then printed fully resolved, defaults filled in; nothing is simulated or written.
int DumpConfigs(const std::vector<std::string>& configs, bool allow_large) {
  std::vector<std::string> texts;
  for (const auto& path : configs) {
    const LoadedConfig lc = LoadExperimentFile(path);
    const passivearm::experiments::Experiment e(lc.config, lc.source);
    CheckRunSize(lc.config, e, lc.source, allow_large);
    texts.push_back(EmitExperiment(lc.config));
  }
  for (size_t i = 0; i < texts.size(); ++i)
    std::printf("%s%s\n", i ? "---\n" : "", texts[i].c_str());
  return 0;
}

int Run(const std::vector<std::string>& configs, const std::string& out, bool overwrite,
        bool allow_large) {
  // Load every config first: a bad one stops everything before anything runs.
  std::vector<LoadedConfig> loaded;
  for (const auto& path : configs) loaded.push_back(LoadExperimentFile(path));
  int failures = 0;
  for (const LoadedConfig& lc : loaded) {
    RunOptions o;
    o.output_dir = out;
    o.overwrite = overwrite;
    o.allow_large = allow_large;
    o.progress = [&](double f) { ProgressBar(lc.config.name, f); };
    const RunReport r = RunExperiment(lc.config, lc.source, o);
    std::printf("%s: %s (%d samples, %.3f s wall time) -> %s\n", lc.config.name.c_str(),
                ToString(r.status), r.samples, r.wall_seconds, r.output_path.c_str());
    if (!r.message.empty()) std::printf("  %s\n", r.message.c_str());
    for (const auto& w : r.warnings) std::fprintf(stderr, "  warning: %s\n", w.c_str());
    std::printf("%s", FormatMetrics(r.metrics).c_str());
    if (r.status != passivearm::RunStatus::kOk) ++failures;
  }
  return failures ? 1 : 0;
}

// Every subcommand's options, filled by CLI11.
struct Commands {
  CLI::App *run, *reproduce, *singularity, *fit, *import, *export_, *sweep, *table, *list, *plot,
      *animate, *budget;
  std::vector<std::string> configs;
  std::string out = "out", reproduce_out = "out/reproduce", configs_dir;
  bool overwrite = false, skip_plots = false, no_plot = false, allow_large = false;
  bool dump_config = false;
  SingularityCommand sing;
  FitCommand fit_command;
  ImportCommand import_command;
  ExportCommand export_command;
  SweepCommand sweep_command;
  TableCommand table_command;
  BudgetCommand budget_command;
  PlotCommand plot_command;
  AnimateCommand animate_command;
};

void AddRunAndReproduce(CLI::App& app, Commands& c) {
  c.run = app.add_subcommand("run", "Run experiment configs; one HDF5 result per config");
  c.run->add_option("CONFIG", c.configs, "Experiment YAML files")
      ->required()
      ->check(CLI::ExistingFile);
  c.run->add_option("-o,--output", c.out, "Output folder")->capture_default_str();
  c.run->add_flag("--overwrite", c.overwrite, "Replace existing result files");
  c.run->add_flag("--allow-large", c.allow_large,
                  "Allow a recording over 2 GiB (refused by default, before the run)");
  c.run->add_flag("--dump-config", c.dump_config,
                  "Check the configs and print them fully resolved (defaults filled in); "
                  "run nothing, write nothing");
  c.list = app.add_subcommand("list", "The shipped configs and sweeps with their descriptions");
  c.reproduce = app.add_subcommand("reproduce", "Run the paper's experiments and write report.md");
  c.reproduce->add_option("-o,--output", c.reproduce_out, "Output folder")->capture_default_str();
  c.reproduce->add_option("--configs", c.configs_dir,
                          "Folder of the paper's configs (default: the shipped ones)");
  c.reproduce->add_flag("--no-plots", c.skip_plots, "Do not call the plotting script");
  c.reproduce->add_flag("--overwrite", c.overwrite, "Replace existing results");
}

void AddSingularity(CLI::App& app, Commands& c) {
  SingularityCommand& sing = c.sing;
  c.singularity = app.add_subcommand(
      "singularity",
      "Dynamic-singularity maps (Fig. 8) for every choice of controlled coordinates");
  c.singularity->add_option("CONFIG", sing.config, "Experiment config (default: the paper's arm)")
      ->check(CLI::ExistingFile);
  c.singularity->add_option("-o,--output", sing.output, "Output .h5 file")->required();
  c.singularity->add_option("--grid", sing.grid, "Points per joint axis")->capture_default_str();
  c.singularity->add_flag("--overwrite", sing.overwrite, "Replace an existing file");
  c.singularity->add_flag("--no-plot", c.no_plot, "Do not call the plotting script");
}

void AddFit(CLI::App& app, Commands& c) {
  FitCommand& fit = c.fit_command;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit", "Identify dynamic parameters from logs (equation or output error, Ceres)");
  c.fit = fit_cmd;
  fit_cmd->add_option("LOG", fit.logs, "HDF5 logs (passivearm/1)")
      ->required()
      ->check(CLI::ExistingFile);
  fit_cmd
      ->add_option("--model", fit.model,
                   "Experiment config or model YAML: geometry and fixed values")
      ->required()
      ->check(CLI::ExistingFile);
  fit_cmd
      ->add_option("--params", fit.params,
                   "base (identifiable combinations of the standard set) or rod-set names "
                   "(m1,m2,D1,JM,mt,...)")
      ->capture_default_str();
  fit_cmd->add_option("--fix", fit.fix, "NAME=VALUE: hold a parameter at a value");
  fit_cmd
      ->add_option("--torque", fit.torque,
                   "auto (measured where the log has /measured/tau), commanded or measured")
      ->capture_default_str();
  fit_cmd
      ->add_option("--rows", fit.rows, "parallel (filter regressor and torque alike) or prefilter")
      ->capture_default_str();
  fit_cmd
      ->add_option(
          "--position-cutoff", fit.position_cutoff,
          "Hz, smoothing of the positions before differentiation (-1: 4 x cutoff, 0: none)")
      ->capture_default_str();
  fit_cmd
      ->add_option(
          "--reversal-guard", fit.reversal_guard,
          "Samples around velocity reversals left out on Coulomb joints (0: none, -1: auto)")
      ->capture_default_str();
  fit_cmd->add_option("--prior", fit.prior, "NAME=MEAN+-STD: a Gaussian prior");
  fit_cmd->add_option("-o,--output", fit.output, "Output path without extension (.h5 and .yaml)")
      ->capture_default_str();
  fit_cmd->add_option("--cutoff", fit.cutoff, "Hz, zero-phase low-pass before differentiation")
      ->capture_default_str();
  fit_cmd
      ->add_option("--method", fit.method, "equation, or output (multiple shooting, from equation)")
      ->capture_default_str();
  fit_cmd
      ->add_option("--max-gap", fit.max_gap,
                   "An interval longer than this many median intervals splits a log")
      ->capture_default_str();
  fit_cmd->add_flag("--allow-large", fit.allow_large,
                    "Fit logs whose regression would take more than 4 GiB");
  fit_cmd->add_flag("--torque-offset", fit.torque_offset,
                    "Also fit a constant torque offset per active joint (tau0_1, ...)");
  fit_cmd
      ->add_option("--weighting", fit.weighting,
                   "Row weights: residual (by each row kind's residual level), none, or cv "
                   "(chosen by leaving each recording out)")
      ->capture_default_str();
  fit_cmd->add_flag("--estimate-coulomb-smoothing", fit.estimate_coulomb_smoothing,
                    "Also fit the Coulomb smoothing velocity v_s (into the model file)");
  fit_cmd->add_flag("--estimate-delay", fit.estimate_delay,
                    "Also estimate the delay between logged torque and position");
  fit_cmd->add_option("--encoder-offset", fit.encoder_offset,
                      "Joints whose constant encoder offset is estimated, e.g. q1,q2");
  fit_cmd
      ->add_option("--gear-ratio", fit.gear_ratio,
                   "Gear ratio per joint: also report the motor-side rotor inertia J_M / N^2")
      ->delimiter(',');
  fit_cmd
      ->add_option("--validate", fit.validate,
                   "Held-back logs: report torque-prediction RMS on them")
      ->check(CLI::ExistingFile);
  fit_cmd
      ->add_option("--holdout", fit.holdout,
                   "Hold back this final share (0..1) of every fitted log for validation")
      ->capture_default_str();
  fit_cmd->add_flag("--overwrite", fit.overwrite, "Replace existing outputs");
  fit_cmd->add_flag(
      "--physical", fit.physical,
      "Standard set: refit a physically inconsistent estimate with I >= (mx^2+my^2)/m");
  fit_cmd->add_flag("--plot", fit.plot,
                    "Also draw OUTPUT.png: held-out torque, residuals, estimates with 2 sigma");
}

void AddImportAndExport(CLI::App& app, Commands& c) {
  ImportCommand& import = c.import_command;
  CLI::App* import_cmd = app.add_subcommand(
      "import", "Convert CSV recordings into a passivearm/1 log with a column map");
  c.import = import_cmd;
  import_cmd->add_option("CSV", import.files, "CSV files, read in order as one recording")
      ->required()
      ->check(CLI::ExistingFile);
  import_cmd->add_option("--map", import.map, "Map YAML: columns, units, signs, joints")
      ->required()
      ->check(CLI::ExistingFile);
  import_cmd->add_option("-o,--output", import.output, "Output .h5 (default: first CSV's name)");
  import_cmd->add_flag("--overwrite", import.overwrite, "Replace an existing file");

  ExportCommand& export_ = c.export_command;
  CLI::App* export_cmd =
      app.add_subcommand("export", "Write a log as CSV the way a map describes (import's inverse)");
  c.export_ = export_cmd;
  export_cmd->add_option("LOG", export_.log, "HDF5 log")->required()->check(CLI::ExistingFile);
  export_cmd->add_option("--map", export_.map, "Map YAML")->required()->check(CLI::ExistingFile);
  export_cmd->add_option("-o,--output", export_.output, "Output .csv")->required();
  export_cmd->add_option("--digits", export_.digits, "Significant digits per value")
      ->capture_default_str();
  export_cmd->add_flag("--overwrite", export_.overwrite, "Replace an existing file");
}

void AddSweepAndTable(CLI::App& app, Commands& c) {
  SweepCommand& sweep = c.sweep_command;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Parameter sweeps and Monte Carlo runs in parallel (also under mpirun)");
  c.sweep = sweep_cmd;
  sweep_cmd->add_option("SWEEP", sweep.file, "Sweep YAML (base config + axes)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep_cmd->add_option("-j,--jobs", sweep.jobs, "Worker threads (0: all cores)")
      ->capture_default_str();
  sweep_cmd->add_option("-o,--output", sweep.output, "Output folder (default: out/<sweep name>)");
  sweep_cmd->add_flag("--allow-large", sweep.allow_large,
                      "Allow runs whose recording is over 2 GiB (refused by default)");

  TableCommand& table = c.table_command;
  CLI::App* table_cmd =
      app.add_subcommand("table", "Robustness comparison table from sweep summaries");
  c.table = table_cmd;
  table_cmd->add_option("RESULTS", table.inputs, "summary.csv files or sweep folders")->required();
  table_cmd->add_option("--by", table.by, "Row axes, comma-separated (default: the first axis)");
  table_cmd->add_option("--metrics", table.metrics,
                        "Metric columns or prefixes, comma-separated (default: steady-state, rms, "
                        "max torque, drift)");
  table_cmd->add_option("--format", table.format, "md or csv")->capture_default_str();
  table_cmd->add_option("--units", table.units, "si, or mm for the x and y errors and drift")
      ->capture_default_str();
  table_cmd->add_option("-o,--output", table.output, "Write to a file instead of stdout");
  table_cmd->add_flag("--overwrite", table.overwrite, "Replace an existing output file");
}

void AddBudget(CLI::App& app, Commands& c) {
  BudgetCommand& b = c.budget_command;
  c.budget = app.add_subcommand(
      "budget", "Which error source sets the steady-state error: each alone, all, all but one");
  c.budget->add_option("CONFIG", b.config, "An experiment config with error sources")
      ->required()
      ->check(CLI::ExistingFile);
  c.budget
      ->add_option("--sources", b.sources,
                   "Sources to study, comma-separated (default: every one the config has)")
      ->capture_default_str();
  c.budget->add_option("--seeds", b.options.seeds, "Runs per variant and load")
      ->capture_default_str();
  c.budget->add_option("--load", b.options.load, "kg at the plant's tip for the second column")
      ->capture_default_str();
  c.budget->add_option("-j,--jobs", b.options.jobs, "Worker threads (0: all cores)")
      ->capture_default_str();
  c.budget->add_option("-o,--output", b.output, "Folder (default: out/budget_<name>)");
  c.budget->add_flag("--overwrite", b.overwrite, "Replace existing budget files");
  c.budget->add_flag("!--no-plot", b.plot, "Skip budget.png");
}

void AddPlotAndAnimate(CLI::App& app, Commands& c) {
  PlotCommand& plot = c.plot_command;
  c.plot = app.add_subcommand(
      "plot", "Figures chosen from what each file holds: runs, logs, fits, maps, sweeps, tables");
  c.plot
      ->add_option("INPUT", plot.inputs,
                   "Results or logs (.h5), fits, singularity maps, sweep folders or summary.csv, "
                   "table CSVs")
      ->required()
      ->check(CLI::ExistingPath);
  c.plot->add_option("-o,--output", plot.output, "Folder for <name>.png (and .png.json)")
      ->capture_default_str();

  AnimateCommand& animate = c.animate_command;
  c.animate = app.add_subcommand("animate", "The arm of a result moving, as a GIF or an MP4");
  c.animate->add_option("RESULT", animate.input, "A simulated result (.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  c.animate->add_option("-o,--output", animate.output, "FILE.gif (Pillow) or FILE.mp4 (ffmpeg)")
      ->required();
  c.animate->add_option("--speed", animate.speed, "Times real time")->capture_default_str();
  c.animate->add_option("--fps", animate.fps, "Frames per second of video")->capture_default_str();
  c.animate->add_flag("--overwrite", animate.overwrite, "Replace an existing file");
}

// The parsed subcommand, run; its exit status.
int Dispatch(Commands& c, bool mpi) {
  if (*c.run && c.dump_config) return DumpConfigs(c.configs, c.allow_large);
  if (*c.run) return Run(c.configs, c.out, c.overwrite, c.allow_large);
  if (*c.list) return List();
  if (*c.fit) return RunFitCommand(c.fit_command, std::cout, std::cerr);
  if (*c.import) return RunImportCommand(c.import_command, std::cout);
  if (*c.table) return RunTableCommand(c.table_command, std::cout);
  if (*c.sweep) {
    c.sweep_command.mpi = mpi;
    c.sweep_command.progress = SweepProgressBar(c.sweep_command.file);
    return RunSweepCommand(c.sweep_command, std::cout);
  }
  if (*c.export_) return RunExportCommand(c.export_command, std::cout);
  if (*c.plot) return RunPlotCommand(c.plot_command, std::cout, std::cerr);
  if (*c.budget) return RunBudgetCommand(c.budget_command, std::cout, std::cerr);
  if (*c.animate) return RunAnimateCommand(c.animate_command, std::cout, std::cerr);
  if (*c.singularity) {
    c.sing.plot = !c.no_plot;
    return RunSingularityCommand(c.sing, std::cout, std::cerr);
  }
  if (*c.reproduce) {
    ReproduceOptions o;
    o.output_dir = c.reproduce_out;
    o.configs_dir = c.configs_dir;
    o.plots = !c.skip_plots;
    o.overwrite = c.overwrite;
    return Reproduce(o, std::cout, std::cerr);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun (2+ ranks) MPI is initialised for `sweep`; a plain start stays a plain process.
  const bool mpi = MpiInit(&argc, &argv);
  struct Finalize {
    ~Finalize() { MpiFinalize(); }
  } finalize;
  CLI::App app{"passivearm: manipulators with passive joints (Arai & Tachi 1991 and beyond)"};
  app.set_version_flag("--version", Version());
  app.require_subcommand(1);
  Commands commands;
  AddRunAndReproduce(app, commands);
  AddSingularity(app, commands);
  AddFit(app, commands);
  AddImportAndExport(app, commands);
  AddSweepAndTable(app, commands);
  AddPlotAndAnimate(app, commands);
  AddBudget(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return Dispatch(commands, mpi);
  } catch (const passivearm::InvalidInput& e) {
    std::fprintf(stderr, "passivearm: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "passivearm: failed: %s\n", e.what());
    return 1;
  }
}
