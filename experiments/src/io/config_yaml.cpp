#include "passivearm/experiments/io/config_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "passivearm/experiments/io/atomic_write.hpp"

namespace passivearm::experiments {
namespace {

namespace fs = std::filesystem;

void RequirePositive(YamlMap& m, const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    m.Fail(key, "expected a finite value > 0, got " + NumberText(v));
  }
}

void RequireNonNegative(YamlMap& m, const std::string& key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    m.Fail(key, "expected a finite value >= 0, got " + NumberText(v));
  }
}

// Reads `key` into `field` (keeping it as the default) and checks its range.
void ReadPositive(YamlMap& m, const std::string& key, double& field) {
  field = m.GetDouble(key, field);
  RequirePositive(m, key, field);
}

void ReadNonNegative(YamlMap& m, const std::string& key, double& field) {
  field = m.GetDouble(key, field);
  RequireNonNegative(m, key, field);
}

// Runs an Options struct's own Validate(); its InvalidInput names a key of `m`'s section.
template <typename F>
void CheckSection(YamlMap& m, F&& validate) {
  try {
    validate();
  } catch (const ConfigError&) {
    throw;
  } catch (const InvalidInput& e) {
    m.Fail(e.field(), e.message());
  }
}

void ReadChainFields(YamlMap& m, ChainDescription& chain) {
  if (m.Has("links") || m.Has("joints")) {
    std::vector<YamlMap> links = m.GetMapList("links");
    std::vector<YamlMap> joints = m.GetMapList("joints");
    if (links.empty()) m.Fail("links", "expected a list of links, got nothing");
    if (joints.size() != links.size()) {
      m.Fail("joints", "expected " + std::to_string(links.size()) + " joints (one per link), got " +
                           std::to_string(joints.size()));
    }
    chain.links.clear();
    chain.joints.clear();
    for (auto& l : links) {
      LinkDescription d;
      d.mass = l.RequireDouble("mass");
      RequireNonNegative(l, "mass", d.mass);
      d.length = l.RequireDouble("length");
      RequirePositive(l, "length", d.length);
      if (l.Has("com_along")) d.com_along = l.GetDouble("com_along", 0.0);
      d.com_across = l.GetDouble("com_across", d.com_across);
      if (l.Has("inertia_com")) {
        d.inertia_com = l.GetDouble("inertia_com", 0.0);
        RequireNonNegative(l, "inertia_com", *d.inertia_com);
      }
      l.Finish();
      chain.links.push_back(d);
    }
    for (auto& j : joints) {
      JointDescription d;
      const std::string kind = j.GetChoice("type", "active", {"active", "passive"});
      d.active = kind == "active";
      d.rotor_inertia = j.GetDouble("rotor_inertia", d.rotor_inertia);
      RequireNonNegative(j, "rotor_inertia", d.rotor_inertia);
      d.viscous = j.GetDouble("viscous", d.viscous);
      RequireNonNegative(j, "viscous", d.viscous);
      d.coulomb = j.GetDouble("coulomb", d.coulomb);
      RequireNonNegative(j, "coulomb", d.coulomb);
      const bool sticks = j.Has("stiction");
      YamlMap st = j.GetMap("stiction");  // ranges: Model::FromDescription, with the key's line
      if (sticks) {
        StictionDescription sd;
        YamlReadArchive(&st).Read(&sd);
        d.stiction = sd;
      }
      st.Finish();
      j.Finish();
      chain.joints.push_back(d);
    }
  }
  ReadNonNegative(m, "tip_mass", chain.tip_mass);
  const std::vector<double> g = m.GetDoubles("gravity", {chain.gravity.x(), chain.gravity.y()});
  if (g.size() != 2)
    m.Fail("gravity", "expected [gx, gy], got " + std::to_string(g.size()) + " numbers");
  chain.gravity = Vector2(g[0], g[1]);
  chain.coulomb_smoothing_velocity =
      m.GetDouble("coulomb_smoothing_velocity", chain.coulomb_smoothing_velocity);
  RequirePositive(m, "coulomb_smoothing_velocity", chain.coulomb_smoothing_velocity);
  YamlReadArchive(&m).Visit("coulomb_shape", &chain.coulomb_shape);
}

std::string Resolve(const std::string& base_dir, const std::string& file) {
  if (file.empty() || fs::path(file).is_absolute() || base_dir.empty()) return file;
  return (fs::path(base_dir) / file).string();
}

