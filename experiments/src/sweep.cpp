#include "passivearm/experiments/sweep.hpp"

#include <unistd.h>

#ifdef PASSIVEARM_WITH_MPI
#include <mpi.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "io/h5_writer.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/io/yaml_archive.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/model/random.hpp"
#include "sha256.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Dotted path with optional [i] indices: "sensors.encoder_counts[1]".
struct PathStep {
  std::string key;
  int index = -1;
};

std::vector<PathStep> ParsePath(const std::string& path, const SourceMap& source,
                                const std::string& where) {
  std::vector<PathStep> out;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    PathStep s;
    const auto br = part.find('[');
    s.key = part.substr(0, br);
    if (br != std::string::npos) {
      const auto close = part.find(']', br);
      const std::string digits = part.substr(br + 1, close - br - 1);
      char* end = nullptr;
      const long v = std::strtol(digits.c_str(), &end, 10);
      if (close == std::string::npos || digits.empty() || *end || v < 0)
        source.Fail(where, "expected a key path like a.b[1], got '" + path + "'");
      s.index = static_cast<int>(v);
    }
    if (s.key.empty()) source.Fail(where, "expected a key path like a.b[1], got '" + path + "'");
    out.push_back(s);
  }
  if (out.empty()) source.Fail(where, "expected a key path, got ''");
  return out;
}

// Sets (or, for a null value, removes) `path` in `root`, creating maps on the way.
void SetPath(YAML::Node root, const std::string& path, const YAML::Node& value) {
  SourceMap none;
  const std::vector<PathStep> steps = ParsePath(path, none, "key");
  YAML::Node cur = root;
  for (size_t i = 0; i < steps.size(); ++i) {
    const PathStep& s = steps[i];
    const bool last = i + 1 == steps.size();
    if (last && s.index < 0) {
      if (value.IsNull()) {
        cur.remove(s.key);
      } else {
        cur[s.key] = YAML::Clone(value);
      }
      return;
    }
    if (!cur[s.key] || (s.index < 0 && !cur[s.key].IsMap())) {
      cur[s.key] = YAML::Node(s.index < 0 ? YAML::NodeType::Map : YAML::NodeType::Sequence);
    }
    YAML::Node next = cur[s.key];
    if (s.index >= 0) {
      if (!next.IsSequence())
        throw InvalidInput(path, "expected a list at '" + s.key + "', got another value");
      while (static_cast<int>(next.size()) <= s.index) next.push_back(YAML::Node());
      if (last) {
        next[s.index] = YAML::Clone(value);
        return;
      }
      YAML::Node elem = next[s.index];
      if (!elem.IsMap()) next[s.index] = YAML::Node(YAML::NodeType::Map);
      cur.reset(next[s.index]);
    } else {
      cur.reset(next);
    }
  }
}

// A value as YAML text and back: the spec keeps YAML out of its public header.
std::string ToText(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << n;
  return e.c_str();
}

YAML::Node FromText(const std::string& text) { return YAML::Load(text); }

