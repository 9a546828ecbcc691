// `passivearm sweep`: load, expand, run (threads or MPI), report.
#include "passivearm/experiments/sweep.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "io/h5_writer.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/model/random.hpp"
#include "sha256.hpp"
#include "sweep_internal.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
using namespace sweep_internal;
namespace fs = std::filesystem;

int RunSweepCommand(const SweepCommand& cmd, std::ostream& report) {
  if (!cmd.mpi && LauncherRanks() >= 2) {
    // Every rank would run the whole sweep into the same folder.
    throw InvalidInput("mpirun",
                       "expected a passivearm built with MPI (PASSIVEARM_WITH_MPI) under "
                       "mpirun, got one without: run it without mpirun (-j N for threads)");
  }
  const SweepSpec spec = LoadSweepFile(cmd.file);
  CheckSweepSize(spec, cmd.allow_large);
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  SweepOptions o;
  o.jobs = cmd.jobs;
  o.output_dir = cmd.output.empty() ? "out/" + spec.name : cmd.output;
  o.progress = cmd.progress;
  o.allow_large = cmd.allow_large;
  o.Validate();
  CheckSweepRuns(spec, runs, cmd.allow_large, o.jobs);
  const SweepSummary s = cmd.mpi ? RunSweepMpi(spec, runs, o) : RunSweep(spec, runs, o);
  if (s.rows.empty() && cmd.mpi) return 0;  // a worker rank
  report << Format("sweep %s: %zu runs (%d resumed), %d failed, %.2f s -> %s/summary.csv\n",
                   spec.name.c_str(), s.rows.size(), s.skipped, s.failures, s.wall_seconds,
                   o.output_dir.c_str());
  for (const SweepRowResult& r : s.rows) {
    if (r.status != "ok")
      report << Format("  %s: %s %s\n", r.run.name.c_str(), r.status.c_str(), r.message.c_str());
  }
  return s.failures ? 1 : 0;
}

}  // namespace passivearm::experiments