ProfileConfig ReadProfile(YamlMap& m) {
  ProfileConfig p;
  p.type = m.GetChoice("type", p.type,
                       {"step", "trapezoidal", "piecewise_linear", "polynomial", "sinusoid"});
  auto start_value = [&](const std::string& key) -> std::optional<double> {
    YAML::Node n = m.Node(key);
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    if (n.IsScalar() && n.Scalar() == "start") return std::nullopt;
    return ScalarToDouble(n, m.PathOf(key), *m.source());
  };
  if (p.type == "step") {
    p.start = start_value("initial");
    if (!m.Has("final")) m.Fail("final", "expected the step's final value, got nothing");
    p.goal = m.GetDouble("final", p.goal);
    p.time = m.GetDouble("time", p.time);
  } else if (p.type == "trapezoidal") {
    p.start = start_value("start");
    if (!m.Has("goal")) m.Fail("goal", "expected the goal value, got nothing");
    p.goal = m.GetDouble("goal", p.goal);
    p.time = m.GetDouble("time", p.time);
    ReadPositive(m, "max_velocity", p.max_velocity);
    ReadPositive(m, "max_acceleration", p.max_acceleration);
  } else if (p.type == "sinusoid") {
    p.start = start_value("start");
    if (!m.Has("amplitude")) m.Fail("amplitude", "expected the amplitude, got nothing");
    p.amplitude = m.GetDouble("amplitude", p.amplitude);
    ReadPositive(m, "frequency", p.frequency);
    p.time = m.GetDouble("time", p.time);
  } else if (p.type == "polynomial") {
    p.start = start_value("start");
    if (!m.Has("goal")) m.Fail("goal", "expected the goal value, got nothing");
    p.goal = m.GetDouble("goal", p.goal);
    p.time = m.GetDouble("time", p.time);
    p.end_time = m.GetDouble("end_time", p.time + 1.0);
    if (!(p.end_time > p.time)) {
      m.Fail("end_time", "expected a time after time = " + NumberText(p.time) + ", got " +
                             NumberText(p.end_time));
    }
  } else {
    p.relative = m.GetBool("relative", p.relative);
    YAML::Node pts = m.Node("points");
    if (!pts.IsSequence() || pts.size() == 0) {
      m.Fail("points", "expected a list of [time, value] pairs, got nothing");
    }
    for (size_t k = 0; k < pts.size(); ++k) {
      const std::string path = m.PathOf("points") + "[" + std::to_string(k) + "]";
      if (!pts[k].IsSequence() || pts[k].size() != 2) {
        m.source()->Fail(path, "expected a [time, value] pair");
      }
      const double t = ScalarToDouble(pts[k][0], path + "[0]", *m.source());
      const double v = ScalarToDouble(pts[k][1], path + "[1]", *m.source());
      if (k > 0 && !(t > p.points.back().first)) {
        m.source()->Fail(path, "expected a time after " + NumberText(p.points.back().first) +
                                   ", got " + NumberText(t));
      }
      p.points.emplace_back(t, v);
    }
  }
  m.Finish();
  return p;
}

}  // namespace

namespace {

RobotConfig LoadRobotFileIn(const std::string& path, std::vector<std::string> chain);

// `chain`: the model files that led here (each names the next), to refuse a cycle.
RobotConfig ReadRobotIn(YamlMap m, const std::string& base_dir, std::vector<std::string> chain) {
  RobotConfig r;
  if (m.Has("model_file")) {
    r.model_file = Resolve(base_dir, m.GetString("model_file", ""));
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(r.model_file, ec).string();
    if (std::find(chain.begin(), chain.end(), canonical) != chain.end() || chain.size() >= 8) {
      std::string names;
      for (const std::string& c : chain) names += c + " -> ";
      m.Fail("model_file", "expected a chain of model files without a cycle (at most 8), got " +
                               names + canonical);
    }
    m.Finish();
    chain.push_back(canonical);
    RobotConfig loaded;
    try {
      loaded = LoadRobotFileIn(r.model_file, chain);
    } catch (const ConfigError& e) {
      if (e.field() != "file") throw;  // an error inside the file names its own line
      m.Fail("model_file", e.message());
    }
    loaded.model_file = r.model_file;
    return loaded;
  }
  const bool custom = m.Has("links") || m.Has("joints");
  r.preset = m.GetChoice("preset", custom ? "custom" : "paper_arm", {"paper_arm", "custom"});
  if (r.preset == "custom" && !custom)
    m.Fail("preset", "expected links and joints for custom, got none");
  if (r.preset == "paper_arm" && custom)
    m.Fail("preset", "expected no links with preset paper_arm, got links");
  r.chain = PaperArm();
  ReadChainFields(m, r.chain);
  m.Finish();
  return r;
}

RobotConfig LoadRobotFileIn(const std::string& path, std::vector<std::string> chain) {
  SourceMap source(path);
  const YAML::Node root = LoadYamlFile(path);
  YamlMap m(root, "", &source);
  YamlMap robot = m.GetMap("model");
  RobotConfig r = ReadRobotIn(robot, fs::path(path).parent_path().string(), std::move(chain));
  m.GetString("parametrization", "");  // written by fit, informational
  m.GetMap("identified");              // written by fit, informational
  m.GetStrings("from_model", {});      // written by fit (standard set), informational
  m.Node("combinations");              // written by fit (standard set), informational
  m.Finish();
  return r;
}

}  // namespace

