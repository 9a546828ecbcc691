// Sweep files: strict reading (FILE:LINE: key errors), dotted key paths, values kept as YAML text.
#include <cmath>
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
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/model/random.hpp"
#include "sha256.hpp"
#include "sweep_internal.hpp"
#include "text_format.hpp"

namespace passivearm::experiments {
namespace sweep_internal {

namespace fs = std::filesystem;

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

double NumberOf(const YAML::Node& n) { return n.IsScalar() ? NumberOfText(n.Scalar()) : NAN; }

double NumberOfText(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return (*end == '\0' && !text.empty()) ? v : NAN;
}

}  // namespace sweep_internal

using namespace sweep_internal;
namespace fs = std::filesystem;

SweepSpec LoadSweepFile(const std::string& path) {
  SweepSpec spec;
  spec.file = path;
  SourceMap source(path);
  const YAML::Node root = LoadYamlFile(path);
  YamlMap m(root, "", &source);
  spec.name = m.RequireString("name");
  if (!IsSafeName(spec.name)) {
    m.Fail("name", std::string("expected a file name of ") + kSafeNameRule + ", got '" +
                       spec.name.substr(0, 40) + (spec.name.size() > 40 ? "...'" : "'"));
  }
  const std::string base = m.RequireString("base");
  const fs::path base_path = fs::path(path).parent_path() / base;
  // Without throwing: a name the file system refuses (too long, found by fuzz_sweep) is the
  // user's bad input, not a filesystem_error.
  std::error_code error;
  if (!fs::exists(base_path, error)) {
    m.Fail("base", "expected an experiment config, got " +
                       (error ? "a path the file system refuses (" + error.message() + ")"
                              : std::string("no such file")) +
                       ": " + base_path.string());
  }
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

}  // namespace passivearm::experiments
