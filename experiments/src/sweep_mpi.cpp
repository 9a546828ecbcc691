// Sweeps across MPI ranks (when built with MPI): rank 0 dispatches and writes the summary.
#include <unistd.h>

#include "passivearm/experiments/sweep.hpp"

#ifdef PASSIVEARM_WITH_MPI
#include <mpi.h>
#endif

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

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

bool MpiAvailable() {
#ifdef PASSIVEARM_WITH_MPI
  return true;
#else
  return false;
#endif
}

namespace {

#ifdef PASSIVEARM_WITH_MPI
constexpr int kTagResult = 1, kTagWork = 2, kTagStop = 3;

std::string Flat(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = (c == '\n') ? ' ' : c;
  return out;
}

std::string EncodeRow(long slot, const SweepRowResult& r) {
  std::ostringstream os;
  char wall[40];
  std::snprintf(wall, sizeof(wall), "%.17g", r.wall_seconds);
  os << slot << "\n"
     << (r.skipped ? 1 : 0) << "\n"
     << wall << "\n"
     << Flat(r.status) << "\n"
     << Flat(r.message) << "\n"
     << EncodeMetrics(r.metrics);
  return os.str();
}

long DecodeRow(const std::string& text, SweepRowResult& r) {
  std::istringstream is(text);
  std::string line, rest;
  std::getline(is, line);
  const long slot = std::strtol(line.c_str(), nullptr, 10);
  if (slot < 0) return slot;
  std::getline(is, line);
  r.skipped = line == "1";
  std::getline(is, line);
  r.wall_seconds = std::strtod(line.c_str(), nullptr);
  std::getline(is, r.status);
  std::getline(is, r.message);
  std::ostringstream ms;
  ms << is.rdbuf();
  r.metrics = DecodeMetrics(ms.str());
  return slot;
}

void SendText(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}
#endif

}  // namespace

namespace sweep_internal {

int LauncherRanks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = std::getenv("PMI_SIZE");
  return size ? std::max(1, std::atoi(size)) : 1;
}

}  // namespace sweep_internal

bool MpiInit(int* argc, char*** argv) {
#ifdef PASSIVEARM_WITH_MPI
  // Only under a launcher; a plain start stays a plain process.
  if (LauncherRanks() < 2) return false;
  MPI_Init(argc, argv);
  return true;
#else
  (void)argc;
  (void)argv;
  return false;
#endif
}

void MpiFinalize() {
#ifdef PASSIVEARM_WITH_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Finalize();
#endif
}

SweepSummary RunSweepMpi(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                         const SweepOptions& options) {
#ifdef PASSIVEARM_WITH_MPI
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2) return RunSweep(spec, runs, options);
  fs::create_directories(options.output_dir);
  if (rank != 0) {
    // A worker: ask for work (first with an empty result), run it, write its file, report.
    std::string message = "-1\n";
    while (true) {
      SendText(message, 0, kTagResult);
      long index = -1;
      MPI_Status st;
      MPI_Recv(&index, 1, MPI_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      if (st.MPI_TAG == kTagStop) break;
      Finished f = Simulate(spec, runs[index], static_cast<size_t>(index), options.output_dir,
                            options.allow_large);
      WriteFinished(f);
      message = EncodeRow(index, f.row);
    }
    return {};
  }
  // Rank 0 hands out run indices in order and collects the rows.
  SweepSummary summary = EmptySummary(spec, runs.size());
  const auto start = Clock::now();
  long next = 0;
  size_t done = 0;
  int stopped = 0;
  while (stopped < size - 1) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::string text(static_cast<size_t>(count), '\0');
    MPI_Recv(text.data(), count, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    SweepRowResult row;
    const long slot = DecodeRow(text, row);
    if (slot >= 0) {
      row.run = runs[slot];
      summary.failures += row.status != "ok";
      summary.skipped += row.skipped;
      summary.rows[slot] = std::move(row);
      ++done;
      if (options.progress) options.progress(done, runs.size(), summary.failures);
    }
    if (next < static_cast<long>(runs.size())) {
      MPI_Send(&next, 1, MPI_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
      ++next;
    } else {
      long none = -1;
      MPI_Send(&none, 1, MPI_LONG, st.MPI_SOURCE, kTagStop, MPI_COMM_WORLD);
      ++stopped;
    }
  }
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  WriteSweepSummary(options.output_dir, summary);
  return summary;
#else
  (void)spec;
  (void)runs;
  (void)options;
  throw InvalidInput("mpi", "expected a build with MPI (PASSIVEARM_WITH_MPI), got one without");
#endif
}

}  // namespace passivearm::experiments