RobotConfig ReadRobot(YamlMap m, const std::string& base_dir) {
  return ReadRobotIn(std::move(m), base_dir, {});
}

RobotConfig LoadRobotFile(const std::string& path) {
  std::error_code ec;
  return LoadRobotFileIn(path, {fs::weakly_canonical(path, ec).string()});
}

namespace {

// plant: the integrator's Options, then the perturbations of the robot.
void ReadPlant(YamlMap& plant, PlantConfig& pc) {
  YamlReadArchive(&plant).Read(&pc.options);
  CheckSection(plant, [&] { pc.options.Validate(); });
  pc.tip_mass = plant.GetDouble("tip_mass", pc.tip_mass);
  RequireNonNegative(plant, "tip_mass", pc.tip_mass);
  {
    YamlMap scale = plant.GetMap("scale");
    YAML::Node sn = plant.Node("scale");
    if (sn.IsMap()) {
      for (const auto& kv : sn) {
        const std::string key = kv.first.as<std::string>();
        const double v = scale.GetDouble(key, 1.0);
        RequireNonNegative(scale, key, v);
        pc.scale[key] = v;
      }
    }
    scale.Finish();
  }
  {
    YamlMap stiction = plant.GetMap("stiction");
    const YAML::Node sn = plant.Node("stiction");
    if (sn.IsMap()) {
      for (const auto& kv : sn) {
        const std::string joint = kv.first.as<std::string>();
        YamlMap one = stiction.GetMap(joint);
        StictionDescription st;
        YamlReadArchive(&one).Read(&st);
        one.Finish();
        pc.stiction[joint] = st;
      }
    }
    stiction.Finish();
  }
  pc.coulomb = plant.GetDoubles("coulomb", pc.coulomb);
  for (size_t i = 0; i < pc.coulomb.size(); ++i) {
    if (!(pc.coulomb[i] >= 0.0)) {
      plant.Fail("coulomb", "expected friction >= 0 N m, got " + NumberText(pc.coulomb[i]));
    }
  }
  plant.Finish();
}

// controller.adaptation (docs/adaptive.md).
void ReadAdaptation(YamlMap& a, AdaptationConfig& ad) {
  ad.estimator = a.GetChoice("estimator", "rls", {"rls", "gradient", "off"});
  ad.set = a.GetChoice("set", ad.set, {"rod", "standard"});
  ad.parameters = a.GetStrings("parameters", ad.parameters);
  if (ad.parameters.empty())
    a.Fail("parameters", "expected the adapted entries (e.g. [m2, JM1, D1]), got none");
  ReadPositive(a, "filter_bandwidth", ad.filter_bandwidth);
  ReadNonNegative(a, "settle", ad.settle);
  ad.forgetting = a.GetDouble("forgetting", ad.forgetting);
  if (!(ad.forgetting > 0.0 && ad.forgetting <= 1.0))
    a.Fail("forgetting", "expected a factor in (0, 1], got " + NumberText(ad.forgetting));
  ReadPositive(a, "initial_covariance", ad.initial_covariance);
  ReadNonNegative(a, "max_trace", ad.max_trace);
  ReadNonNegative(a, "min_trace", ad.min_trace);
  ReadPositive(a, "gain", ad.gain);
  ReadPositive(a, "normalization", ad.normalization);
  ReadNonNegative(a, "excitation_threshold", ad.excitation_threshold);
  ad.passive_rows = a.GetBool("passive_rows", ad.passive_rows);
  for (const char* which : {"lower", "upper"}) {
    YamlMap b = a.GetMap(which);
    auto& target = std::string(which) == "lower" ? ad.lower : ad.upper;
    for (const std::string& name : ad.parameters) {
      if (b.Has(name)) target[name] = b.GetDouble(name, 0.0);
    }
    b.Finish();
  }
  a.Finish();
}

// A pose given either as joint angles (`angles_key`) or as a 2-link arm's tip [x, y]
// (`tip_key`) with the side of its elbow (`elbow_key`): exactly one of the two.
void ReadPose(YamlMap& m, const std::string& angles_key, const std::string& tip_key,
              const std::string& elbow_key, std::vector<double>& angles, std::vector<double>& tip,
              std::string& elbow) {
  angles = m.GetDoubles(angles_key, angles);
  tip = m.GetDoubles(tip_key, tip);
  elbow = m.GetChoice(elbow_key, elbow, {"positive", "negative"});
  if (angles.empty() == tip.empty()) {
    m.Fail(angles_key, "expected either " + angles_key + " (joint angles) or " + tip_key +
                           " ([x, y]), got " + std::string(angles.empty() ? "neither" : "both"));
  }
  if (!tip.empty() && tip.size() != 2)
    m.Fail(tip_key, "expected [x, y], got " + std::to_string(tip.size()) + " numbers");
}

// The point_to_point keys of the controller section.
void ReadPointToPoint(YamlMap& ctrl, PointToPointConfig& p) {
  ReadPose(ctrl, "goal", "goal_tip", "goal_elbow", p.goal, p.goal_tip, p.goal_elbow);
  ReadPositive(ctrl, "accelerate_time", p.accelerate_time);
  ReadNonNegative(ctrl, "start_velocity", p.start_velocity);
  ReadPositive(ctrl, "passive_time", p.passive_time);
  ReadPositive(ctrl, "active_time", p.active_time);
  p.sequential = ctrl.GetBool("sequential", p.sequential);
  p.settle_fraction = ctrl.GetDouble("settle_fraction", p.settle_fraction);
  if (!(p.settle_fraction >= 0.0 && p.settle_fraction < 1.0)) {
    ctrl.Fail("settle_fraction",
              "expected a share in [0, 1), got " + NumberText(p.settle_fraction));
  }
}

void ReadController(YamlMap& ctrl, const std::string& base_dir, ControllerConfig& cc) {
  cc.type = ctrl.GetChoice("type", "operational",
                           {"operational", "joint_space", "point_to_point", "excitation"});
  const bool ptp = cc.type == "point_to_point";
  const bool excitation = cc.type == "excitation";
  if (excitation) YamlReadArchive(&ctrl).Read(&cc.excitation);
  if (ctrl.Has("model")) cc.model = ReadRobot(ctrl.GetMap("model"), base_dir);
  cc.coordinates = ctrl.GetStrings("coordinates", cc.coordinates);
  cc.controlled =
      ctrl.GetStrings("controlled", cc.type == "operational" ? std::vector<std::string>{"y"}
                                                             : std::vector<std::string>{});
  YamlReadArchive(&ctrl).Read(&cc.feedback);
  RequirePositive(ctrl, "pole", cc.feedback.pole);
  if (!(cc.feedback.integral_limit > 0.0)) {
    ctrl.Fail("integral_limit",
              "expected a bound > 0, got " + NumberText(cc.feedback.integral_limit));
  }
  YamlReadArchive(&ctrl).Visit("algorithm", &cc.algorithm);
  cc.singularity_threshold = ctrl.GetDouble("singularity_threshold", cc.singularity_threshold);
  cc.kinematic_threshold = ctrl.GetDouble("kinematic_threshold", cc.kinematic_threshold);
  cc.braked_controlled = ctrl.GetStrings("braked_controlled", cc.braked_controlled);
  YamlReadArchive(&ctrl).Read(&cc.guard);
  CheckSection(ctrl, [&] { cc.guard.Validate(); });
  cc.predict = ctrl.GetBool("predict", cc.predict);
  if (ctrl.Has("adaptation")) {
    if (ptp) ctrl.Fail("adaptation", "expected no adaptation for point_to_point control");
    YamlMap a = ctrl.GetMap("adaptation");
    ReadAdaptation(a, cc.adaptation);
  }
  if (cc.algorithm != OperationalAlgorithm::kDense && cc.type != "operational") {
    ctrl.Fail("algorithm", "expected dense for type " + cc.type +
                               " (the recursive eq. 14 is the operational law's), got " +
                               NameOf(cc.algorithm));
  }
  if (cc.algorithm != OperationalAlgorithm::kDense &&
      cc.guard.policy != SingularityGuard::Policy::kStop) {
    ctrl.Fail("algorithm", std::string("expected dense with singularity_policy ") +
                               NameOf(cc.guard.policy) +
                               " (the guard's thresholds read the dense coupling measure), got " +
                               NameOf(cc.algorithm));
  }
  if (cc.guard.policy != SingularityGuard::Policy::kStop && cc.type != "operational") {
    ctrl.Fail("singularity_policy",
              "expected stop for " + cc.type +
                  " control (switch and brake act on operational control), got " +
                  NameOf(cc.guard.policy));
  }
  if (ptp) ReadPointToPoint(ctrl, cc.ptp);
  ctrl.Finish();
}

void ReadInitial(YamlMap& init, InitialConfig& ic) {
  ic.qd = init.GetDoubles("qd", ic.qd);
  ReadPose(init, "q", "tip", "elbow", ic.q, ic.tip, ic.elbow);
  init.Finish();
}

// brakes (not for point_to_point: its plan sets them) and events, in time order.
void ReadBrakesAndEvents(YamlMap& m, bool ptp, ExperimentConfig& c) {
  std::vector<YamlMap> brake_list = m.GetMapList("brakes");
  if (ptp && !brake_list.empty()) {
    m.Fail("brakes", "expected no brakes for point_to_point (the plan sets them), got a schedule");
  }
  for (auto& b : brake_list) {
    BrakePhaseConfig p;
    p.time = b.GetDouble("time", p.time);
    RequireNonNegative(b, "time", p.time);
    p.engaged = b.GetStrings("engaged", p.engaged);
    b.Finish();
    if (!c.brakes.empty() && !(p.time > c.brakes.back().time)) {
      b.Fail("time", "expected a time after the previous phase's " +
                         NumberText(c.brakes.back().time) + ", got " + NumberText(p.time));
    }
    c.brakes.push_back(p);
  }
  for (auto& e : m.GetMapList("events")) {
    EventConfig ev;
    ev.time = e.GetDouble("time", ev.time);
    RequireNonNegative(e, "time", ev.time);
    ev.type = e.GetChoice("type", ev.type, {"attach_payload"});
    ev.mass = e.GetDouble("mass", ev.mass);
    RequireNonNegative(e, "mass", ev.mass);
    e.Finish();
    c.events.push_back(ev);
  }
}

// sample_time, sample_jitter, duration, seed.
void ReadTiming(YamlMap& m, ExperimentConfig& c) {
  c.sample_time = m.GetDouble("sample_time", c.sample_time);
  RequirePositive(m, "sample_time", c.sample_time);
  c.sample_jitter = m.GetDouble("sample_jitter", c.sample_jitter);
  if (!(c.sample_jitter >= 0.0 && c.sample_jitter < 0.5 * c.sample_time)) {
    m.Fail("sample_jitter",
           "expected a time in [0, sample_time / 2) s, got " + NumberText(c.sample_jitter));
  }
  c.duration = m.GetDouble("duration", c.duration);
  RequirePositive(m, "duration", c.duration);
  if (c.duration < c.sample_time) {
    m.Fail("duration", "expected at least sample_time = " + NumberText(c.sample_time) + " s, got " +
                           NumberText(c.duration));
  }
  c.seed = m.GetUint64("seed", c.seed);
}

}  // namespace