std::string Scalar(const YAML::Node& n) {
  if (n.IsNull()) return "none";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

double NumberOf(const YAML::Node& n) {
  if (!n.IsScalar()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(n.Scalar().c_str(), &end);
  return (*end == '\0' && !n.Scalar().empty()) ? v : NAN;
}

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string Number(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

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

// A run simulated, waiting to be written.
struct Finished {
  size_t slot = 0;
  SweepRowResult row;
  std::string path, hash, config;
  Recording rec;
  Metrics metrics;
  ExperimentConfig cfg;
  LoopResult loop;
  bool write = false;
};

// Builds and runs one run; never throws (a failure is the row's status).
Finished Simulate(const SweepSpec& spec, const SweepRun& run, size_t slot, const std::string& dir) {
  Finished f;
  f.slot = slot;
  f.row.run = run;
  f.path = (fs::path(dir) / (run.name + ".h5")).string();
  const auto start = Clock::now();
  try {
    const LoadedConfig lc =
        LoadExperimentText(run.config, spec.file + " (run " + run.name + ")", spec.base_dir);
    f.config = EmitExperiment(lc.config);
    f.hash = Sha256Hex(f.config);
    if (fs::exists(f.path) && ReadRootAttribute(f.path, "config_hash") == f.hash) {
      f.row.skipped = true;
      f.row.status = ReadRootAttribute(f.path, "status");
      f.row.message = ReadRootAttribute(f.path, "message");
      f.row.metrics = DecodeMetrics(ReadRootAttribute(f.path, "sweep_metrics"));
      return f;
    }
    Experiment e(lc.config, lc.source);
    f.loop = e.Run(f.rec);
    const LoopResult& lr = f.loop;
    f.metrics = ComputeMetrics(f.rec, e.controlled(), e.compensating(),
                               lc.config.metrics.final_window, lc.config.metrics.settling_band);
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
    ResultAttributes attr = ResultAttributesOf(f.cfg, f.loop);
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

}  // namespace

std::map<std::string, double> MetricColumns(const Metrics& m) {
  std::map<std::string, double> out;
  for (size_t k = 0; k < m.controlled.size(); ++k) {
    const std::string c = "[" + m.controlled[k] + "]";
    out["steady_state_error_measured" + c] = m.steady_state_error_measured[k];
    out["steady_state_error_true" + c] = m.steady_state_error_true[k];
    out["rms_tracking_error" + c] = m.rms_tracking_error[k];
    out["settling_time" + c] = m.settling_time[k];
  }
  for (size_t k = 0; k < m.joints.size(); ++k)
    out["max_abs_torque[" + m.joints[k] + "]"] = m.max_abs_torque[k];
  for (size_t k = 0; k < m.compensating.size(); ++k)
    out["drift_velocity[" + m.compensating[k] + "]"] = m.drift_velocity[k];
  if (!std::isnan(m.adaptation_final_error)) {
    out["adaptation_time_to_5_percent"] = m.adaptation_time_to_5_percent;
    out["adaptation_final_error"] = m.adaptation_final_error;
  }
  return out;
}

SweepSpec LoadSweepFile(const std::string& path) {
  SweepSpec spec;
  spec.file = path;
  SourceMap source(path);
  const YAML::Node root = LoadYamlFile(path);
  YamlMap m(root, "", &source);
  spec.name = m.RequireString("name");
  for (char c : spec.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      m.Fail("name", "expected letters, digits, _ or - only, got '" + spec.name + "'");
  }
  const std::string base = m.RequireString("base");
  const fs::path base_path = fs::path(path).parent_path() / base;
  if (!fs::exists(base_path))
    m.Fail("base", "expected an experiment config, got no such file: " + base_path.string());
  spec.base = ToText(LoadYamlFile(base_path.string()));
  spec.base_dir = base_path.parent_path().string();
  LoadExperimentFile(base_path.string());  // the base itself must be valid
  spec.samples = m.GetInt("samples", 1);
  if (spec.samples < 1)
    m.Fail("samples", "expected at least 1, got " + std::to_string(spec.samples));
  spec.seed = m.GetUint64("seed", 1);
  for (YamlMap& a : m.GetMapList("axes")) {
    SweepAxis axis;
    const bool has_key = a.Has("key"), has_name = a.Has("name");
    if (has_key == has_name) a.Fail("key", "expected either key (one key) or name + options");
    if (has_key) {
      axis.key = a.RequireString("key");
      ParsePath(axis.key, source, a.PathOf("key"));
      axis.name = axis.key;
      int kinds = a.Has("values") + a.Has("uniform") + a.Has("normal") + a.Has("choice");
      if (kinds != 1) a.Fail("values", "expected exactly one of values, uniform, normal or choice");
      if (a.Has("values")) {
        const YAML::Node v = a.Node("values");
        if (!v.IsSequence() || v.size() == 0) a.Fail("values", "expected a non-empty list");
        std::vector<std::string> labels = a.GetStrings("labels", {});
        if (!labels.empty() && labels.size() != v.size())
          a.Fail("labels", "expected one label per value (" + std::to_string(v.size()) + ")");
        for (size_t i = 0; i < v.size(); ++i) {
          axis.labels.push_back(labels.empty() ? Scalar(v[i]) : labels[i]);
          axis.options.push_back({{axis.key, ToText(v[i])}});
        }
      } else {
        axis.random = true;
        if (a.Has("choice")) {
          axis.distribution = "choice";
          const YAML::Node v = a.Node("choice");
          if (!v.IsSequence() || v.size() == 0) a.Fail("choice", "expected a non-empty list");
          for (size_t i = 0; i < v.size(); ++i) axis.choices.push_back(ToText(v[i]));
        } else {
          axis.distribution = a.Has("uniform") ? "uniform" : "normal";
          const std::vector<double> p = a.GetDoubles(axis.distribution, {});
          if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1]) ||
              (axis.distribution == "uniform" ? !(p[1] >= p[0]) : !(p[1] >= 0)))
            a.Fail(axis.distribution, axis.distribution == "uniform"
                                          ? "expected [low, high] with low <= high"
                                          : "expected [mean, std] with std >= 0");
          axis.a = p[0];
          axis.b = p[1];
        }
      }
    } else {
      axis.name = a.RequireString("name");
      for (YamlMap& o : a.GetMapList("options")) {
        axis.labels.push_back(o.RequireString("label"));
        std::vector<std::pair<std::string, std::string>> sets;
        const YAML::Node set = o.Node("set");
        if (set.IsDefined() && !set.IsNull()) {
          if (!set.IsMap()) o.Fail("set", "expected a map of key: value");
          for (auto it = set.begin(); it != set.end(); ++it) {
            const std::string key = it->first.as<std::string>();
            ParsePath(key, source, o.PathOf("set") + "." + key);
            sets.push_back({key, ToText(it->second)});
          }
        }
        o.Finish();
        axis.options.push_back(sets);
      }
      if (axis.options.empty()) a.Fail("options", "expected at least one option");
    }
    a.Finish();
    for (const SweepAxis& other : spec.axes) {
      if (other.name == axis.name)
        a.Fail("name", "expected axis names to differ, got '" + axis.name + "' twice");
    }
    spec.axes.push_back(axis);
  }
  for (YamlMap& p : m.GetMapList("paper")) {
    PaperValue pv;
    YamlMap where = p.GetMap("where");
    for (const SweepAxis& axis : spec.axes) {
      if (where.Has(axis.name)) pv.where[axis.name] = where.GetString(axis.name, "");
    }
    where.Finish();
    pv.metric = p.RequireString("metric");
    pv.value = p.RequireDouble("value");
    p.Finish();
    spec.paper.push_back(pv);
  }
  m.Finish();
  return spec;
}

std::vector<SweepRun> ExpandSweep(const SweepSpec& spec) {
  std::vector<size_t> grid_axes;
  size_t points = 1;
  for (size_t a = 0; a < spec.axes.size(); ++a) {
    if (!spec.axes[a].random) {
      grid_axes.push_back(a);
      points *= spec.axes[a].options.size();
    }
  }
  const size_t total = points * spec.samples;
  const int width = static_cast<int>(std::to_string(std::max<size_t>(1, total - 1)).size());
  const YAML::Node base = FromText(spec.base);
  const std::uint64_t base_seed =
      base["seed"] ? base["seed"].as<std::uint64_t>() : std::uint64_t{1};
  std::vector<SweepRun> runs;
  for (size_t g = 0; g < points; ++g) {
    // Mixed-radix digits of g, the first grid axis slowest.
    std::vector<size_t> choice(spec.axes.size(), 0);
    size_t rest = g;
    for (size_t i = grid_axes.size(); i-- > 0;) {
      const size_t n = spec.axes[grid_axes[i]].options.size();
      choice[grid_axes[i]] = rest % n;
      rest /= n;
    }
    for (int s = 0; s < spec.samples; ++s) {
      SweepRun run;
      run.index = static_cast<int>(g * spec.samples + s);
      run.sample = s;
      char idx[32];
      std::snprintf(idx, sizeof(idx), "%0*d", width, run.index);
      run.name = spec.name + "_" + idx;
      YAML::Node cfg = YAML::Clone(base);
      Random rng(spec.seed ^ (0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(run.index) + 1)));
      for (size_t a = 0; a < spec.axes.size(); ++a) {
        const SweepAxis& axis = spec.axes[a];
        if (!axis.random) {
          for (const auto& [key, value] : axis.options[choice[a]])
            SetPath(cfg, key, FromText(value));
          run.labels.push_back(axis.labels[choice[a]]);
          run.values.push_back(axis.options[choice[a]].size() == 1
                                   ? NumberOf(FromText(axis.options[choice[a]][0].second))
                                   : static_cast<double>(choice[a]));
          continue;
        }
        YAML::Node v;
        if (axis.distribution == "choice") {
          const size_t k = std::min(axis.choices.size() - 1,
                                    static_cast<size_t>(rng.Uniform() * axis.choices.size()));
          v = FromText(axis.choices[k]);
        } else {
          const double x = axis.distribution == "uniform" ? rng.Uniform(axis.a, axis.b)
                                                          : rng.Normal(axis.a, axis.b);
          char buf[40];
          std::snprintf(buf, sizeof(buf), "%.17g", x);
          v = YAML::Node(std::string(buf));
        }
        SetPath(cfg, axis.key, v);
        run.labels.push_back(Scalar(v));
        run.values.push_back(NumberOf(v));
      }
      cfg["name"] = run.name;
      if (spec.samples > 1) cfg["seed"] = base_seed + static_cast<std::uint64_t>(s);
      YAML::Emitter e;
      e.SetDoublePrecision(17);
      e << cfg;
      run.config = e.c_str();
      for (const PaperValue& pv : spec.paper) {
        bool match = true;
        for (const auto& [axis_name, label] : pv.where) {
          for (size_t a = 0; a < spec.axes.size(); ++a) {
            if (spec.axes[a].name == axis_name && run.labels[a] != label) match = false;
          }
        }
        if (match) run.paper[pv.metric] = pv.value;
      }
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

void SweepOptions::Validate() const {
  Require(jobs >= 0 && jobs <= 1024, "-j", "a worker count in 0..1024 (0: all cores)", jobs);
}

SweepSummary RunSweep(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                      const SweepOptions& options) {
  options.Validate();
  fs::create_directories(options.output_dir);
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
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
        Finished f = Simulate(spec, runs[i], i, options.output_dir);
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

void WriteSweepSummary(const std::string& dir, const SweepSummary& summary) {
  try {
    // Columns: the union of every run's metrics and paper values, sorted.
    std::set<std::string> metric_names, paper_names;
    for (const SweepRowResult& r : summary.rows) {
      for (const auto& [k, v] : r.metrics) metric_names.insert(k);
      for (const auto& [k, v] : r.run.paper) paper_names.insert(k);
    }
    const fs::path csv_path = fs::path(dir) / "summary.csv";
    {
      std::ofstream os(csv_path.string() + ".tmp");
      os << "index,name,status,message,sample,skipped,wall_seconds";
      for (size_t a = 0; a < summary.axis_names.size(); ++a)
        os << ","
           << Csv((a < summary.axis_random.size() && summary.axis_random[a] ? "draw:" : "axis:") +
                  summary.axis_names[a]);
      for (const auto& a : summary.axis_names) os << "," << Csv("value:" + a);
      for (const auto& p : paper_names) os << "," << Csv("paper:" + p);
      for (const auto& m : metric_names) os << "," << Csv(m);
      os << "\n";
      for (const SweepRowResult& r : summary.rows) {
        os << r.run.index << "," << r.run.name << "," << Csv(r.status) << "," << Csv(r.message)
           << "," << r.run.sample << "," << (r.skipped ? 1 : 0) << "," << Number(r.wall_seconds);
        for (size_t a = 0; a < summary.axis_names.size(); ++a)
          os << "," << Csv(a < r.run.labels.size() ? r.run.labels[a] : "");
        for (size_t a = 0; a < summary.axis_names.size(); ++a)
          os << "," << (a < r.run.values.size() ? Number(r.run.values[a]) : "");
        for (const auto& p : paper_names) {
          auto it = r.run.paper.find(p);
          os << "," << (it == r.run.paper.end() ? "" : Number(it->second));
        }
        for (const auto& m : metric_names) {
          auto it = r.metrics.find(m);
          os << "," << (it == r.metrics.end() ? "" : Number(it->second));
        }
        os << "\n";
      }
    }
    fs::rename(csv_path.string() + ".tmp", csv_path);
    h5::AtomicFile file((fs::path(dir) / "summary.h5").string(), /*overwrite=*/true);
    H5::Group root = file.Root();
    h5::StringAttribute(root, "schema", "passivearm-sweep/1");
    h5::StringAttribute(root, "version", Version());
    h5::StringListAttribute(root, "axes", summary.axis_names);
    H5::Group g = file.MakeGroup("/runs");
    const size_t N = summary.rows.size();
    std::vector<std::string> names(N), status(N), message(N);
    std::vector<double> index(N), wall(N);
    for (size_t i = 0; i < N; ++i) {
      names[i] = summary.rows[i].run.name;
      status[i] = summary.rows[i].status;
      message[i] = summary.rows[i].message;
      index[i] = summary.rows[i].run.index;
      wall[i] = summary.rows[i].wall_seconds;
    }
    h5::WriteDoubles(g, "index", index.data(), N, 0, "1");
    h5::WriteStrings(g, "name", names, "");
    h5::WriteStrings(g, "status", status, "");
    h5::WriteStrings(g, "message", message, "");
    h5::WriteDoubles(g, "wall_seconds", wall.data(), N, 0, "s");
    H5::Group axes = file.MakeGroup("/axes");
    for (size_t a = 0; a < summary.axis_names.size(); ++a) {
      std::vector<std::string> labels(N);
      std::vector<double> values(N);
      for (size_t i = 0; i < N; ++i) {
        labels[i] = a < summary.rows[i].run.labels.size() ? summary.rows[i].run.labels[a] : "";
        values[i] = a < summary.rows[i].run.values.size() ? summary.rows[i].run.values[a] : NAN;
      }
      H5::Group ag = file.MakeGroup("/axes/" + std::to_string(a));
      h5::StringAttribute(ag, "name", summary.axis_names[a]);
      h5::WriteStrings(ag, "label", labels, "");
      h5::WriteDoubles(ag, "value", values.data(), N, 0, "as the key");
    }
    H5::Group mg = file.MakeGroup("/metrics");
    for (const auto& m : metric_names) {
      std::vector<double> v(N, NAN);
      for (size_t i = 0; i < N; ++i) {
        auto it = summary.rows[i].metrics.find(m);
        if (it != summary.rows[i].metrics.end()) v[i] = it->second;
      }
      h5::WriteDoubles(mg, m, v.data(), N, 0, "SI (see docs/results.md)");
    }
    file.Commit();
  } catch (const H5::Exception& e) {
    throw IoError(std::string((dir + "/summary.h5")) + ": HDF5 failed: " + e.getDetailMsg());
  }
}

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

namespace {

// Ranks the launcher started (mpirun sets these), 1 without one.
int LauncherRanks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = std::getenv("PMI_SIZE");
  return size ? std::max(1, std::atoi(size)) : 1;
}

}  // namespace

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
      Finished f = Simulate(spec, runs[index], static_cast<size_t>(index), options.output_dir);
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

int RunSweepCommand(const SweepCommand& cmd, std::ostream& report) {
  if (!cmd.mpi && LauncherRanks() >= 2) {
    // Every rank would run the whole sweep into the same folder.
    throw InvalidInput("mpirun",
                       "expected a passivearm built with MPI (PASSIVEARM_WITH_MPI) under "
                       "mpirun, got one without: run it without mpirun (-j N for threads)");
  }
  const SweepSpec spec = LoadSweepFile(cmd.file);
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  SweepOptions o;
  o.jobs = cmd.jobs;
  o.output_dir = cmd.output.empty() ? "out/" + spec.name : cmd.output;
  o.progress = cmd.progress;
  o.Validate();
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
