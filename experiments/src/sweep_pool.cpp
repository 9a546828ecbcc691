// Running a sweep on worker threads with one HDF5 writer; resume by config hash.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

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
#include "worker_threads.hpp"

namespace passivearm::experiments {
namespace sweep_internal {

namespace fs = std::filesystem;

std::string EncodeMetrics(const std::map<std::string, double>& m) {
  std::string out;
  char buf[64];
  for (const auto& [k, v] : m) {
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    out += k + "=" + buf + "\n";
  }
  return out;
}

std::map<std::string, double> DecodeMetrics(const std::string& text) {
  std::map<std::string, double> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos)
      out[line.substr(0, eq)] = std::strtod(line.c_str() + eq + 1, nullptr);
  }
  return out;
}

// Builds and runs one run; never throws (a failure is the row's status).
Finished Simulate(const SweepSpec& spec, const SweepRun& run, size_t slot, const std::string& dir,
                  bool allow_large) {
  Finished f;
  f.slot = slot;
  f.row.run = run;
  f.path = (fs::path(dir) / (run.name + ".h5")).string();
  const auto start = Clock::now();
  try {
    const LoadedConfig lc = LoadExperimentText(run.config, spec.file + " (run " + run.name + ")",
                                               spec.base_dir, YamlOrigin::kEmitted);
    f.config = EmitExperiment(lc.config);
    f.hash = Sha256Hex(f.config);
    if (fs::exists(f.path) && ReadRootAttribute(f.path, "config_hash") == f.hash) {
      std::map<std::string, double> metrics =
          DecodeMetrics(ReadRootAttribute(f.path, "sweep_metrics"));
      // A file from an older passivearm whose row lacks a metric this one writes is rerun.
      if (HasEveryMetric(metrics)) {
        f.row.skipped = true;
        f.row.status = ReadRootAttribute(f.path, "status");
        f.row.message = ReadRootAttribute(f.path, "message");
        f.row.metrics = std::move(metrics);
        return f;
      }
    }
    Experiment e(lc.config, lc.source);
    CheckRunSize(lc.config, e, lc.source, allow_large);
    f.loop = e.Run(f.rec);
    const LoopResult& lr = f.loop;
    f.metrics = MetricsOf(e, f.rec);
    f.adaptation = e.adaptation();
    f.row.status = ToString(lr.status);
    f.row.message = lr.message;
    f.row.metrics = MetricColumns(f.metrics);
    f.cfg = lc.config;
    f.write = true;
  } catch (const std::exception& e) {
    f.row.status = dynamic_cast<const InvalidInput*>(&e) ? "invalid config" : "error";
    f.row.message = e.what();
  }
  f.row.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return f;
}

// Writes a finished run's file (the one thread that calls HDF5); errors become the row's.
void WriteFinished(Finished& f) {
  if (!f.write) return;
  try {
    ResultAttributes attr = ResultAttributesOf(f.cfg, f.config, f.loop);
    attr.adaptation = f.adaptation;
    attr.extra["config_hash"] = f.hash;
    attr.extra["sweep_metrics"] = EncodeMetrics(f.row.metrics);
    WriteResult(f.path, f.rec, f.metrics, attr, /*overwrite=*/true);
  } catch (const std::exception& e) {
    f.row.status = "error";
    f.row.message = std::string("writing the result failed: ") + e.what();
  }
  f.rec = Recording{};
}

SweepSummary EmptySummary(const SweepSpec& spec, size_t runs) {
  SweepSummary summary;
  for (const SweepAxis& a : spec.axes) {
    summary.axis_names.push_back(a.name);
    summary.axis_random.push_back(a.random);
  }
  summary.rows.resize(runs);
  return summary;
}

}  // namespace sweep_internal

using namespace sweep_internal;
namespace fs = std::filesystem;

bool sweep_internal::HasEveryMetric(const std::map<std::string, double>& metrics) {
  for (const char* prefix :
       {"steady_state_error_measured[", "steady_state_error_true[", "rms_tracking_error[",
        "settling_time[", "overshoot[", "max_abs_torque[", "max_abs_torque_applied["}) {
    const auto it = metrics.lower_bound(prefix);
    if (it == metrics.end() || it->first.rfind(prefix, 0) != 0) return false;
  }
  return true;
}

std::map<std::string, double> MetricColumns(const Metrics& m) {
  std::map<std::string, double> out;
  for (size_t k = 0; k < m.controlled.size(); ++k) {
    const std::string c = "[" + m.controlled[k] + "]";
    out["steady_state_error_measured" + c] = m.steady_state_error_measured[k];
    out["steady_state_error_true" + c] = m.steady_state_error_true[k];
    out["rms_tracking_error" + c] = m.rms_tracking_error[k];
    out["settling_time" + c] = m.settling_time[k];
    out["overshoot" + c] = m.overshoot[k];
  }
  for (size_t k = 0; k < m.joints.size(); ++k) {
    out["max_abs_torque[" + m.joints[k] + "]"] = m.max_abs_torque[k];
    out["max_abs_torque_applied[" + m.joints[k] + "]"] = m.max_abs_torque_applied[k];
  }
  for (size_t k = 0; k < m.compensating.size(); ++k)
    out["drift_velocity[" + m.compensating[k] + "]"] = m.drift_velocity[k];
  if (!std::isnan(m.adaptation_final_error)) {
    out["adaptation_time_to_5_percent"] = m.adaptation_time_to_5_percent;
    out["adaptation_final_error"] = m.adaptation_final_error;
  }
  return out;
}
void SweepOptions::Validate() const {
  Require(jobs >= 0 && jobs <= 1024, "-j", "a worker count in 0..1024 (0: all cores)", jobs);
}

SweepSummary RunSweep(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                      const SweepOptions& options) {
  options.Validate();
  RequireWritableFolderFor((fs::path(options.output_dir) / "summary.csv").string());
  const int jobs = WorkerThreads(options.jobs, runs.size());
  SweepSummary summary = EmptySummary(spec, runs.size());
  const auto start = Clock::now();
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::condition_variable ready, space;
  std::deque<Finished> queue;
  const size_t max_pending = 2 * static_cast<size_t>(jobs);
  int active = jobs;
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w) {
    workers.emplace_back([&] {
      for (size_t i = next++; i < runs.size(); i = next++) {
        Finished f = Simulate(spec, runs[i], i, options.output_dir, options.allow_large);
        std::unique_lock<std::mutex> lock(mutex);
        space.wait(lock, [&] { return queue.size() < max_pending; });
        queue.push_back(std::move(f));
        ready.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --active;
      ready.notify_one();
    });
  }
  // This thread writes every file: the serial HDF5 library is not thread-safe.
  size_t done = 0;
  while (true) {
    std::unique_lock<std::mutex> lock(mutex);
    ready.wait(lock, [&] { return !queue.empty() || active == 0; });
    if (queue.empty() && active == 0) break;
    Finished f = std::move(queue.front());
    queue.pop_front();
    space.notify_one();
    lock.unlock();
    WriteFinished(f);
    summary.failures += f.row.status != "ok";
    summary.skipped += f.row.skipped;
    summary.rows[f.slot] = std::move(f.row);
    ++done;
    if (options.progress) options.progress(done, runs.size(), summary.failures);
  }
  for (std::thread& t : workers) t.join();
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  WriteSweepSummary(options.output_dir, summary);
  return summary;
}

}  // namespace passivearm::experiments