LoadedConfig LoadExperimentText(const std::string& text, const std::string& file,
                                const std::string& base_dir, YamlOrigin origin) {
  LoadedConfig out{ExperimentConfig{}, SourceMap(file)};
  const YAML::Node root = ParseYaml(text, file, origin);
  if (!root.IsMap()) {
    throw ConfigError("config", file + ":1: config: expected a map of sections, got " +
                                    (root.IsNull() ? std::string("an empty file")
                                                   : std::string("something else")));
  }
  YamlMap m(root, "", &out.source);
  ExperimentConfig& c = out.config;
  c.name = m.RequireString("name");
  if (!IsSafeName(c.name)) {
    m.Fail("name", std::string("expected a file name of ") + kSafeNameRule + ", got '" +
                       c.name.substr(0, 40) + (c.name.size() > 40 ? "...'" : "'"));
  }
  c.description = m.GetString("description", c.description);
  c.robot = ReadRobot(m.GetMap("robot"), base_dir);
  YamlMap plant = m.GetMap("plant");
  ReadPlant(plant, c.plant);
  YamlMap ctrl = m.GetMap("controller");
  ReadController(ctrl, base_dir, c.controller);
  const bool ptp = c.controller.type == "point_to_point";
  const bool excitation = c.controller.type == "excitation";

  YamlMap sens = m.GetMap("sensors");
  YamlReadArchive(&sens).Read(&c.sensors);
  sens.Finish();

  YamlMap act = m.GetMap("actuator");
  YamlReadArchive(&act).Read(&c.actuator.options);
  YamlReadArchive(&act).Read(&c.actuator.dynamics);
  c.actuator.delay = act.GetBool("delay", c.actuator.delay);
  act.Finish();

  for (auto& pm : m.GetMapList("reference")) c.reference.push_back(ReadProfile(pm));
  if ((ptp || excitation) && !c.reference.empty()) {
    m.Fail("reference", "expected no reference for " + c.controller.type + " control, got " +
                            std::to_string(c.reference.size()) + " profiles");
  }
  if (!ptp && !excitation && c.reference.empty())
    m.Fail("reference", "expected one profile per controlled coordinate, got none");

  YamlMap init = m.GetMap("initial");
  ReadInitial(init, c.initial);
  ReadBrakesAndEvents(m, ptp, c);
  ReadTiming(m, c);
  // A fixed step so small that one sample takes more than max_steps steps would only fail at
  // run time (or, before, hang): refuse it here, at its key.
  const IntegratorOptions& integrator = c.plant.options.integrator;
  if (integrator.fixed_step > 0.0 &&
      c.sample_time / integrator.fixed_step > static_cast<double>(integrator.max_steps) + 0.5) {
    out.source.Fail("plant.fixed_step",
                    "expected at most max_steps = " + std::to_string(integrator.max_steps) +
                        " steps per sample of " + NumberText(c.sample_time) + " s, got a step of " +
                        NumberText(integrator.fixed_step) + " s");
  }
  YamlMap met = m.GetMap("metrics");
  YamlReadArchive(&met).Read(&c.metrics);
  RequirePositive(met, "final_window", c.metrics.final_window);
  RequirePositive(met, "settling_band", c.metrics.settling_band);
  met.Finish();
  m.Finish();
  return out;
}

