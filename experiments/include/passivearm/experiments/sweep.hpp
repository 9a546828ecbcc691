// Parameter sweeps and Monte Carlo studies (docs/sweeps.md): a base experiment plus axes that
// vary any config key, expanded into runs, run on worker threads (or MPI ranks) with one HDF5
// file per run and a summary table.
//
// Axes. A grid axis lists values of one key (`key` + `values`, optional `labels`) or named
// variants that set several keys at once (`name` + `options: [{label, set: {key: value}}]`);
// grid axes are crossed. A random axis draws its key's value from `uniform: [lo, hi]`,
// `normal: [mean, std]` or `choice: [...]`; every grid point runs `samples` times with fresh
// draws and the run's `seed` set to base seed + sample index (Monte Carlo over the noise too).
// Draws come from passivearm's own generator seeded with (sweep seed, run index): the same sweep
// gives the same runs on any machine, in any order, with any number of workers.
//
// Keys are dotted paths into the base config (`plant.tip_mass`, `plant.scale.mass2`,
// `sensors.encoder_counts[1]`, `controller.adaptation`); a null value removes the key. Each
// run's config is validated like any experiment: a bad value fails that run (recorded with its
// reason), not the sweep.
//
// Resume. A run is skipped when DIR/<run>.h5 exists, is complete (written atomically, so its
// presence means complete) and its `config_hash` attribute (SHA-256 of the fully resolved
// config) matches; a file with another hash is stale and is run again.
#pragma once

#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "passivearm/experiments/metrics.hpp"

namespace passivearm::experiments {

struct SweepAxis {
  std::string name;  // label of the axis (the key for a single-key axis)
  // Grid: one entry per option; each option sets keys to values, as YAML text (null removes).
  std::vector<std::string> labels;
  std::vector<std::vector<std::pair<std::string, std::string>>> options;
  // Random: key and distribution.
  bool random = false;
  std::string key, distribution;     // uniform | normal | choice
  double a = 0.0, b = 0.0;           // uniform [a, b]; normal (mean a, std b)
  std::vector<std::string> choices;  // YAML text of each choice
};

// A reported value of the paper for the runs whose labels match `where`.
struct PaperValue {
  std::map<std::string, std::string> where;  // axis name -> label
  std::string metric;  // summary metric column, e.g. steady_state_error_measured[y]
  double value = 0.0;
};

struct SweepSpec {
  std::string name;      // run files are <name>_<index>.h5
  std::string file;      // the sweep file (for messages)
  std::string base_dir;  // for relative paths in the base config
  std::string base;      // the base experiment config, as YAML text
  std::vector<SweepAxis> axes;
  int samples = 1;         // runs per grid point (Monte Carlo)
  std::uint64_t seed = 1;  // of the random draws
  std::vector<PaperValue> paper;
};

// Reads a sweep file (strict, FILE:LINE: key errors; the base config is resolved relative to it).
SweepSpec LoadSweepFile(const std::string& path);

struct SweepRun {
  int index = 0;
  std::string name;
  std::vector<std::string> labels;  // per axis: the option's label or the drawn value
  std::vector<double> values;       // per axis: the numeric value (NaN if not a number)
  int sample = 0;
  // The run's config as YAML text (before validation), as ExpandSweep's emitter wrote it: read
  // as one document (a second one after it is not looked for).
  std::string config;
  std::map<std::string, double> paper;  // metric -> the paper's value, where one applies
};

// Grid × samples runs, in a fixed order (grid axes vary slowest-first, then samples).
std::vector<SweepRun> ExpandSweep(const SweepSpec& spec);

// More runs than this are refused before expansion unless allowed (SweepOptions::allow_large):
// each run's config text is held in memory.
constexpr size_t kMaxSweepRuns = 100000;
// The number of runs (grid points × samples), saturating at SIZE_MAX.
size_t SweepRunCount(const SweepSpec& spec);
// Throws InvalidInput at `samples` for more than kMaxSweepRuns runs unless `allow_large`.
void CheckSweepSize(const SweepSpec& spec, bool allow_large);
// Builds every run's experiment (config, models, laws, recording size and estimated time)
// before any runs, so that a bad value on an axis is refused with exit 2 and nothing written;
// throws InvalidInput naming the run, or at `samples` when the runs' estimated times add up
// to more than kMaxSweepSeconds (one worker's time; `-j` divides it), unless allowed. Checks on
// `jobs` threads (0: all cores, as SweepOptions::jobs); the error is the first failing
// run's, in run order, however many threads.
inline constexpr double kMaxSweepSeconds = 86400.0;
void CheckSweepRuns(const SweepSpec& spec, const std::vector<SweepRun>& runs, bool allow_large,
                    int jobs = 1);

// The summary's metric columns of a run: "steady_state_error_measured[y]",
// "steady_state_error_true[y]", "rms_tracking_error[y]", "settling_time[y]",
// "max_abs_torque[q1]", "drift_velocity[x]", "adaptation_time_to_5_percent", ...
std::map<std::string, double> MetricColumns(const Metrics& metrics);

struct SweepRowResult {
  SweepRun run;
  std::string status = "not run", message;
  std::map<std::string, double> metrics;  // MetricColumns
  bool skipped = false;                   // resumed: the file was complete and current
  double wall_seconds = 0.0;
};

struct SweepOptions {
  int jobs = 0;              // worker threads (0: all cores)
  bool allow_large = false;  // no limit on a run's recording (RunOptions::allow_large)
  std::string output_dir = "out/sweep";
  // Called after each finished run with (done, total, failures) on the writing thread (rank 0
  // under MPI); empty: nothing.
  std::function<void(size_t, size_t, int)> progress;
  void Validate() const;
};

struct SweepSummary {
  std::vector<SweepRowResult> rows;  // in run order
  std::vector<std::string> axis_names;
  std::vector<bool> axis_random;  // per axis: drawn (aggregated in tables) rather than a grid
  int failures = 0, skipped = 0;
  double wall_seconds = 0.0;
};

// Runs (or resumes) the runs in `output_dir` and writes summary.csv and summary.h5 there.
SweepSummary RunSweep(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                      const SweepOptions& options);

// The same under MPI (requires a build with PASSIVEARM_WITH_MPI and MPI initialised): rank 0
// hands out run indices and writes the summary; every rank runs simulations and writes its runs'
// files. Returns the summary on rank 0 (empty elsewhere).
SweepSummary RunSweepMpi(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                         const SweepOptions& options);
bool MpiAvailable();  // built with MPI
// Initialises MPI when the process was started by mpirun with at least 2 ranks (returns true);
// otherwise does nothing. MpiFinalize() is safe either way.
bool MpiInit(int* argc, char*** argv);
void MpiFinalize();

// The summary files of a sweep (also used by `passivearm table`).
void WriteSweepSummary(const std::string& dir, const SweepSummary& summary);

// `passivearm sweep`. Returns the exit status: 0, 1 if any run failed; bad input throws.
struct SweepCommand {
  std::string file;
  int jobs = 0;
  std::string output;  // default out/<sweep name>
  bool mpi = false;    // set by main when started under mpirun with more than one rank
  bool allow_large = false;
  std::function<void(size_t, size_t, int)> progress;  // SweepOptions::progress
};
int RunSweepCommand(const SweepCommand& command, std::ostream& out);

}  // namespace passivearm::experiments