LoadedConfig LoadExperimentFile(const std::string& path) {
  std::string text;
  try {
    text = ReadTextFile(path, "file", kMaxConfigBytes);
  } catch (const InvalidInput& e) {
    throw ConfigError("file", e.message());
  }
  return LoadExperimentText(text, path, fs::path(path).parent_path().string());
}

AdaptationConfig LoadAdaptationText(const std::string& text, const std::string& file) {
  SourceMap source(file);
  const YAML::Node root = ParseYaml(text, file);
  if (!root.IsMap()) {
    throw ConfigError("adaptation", file + ":1: adaptation: expected a map of options, got " +
                                        std::string(root.IsNull() ? "nothing" : "something else"));
  }
  YamlMap m(root, "", &source);
  AdaptationConfig a;
  ReadAdaptation(m, a);
  return a;
}

namespace {

void EmitStiction(ConfigEmitter& e, const StictionDescription& st) {
  e << YAML::Flow << YAML::BeginMap;
  YamlWriteArchive(&e).Write(st);
  e << YAML::EndMap;
}

void EmitDoubles(ConfigEmitter& e, const std::vector<double>& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << x;
  e << YAML::EndSeq;
}

void EmitRobotBody(ConfigEmitter& e, const RobotConfig& r) {
  e << YAML::BeginMap;
  if (!r.model_file.empty()) e << YAML::Comment("resolved from model_file " + r.model_file);
  e << YAML::Key << "preset" << YAML::Value << "custom";
  e << YAML::Key << "links" << YAML::Value << YAML::BeginSeq;
  for (const LinkDescription& l : r.chain.links) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "mass" << YAML::Value << l.mass;
    e << YAML::Key << "length" << YAML::Value << l.length;
    // Unset com_along / inertia_com stay unset: a uniform rod's inertia follows its mass when
    // plant.scale changes the mass, so writing the derived value would change the plant.
    if (l.com_along) e << YAML::Key << "com_along" << YAML::Value << *l.com_along;
    e << YAML::Key << "com_across" << YAML::Value << l.com_across;
    if (l.inertia_com) e << YAML::Key << "inertia_com" << YAML::Value << *l.inertia_com;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "joints" << YAML::Value << YAML::BeginSeq;
  for (const JointDescription& j : r.chain.joints) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "type" << YAML::Value << (j.active ? "active" : "passive");
    e << YAML::Key << "rotor_inertia" << YAML::Value << j.rotor_inertia;
    e << YAML::Key << "viscous" << YAML::Value << j.viscous;
    e << YAML::Key << "coulomb" << YAML::Value << j.coulomb;
    if (j.stiction) {
      e << YAML::Key << "stiction" << YAML::Value;
      EmitStiction(e, *j.stiction);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "tip_mass" << YAML::Value << r.chain.tip_mass;
  e << YAML::Key << "gravity" << YAML::Value;
  EmitDoubles(e, {r.chain.gravity.x(), r.chain.gravity.y()});
  e << YAML::Key << "coulomb_smoothing_velocity" << YAML::Value
    << r.chain.coulomb_smoothing_velocity;
  e << YAML::Key << "coulomb_shape" << YAML::Value << NameOf(r.chain.coulomb_shape);
  e << YAML::EndMap;
}

void EmitProfile(ConfigEmitter& e, const ProfileConfig& p) {
  e << YAML::BeginMap << YAML::Key << "type" << YAML::Value << p.type;
  auto start = [&](const char* key) {
    e << YAML::Key << key << YAML::Value;
    if (p.start) {
      e << *p.start;
    } else {
      e << "start";
    }
  };
  if (p.type == "step") {
    start("initial");
    e << YAML::Key << "final" << YAML::Value << p.goal << YAML::Key << "time" << YAML::Value
      << p.time;
  } else if (p.type == "trapezoidal") {
    start("start");
    e << YAML::Key << "goal" << YAML::Value << p.goal << YAML::Key << "time" << YAML::Value
      << p.time;
    e << YAML::Key << "max_velocity" << YAML::Value << p.max_velocity;
    e << YAML::Key << "max_acceleration" << YAML::Value << p.max_acceleration;
  } else if (p.type == "sinusoid") {
    start("start");
    e << YAML::Key << "amplitude" << YAML::Value << p.amplitude << YAML::Key << "frequency"
      << YAML::Value << p.frequency << YAML::Key << "time" << YAML::Value << p.time;
  } else if (p.type == "polynomial") {
    start("start");
    e << YAML::Key << "goal" << YAML::Value << p.goal << YAML::Key << "time" << YAML::Value
      << p.time;
    e << YAML::Key << "end_time" << YAML::Value << p.end_time;
  } else {
    e << YAML::Key << "relative" << YAML::Value << p.relative;
    e << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
    for (const auto& [t, v] : p.points) EmitDoubles(e, {t, v});
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

}  // namespace

std::string EmitRobot(const RobotConfig& robot) {
  ConfigEmitter e;
  e.SetDoublePrecision(17);
  EmitRobotBody(e, robot);
  return e.c_str();
}

namespace {

void EmitPlant(ConfigEmitter& e, const PlantConfig& pc) {
  YamlWriteArchive(&e).Write(pc.options);
  e << YAML::Key << "tip_mass" << YAML::Value << pc.tip_mass;
  e << YAML::Key << "scale" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : pc.scale) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "coulomb" << YAML::Value;
  EmitDoubles(e, pc.coulomb);
  if (!pc.stiction.empty()) {  // only when given: older results' configs stay as they were
    e << YAML::Key << "stiction" << YAML::Value << YAML::BeginMap;
    for (const auto& [joint, st] : pc.stiction) {
      e << YAML::Key << joint << YAML::Value;
      EmitStiction(e, st);
    }
    e << YAML::EndMap;
  }
}

void EmitAdaptation(ConfigEmitter& e, const AdaptationConfig& a) {
  e << YAML::Key << "adaptation" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "estimator" << YAML::Value << a.estimator;
  e << YAML::Key << "set" << YAML::Value << a.set;
  e << YAML::Key << "parameters" << YAML::Value << YAML::Flow << a.parameters;
  e << YAML::Key << "filter_bandwidth" << YAML::Value << a.filter_bandwidth;
  e << YAML::Key << "settle" << YAML::Value << a.settle;
  e << YAML::Key << "forgetting" << YAML::Value << a.forgetting;
  e << YAML::Key << "initial_covariance" << YAML::Value << a.initial_covariance;
  e << YAML::Key << "max_trace" << YAML::Value << a.max_trace;
  e << YAML::Key << "min_trace" << YAML::Value << a.min_trace;
  e << YAML::Key << "gain" << YAML::Value << a.gain;
  e << YAML::Key << "normalization" << YAML::Value << a.normalization;
  e << YAML::Key << "excitation_threshold" << YAML::Value << a.excitation_threshold;
  e << YAML::Key << "passive_rows" << YAML::Value << a.passive_rows;
  for (const auto& [key, bounds] : {std::pair{"lower", &a.lower}, std::pair{"upper", &a.upper}}) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [name, v] : *bounds) e << YAML::Key << name << YAML::Value << v;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
}

// ReadPose's inverse: the joint angles if given, else the tip and the elbow's side.
void EmitPose(ConfigEmitter& e, const char* angles_key, const char* tip_key, const char* elbow_key,
              const std::vector<double>& angles, const std::vector<double>& tip,
              const std::string& elbow) {
  if (!angles.empty()) {
    e << YAML::Key << angles_key << YAML::Value;
    EmitDoubles(e, angles);
  } else {
    e << YAML::Key << tip_key << YAML::Value;
    EmitDoubles(e, tip);
    e << YAML::Key << elbow_key << YAML::Value << elbow;
  }
}

void EmitPointToPoint(ConfigEmitter& e, const PointToPointConfig& p) {
  EmitPose(e, "goal", "goal_tip", "goal_elbow", p.goal, p.goal_tip, p.goal_elbow);
  e << YAML::Key << "accelerate_time" << YAML::Value << p.accelerate_time;
  e << YAML::Key << "start_velocity" << YAML::Value << p.start_velocity;
  e << YAML::Key << "passive_time" << YAML::Value << p.passive_time;
  e << YAML::Key << "active_time" << YAML::Value << p.active_time;
  e << YAML::Key << "sequential" << YAML::Value << p.sequential;
  e << YAML::Key << "settle_fraction" << YAML::Value << p.settle_fraction;
}

void EmitController(ConfigEmitter& e, const ControllerConfig& cc) {
  e << YAML::Key << "type" << YAML::Value << cc.type;
  if (cc.model) {
    e << YAML::Key << "model" << YAML::Value;
    EmitRobotBody(e, *cc.model);
  }
  e << YAML::Key << "coordinates" << YAML::Value << YAML::Flow << cc.coordinates;
  e << YAML::Key << "controlled" << YAML::Value << YAML::Flow << cc.controlled;
  YamlWriteArchive(&e).Write(cc.feedback);
  e << YAML::Key << "algorithm" << YAML::Value << NameOf(cc.algorithm);
  e << YAML::Key << "singularity_threshold" << YAML::Value << cc.singularity_threshold;
  e << YAML::Key << "kinematic_threshold" << YAML::Value << cc.kinematic_threshold;
  e << YAML::Key << "braked_controlled" << YAML::Value << YAML::Flow << cc.braked_controlled;
  YamlWriteArchive(&e).Write(cc.guard);
  e << YAML::Key << "predict" << YAML::Value << cc.predict;
  if (cc.adaptation.enabled()) EmitAdaptation(e, cc.adaptation);
  if (cc.type == "excitation") YamlWriteArchive(&e).Write(cc.excitation);
  if (cc.type == "point_to_point") EmitPointToPoint(e, cc.ptp);
}

void EmitInitial(ConfigEmitter& e, const InitialConfig& ic) {
  EmitPose(e, "q", "tip", "elbow", ic.q, ic.tip, ic.elbow);
  e << YAML::Key << "qd" << YAML::Value;
  EmitDoubles(e, ic.qd);
}

// brakes and events.
void EmitTimeline(ConfigEmitter& e, const ExperimentConfig& c) {
  e << YAML::Key << "brakes" << YAML::Value << YAML::BeginSeq;
  for (const auto& b : c.brakes) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "time" << YAML::Value << b.time;
    e << YAML::Key << "engaged" << YAML::Value << YAML::Flow << b.engaged << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "events" << YAML::Value << YAML::BeginSeq;
  for (const auto& ev : c.events) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "time" << YAML::Value << ev.time;
    e << YAML::Key << "type" << YAML::Value << ev.type;
    e << YAML::Key << "mass" << YAML::Value << ev.mass << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

}  // namespace

std::string EmitExperiment(const ExperimentConfig& c) {
  ConfigEmitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << c.name;
  e << YAML::Key << "description" << YAML::Value << c.description;
  e << YAML::Key << "robot" << YAML::Value;
  EmitRobotBody(e, c.robot);
  e << YAML::Key << "plant" << YAML::Value << YAML::BeginMap;
  EmitPlant(e, c.plant);
  e << YAML::EndMap;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  EmitController(e, c.controller);
  e << YAML::EndMap;
  e << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
  YamlWriteArchive(&e).Write(c.sensors);
  e << YAML::EndMap;
  e << YAML::Key << "actuator" << YAML::Value << YAML::BeginMap;
  YamlWriteArchive(&e).Write(c.actuator.options);
  YamlWriteArchive(&e).Write(c.actuator.dynamics);
  e << YAML::Key << "delay" << YAML::Value << c.actuator.delay;
  e << YAML::EndMap;
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : c.reference) EmitProfile(e, p);
  e << YAML::EndSeq;
  e << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
  EmitInitial(e, c.initial);
  e << YAML::EndMap;
  EmitTimeline(e, c);
  e << YAML::Key << "sample_time" << YAML::Value << c.sample_time;
  e << YAML::Key << "sample_jitter" << YAML::Value << c.sample_jitter;
  e << YAML::Key << "duration" << YAML::Value << c.duration;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  YamlWriteArchive(&e).Write(c.metrics);
  e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace passivearm::experiments
