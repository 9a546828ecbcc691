#include "passivearm/experiments/experiment.hpp"

#include <cmath>

#include "passivearm/control/brake_engaged_controller.hpp"
#include "passivearm/control/excitation.hpp"
#include "passivearm/control/joint_space_controller.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/control/point_to_point.hpp"
#include "passivearm/control/singularity_guard.hpp"
#include "passivearm/experiments/adaptive_law.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm::experiments {
namespace {

// Runs `build`, turning core's InvalidInput into a ConfigError at `section`.
template <typename F>
auto InSection(const SourceMap& source, const std::string& section, F&& build)
    -> decltype(build()) {
  try {
    return build();
  } catch (const ConfigError&) {
    throw;
  } catch (const InvalidInput& e) {
    // Building checks values the file may not write: then the value is a default, and the
    // message says so rather than blame the file.
    const std::string path = section.empty() ? e.field() : section + "." + e.field();
    source.Fail(path, source.Written(path) ? e.message()
                                           : e.message() + " (" + path +
                                                 " is not in the file: that is its default; set "
                                                 "it, or change what it is checked against)");
  }
}

std::vector<Coordinate> ParseCoordinates(const std::vector<std::string>& names,
                                         const std::string& path, const SourceMap& source) {
  std::vector<Coordinate> out;
  for (size_t k = 0; k < names.size(); ++k) {
    out.push_back(InSection(source, "", [&] {
      return Coordinate::Parse(names[k], path + "[" + std::to_string(k) + "]");
    }));
  }
  return out;
}

JointMask JointNames(const std::vector<std::string>& names, const Model& model,
                     const std::string& path, const SourceMap& source) {
  JointMask m = 0;
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    const Coordinate c = InSection(source, "", [&] { return Coordinate::Parse(names[k], p); });
    if (c.kind != Coordinate::Kind::kJointAngle || c.joint >= model.dof() ||
        model.is_active(c.joint)) {
      source.Fail(p, "expected a passive joint's name, got '" + names[k] + "'");
    }
    m |= JointMask{1} << c.joint;
  }
  return m;
}

std::shared_ptr<const ScalarProfile> MakeProfile(const ProfileConfig& p, double start_value) {
  const double start = p.start.value_or(start_value);
  if (p.type == "step") return std::make_shared<StepProfile>(start, p.goal, p.time);
  if (p.type == "trapezoidal") {
    return std::make_shared<TrapezoidalProfile>(start, p.goal, p.time, p.max_velocity,
                                                p.max_acceleration);
  }
  if (p.type == "sinusoid")
    return std::make_shared<SinusoidProfile>(start, p.amplitude, p.frequency, p.time);
  if (p.type == "polynomial")
    return std::make_shared<PolynomialProfile>(start, p.goal, p.time, p.end_time);
  std::vector<double> times, values;
  for (const auto& [t, v] : p.points) {
    times.push_back(t);
    values.push_back(p.relative ? start_value + v : v);
  }
  return std::make_shared<PiecewiseLinearProfile>(times, values);
}

void ApplyScale(ChainDescription& chain, const std::map<std::string, double>& scale,
                const SourceMap& source) {
  const int n = static_cast<int>(chain.links.size());
  for (const auto& [key, factor] : scale) {
    const auto digit = key.find_first_of("0123456789");
    const std::string kind = key.substr(0, digit);
    int index = -1;
    if (digit != std::string::npos && key.size() - digit <= 3 &&
        key.find_first_not_of("0123456789", digit) == std::string::npos) {
      index = std::stoi(key.substr(digit)) - 1;  // at most three digits: no overflow
    }
    const bool known = kind == "mass" || kind == "inertia" || kind == "rotor" ||
                       kind == "viscous" || kind == "coulomb";
    if (!known || index < 0 || index >= n) {
      source.Fail("plant.scale." + key,
                  "expected mass<i>, inertia<i>, rotor<i>, viscous<i> or coulomb<i> with i in 1.." +
                      std::to_string(n) + ", got '" + key + "'");
    }
    LinkDescription& l = chain.links[index];
    JointDescription& j = chain.joints[index];
    if (kind == "mass") {
      const double ic = l.inertia_com.value_or(l.mass * l.length * l.length / 12.0);
      l.mass *= factor;
      if (!l.inertia_com) l.inertia_com = ic * factor;  // a uniform rod stays a uniform rod
    } else if (kind == "inertia") {
      l.inertia_com = l.inertia_com.value_or(l.mass * l.length * l.length / 12.0) * factor;
    } else if (kind == "rotor") {
      j.rotor_inertia *= factor;
    } else if (kind == "viscous") {
      j.viscous *= factor;
    } else {
      j.coulomb *= factor;
    }
  }
}

// A per-joint list from the config as a vector, with its size checked.
Vector JointList(const std::vector<double>& values, int n, const std::string& field,
                 const char* what, const SourceMap& source) {
  if (static_cast<int>(values.size()) != n) {
    source.Fail(field, "expected " + std::to_string(n) + " " + what + ", got " +
                           std::to_string(values.size()));
  }
  Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = values[i];
  return v;
}

BrakeSchedule ParseBrakes(const ExperimentConfig& c, const Model& model, JointMask passive,
                          const SourceMap& source) {
  std::vector<BrakePhase> phases;
  for (size_t k = 0; k < c.brakes.size(); ++k) {
    phases.push_back(
        {c.brakes[k].time, JointNames(c.brakes[k].engaged, model,
                                      "brakes[" + std::to_string(k) + "].engaged", source)});
  }
  return InSection(source, "", [&] { return BrakeSchedule(phases, passive); });
}

}  // namespace

ChainDescription PlantChain(const ExperimentConfig& c, const SourceMap& source) {
  ChainDescription chain = c.robot.chain;
  ApplyScale(chain, c.plant.scale, source);
  chain.tip_mass += c.plant.tip_mass;
  const int n = static_cast<int>(chain.joints.size());
  if (!c.plant.coulomb.empty()) {
    if (static_cast<int>(c.plant.coulomb.size()) != n) {
      source.Fail("plant.coulomb", "expected " + std::to_string(n) +
                                       " entries (one per joint), got " +
                                       std::to_string(c.plant.coulomb.size()));
    }
    for (int i = 0; i < n; ++i) chain.joints[i].coulomb += c.plant.coulomb[i];
  }
  for (const auto& entry : c.plant.stiction) {
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in a lambda.
    const std::string& name = entry.first;
    const StictionDescription& stiction = entry.second;
    const std::string path = "plant.stiction." + name;
    const Coordinate joint = InSection(source, "", [&] { return Coordinate::Parse(name, path); });
    if (joint.kind != Coordinate::Kind::kJointAngle || joint.joint >= n)
      source.Fail(path,
                  "expected a joint's name (q1 to q" + std::to_string(n) + "), got '" + name + "'");
    JointDescription& j = chain.joints[joint.joint];
    InSection(source, "", [&] { ValidateStiction(stiction, j.coulomb, path, path); });
    j.stiction = stiction;
  }
  return chain;
}

Vector InitialJointAngles(const ExperimentConfig& c, const Model& model, const SourceMap& source) {
  const int n = model.dof();
  Vector q(n);
  if (!c.initial.q.empty()) return JointList(c.initial.q, n, "initial.q", "joint angles", source);
  if (n != 2)
    source.Fail("initial.tip", "expected q for a " + std::to_string(n) +
                                   "-joint arm (tip works for 2 joints), got tip");
  const double x = c.initial.tip[0], y = c.initial.tip[1], L1 = model.length(0),
               L2 = model.length(1);
  Vector2 angles;
  if (!TwoLinkAngles(L1, L2, x, y, c.initial.elbow == "positive", angles)) {
    source.Fail("initial.tip", "expected a point within reach (|tip| between " +
                                   NumberText(std::abs(L1 - L2), 6) + " and " +
                                   NumberText(L1 + L2, 6) + " m), got distance " +
                                   NumberText(std::hypot(x, y), 6));
  }
  q = angles;
  return q;
}

Experiment::Experiment(const ExperimentConfig& config, const SourceMap& source) : config_(config) {
  const ExperimentConfig& c = config_;
  const bool ptp = c.controller.type == "point_to_point";
  plant_model_ = InSection(source, "robot",
                           [&] { return Model::FromDescription(PlantChain(c, source), ptp); });
  const RobotConfig& model_cfg = c.controller.model ? *c.controller.model : c.robot;
  controller_model_ = InSection(source, c.controller.model ? "controller.model" : "robot",
                                [&] { return Model::FromDescription(model_cfg.chain, ptp); });
  const int n = plant_model_.dof();
  if (controller_model_.dof() != n) {
    source.Fail("controller.model", "expected " + std::to_string(n) +
                                        " joints like the robot, got " +
                                        std::to_string(controller_model_.dof()));
  }
  for (int i = 0; i < n; ++i) {
    if (controller_model_.is_active(i) != plant_model_.is_active(i)) {
      source.Fail("controller.model",
                  "expected the robot's active/passive pattern, got a different one at joint " +
                      std::to_string(i + 1));
    }
  }
  const bool joint_space =
      c.controller.type == "joint_space" || ptp || c.controller.type == "excitation";
  if (joint_space) {
    coordinates_ = std::make_unique<OperationalCoordinates>(
        OperationalCoordinates::JointAngles(controller_model_));
  } else if (c.controller.coordinates.empty()) {
    coordinates_ = std::make_unique<OperationalCoordinates>(
        OperationalCoordinates::Cartesian(controller_model_));
  } else {
    const auto coords =
        ParseCoordinates(c.controller.coordinates, "controller.coordinates", source);
    coordinates_ = InSection(source, "controller", [&] {
      return std::make_unique<OperationalCoordinates>(controller_model_, coords);
    });
  }
  const Vector q0 = InitialJointAngles(c, plant_model_, source);
  const Vector qd0 = c.initial.qd.empty()
                         ? Vector(Vector::Zero(n))
                         : JointList(c.initial.qd, n, "initial.qd", "joint velocities", source);
  Vector p0;
  coordinates_->Evaluate(q0, qd0, &p0, nullptr, nullptr);

  const int r = controller_model_.num_active();
  auto FeedbackInto = [&](FeedbackOptions& f) { f = c.controller.feedback; };
  JointMask passive = 0;
  for (int k = 0; k < plant_model_.num_passive(); ++k)
    passive |= JointMask{1} << plant_model_.passive_joints()[k];
  BrakeSchedule schedule;
  if (ptp) {
    PointToPointController::Options o;
    FeedbackInto(o);
    const PointToPointConfig& pc = c.controller.ptp;
    if (!pc.goal_tip.empty()) {
      ExperimentConfig goal_cfg = c;
      goal_cfg.initial.q.clear();
      goal_cfg.initial.tip = pc.goal_tip;
      goal_cfg.initial.elbow = pc.goal_elbow;
      SourceMap goal_source = source;
      const Vector g = InitialJointAngles(goal_cfg, controller_model_, goal_source);
      o.goal.assign(g.data(), g.data() + g.size());
    } else {
      o.goal = pc.goal;
    }
    o.accelerate_time = pc.accelerate_time;
    o.start_velocity = pc.start_velocity;
    o.passive_time = pc.passive_time;
    o.active_time = pc.active_time;
    o.sequential = pc.sequential;
    o.settle_fraction = pc.settle_fraction;
    o.singularity_threshold = c.controller.singularity_threshold;
    auto law = InSection(source, "controller", [&] {
      return std::make_unique<PointToPointController>(controller_model_, o, q0);
    });
    schedule = law->brake_schedule();
    goal_.resize(n);
    for (int i = 0; i < n; ++i) goal_[i] = o.goal[i];
    released_ = std::move(law);
    controlled_ = controller_model_.active_joints();
  } else if (c.controller.type == "excitation") {
    const ExcitationController::Options& o = c.controller.excitation;
    released_ = InSection(source, "controller", [&] {
      return std::make_unique<ExcitationController>(controller_model_, o);
    });
    controlled_ = controller_model_.active_joints();
    schedule = ParseBrakes(c, plant_model_, passive, source);
  } else {
    BuildLaws(c, source, q0, p0, FeedbackInto, passive, schedule);
  }
  if (c.controller.adaptation.enabled()) WrapAdaptive(c, source, model_cfg.chain);
  int m = 0;
  compensating_.resize(n - r);
  for (int k = 0; k < n; ++k) {
    if (!(controlled_.array() == k).any()) compensating_[m++] = k;
  }
  BuildPlant(c, source, q0, qd0, schedule);
}

void Experiment::WrapAdaptive(const ExperimentConfig& c, const SourceMap& source,
                              const ChainDescription& controller_chain) {
  const AdaptationConfig& a = c.controller.adaptation;
  const std::string section = "controller.adaptation";
  const bool rod = a.set == "rod";
  auto values_of = [&](const ChainDescription& chain, const Model& model) -> Eigen::VectorXd {
    return rod ? RodParametersOf(chain) : Eigen::VectorXd(model.theta());
  };
  const Eigen::VectorXd values =
      InSection(source, section, [&] { return values_of(controller_chain, controller_model_); });
  const AdaptedSet adapted = InSection(source, section + ".parameters",
                                       [&] { return SelectAdapted(a, controller_model_, values); });
  auto wrapper = InSection(source, section, [&] {
    return MakeAdaptiveController(a, controller_model_, adapted, std::move(released_),
                                  c.sample_time);
  });
  adaptive_ = wrapper.get();
  released_ = std::move(wrapper);
  // The truth: the plant after every event (payloads attached).
  ChainDescription plant = PlantChain(c, source);
  for (const EventConfig& ev : c.events) {
    plant.tip_mass += ev.mass;
    adaptation_.from = std::max(adaptation_.from, ev.time);
  }
  const Model plant_model = Model::FromDescription(plant);
  const Eigen::VectorXd truth =
      InSection(source, "robot", [&] { return values_of(plant, plant_model); });
  adaptation_.names = adapted.set.names;
  adaptation_.values.resize(adapted.set.size());
  for (int k = 0; k < adapted.set.size(); ++k)
    adaptation_.values[k] = truth[adapted.base.IndexOf(adapted.set.names[k])];
}

void Experiment::BuildLaws(const ExperimentConfig& c, const SourceMap& source, const Vector& q0,
                           const Vector& p0,
                           const std::function<void(FeedbackOptions&)>& FeedbackInto,
                           JointMask passive, BrakeSchedule& schedule) {
  const int r = controller_model_.num_active();
  const bool joint_space = c.controller.type == "joint_space";
  // The released law.
  std::vector<std::string> controlled_names = c.controller.controlled;
  if (joint_space) {
    JointSpaceController::Options o;
    FeedbackInto(o);
    o.psi = controlled_names;
    o.singularity_threshold = c.controller.singularity_threshold;
    controlled_names =
        InSection(source, "controller", [&] { return o.ResolvedPsi(controller_model_); });
  }
  if (static_cast<int>(controlled_names.size()) != r) {
    source.Fail("controller.controlled", "expected " + std::to_string(r) +
                                             " coordinates (one per active joint), got " +
                                             std::to_string(controlled_names.size()));
  }
  if (static_cast<int>(c.reference.size()) != r) {
    source.Fail("reference", "expected " + std::to_string(r) +
                                 " profiles (one per controlled coordinate), got " +
                                 std::to_string(c.reference.size()));
  }
  controlled_.resize(r);
  for (int k = 0; k < r && k < static_cast<int>(controlled_names.size()); ++k) {
    const Coordinate cc = InSection(source, "controller", [&] {
      return Coordinate::Parse(controlled_names[k], "controlled[" + std::to_string(k) + "]");
    });
    controlled_[k] = coordinates_->IndexOf(cc);
  }
  std::vector<std::shared_ptr<const ScalarProfile>> profiles;
  for (int k = 0; k < r; ++k) {
    const double start = controlled_[k] >= 0 ? p0[controlled_[k]] : 0.0;
    profiles.push_back(InSection(source, "reference[" + std::to_string(k) + "]",
                                 [&] { return MakeProfile(c.reference[k], start); }));
  }
  reference_ = std::make_shared<Reference>(profiles);
  if (joint_space) {
    JointSpaceController::Options o;
    FeedbackInto(o);
    o.psi = controlled_names;
    o.singularity_threshold = c.controller.singularity_threshold;
    released_ = InSection(source, "controller", [&] {
      return std::make_unique<JointSpaceController>(controller_model_, o, reference_);
    });
  } else {
    OperationalController::Options o;
    FeedbackInto(o);
    o.controlled = controlled_names;
    o.algorithm = c.controller.algorithm;
    o.singularity_threshold = c.controller.singularity_threshold;
    o.kinematic_threshold = c.controller.kinematic_threshold;
    if (c.controller.guard.policy == SingularityGuard::Policy::kStop) {
      InSection(source, "controller",
                [&] { c.controller.guard.ValidateAlternate(*coordinates_, controlled_names, r); });
      released_ = InSection(source, "controller", [&] {
        return std::make_unique<OperationalController>(controller_model_, *coordinates_, o,
                                                       reference_);
      });
    } else {
      const SingularityGuard::Options& g = c.controller.guard;
      released_ = InSection(source, "controller", [&] {
        return std::make_unique<SingularityGuard>(controller_model_, *coordinates_, o, reference_,
                                                  g);
      });
    }
  }

  // Brake schedule and the braked law.
  schedule = ParseBrakes(c, plant_model_, passive, source);
  bool any_braked_phase = false;
  for (const auto& ph : schedule.phases())
    any_braked_phase = any_braked_phase || (passive && (ph.engaged & passive) == passive);
  if (any_braked_phase) {
    BrakeEngagedController::Options o;
    FeedbackInto(o);
    o.kinematic_threshold = c.controller.kinematic_threshold;
    std::shared_ptr<const Reference> ref = reference_;
    if (!c.controller.braked_controlled.empty()) {
      o.controlled = c.controller.braked_controlled;
    } else if (!joint_space) {
      o.controlled = controlled_names;
    } else {
      // ψ contains locked joints: hold the active joints where they start.
      std::vector<std::shared_ptr<const ScalarProfile>> hold;
      for (int k = 0; k < r; ++k) {
        const int j = controller_model_.active_joints()[k];
        hold.push_back(std::make_shared<StepProfile>(q0[j], q0[j], 0.0));
      }
      ref = std::make_shared<Reference>(hold);
    }
    if (!o.controlled.empty() && !c.controller.braked_controlled.empty() && joint_space) {
      source.Fail(
          "controller.braked_controlled",
          "expected no braked_controlled for joint_space (the active joints hold), got a list");
    }
    braked_reference_ = ref;
    braked_ = InSection(source, "controller", [&] {
      return std::make_unique<BrakeEngagedController>(controller_model_, *coordinates_, o, ref);
    });
  } else if (!c.controller.braked_controlled.empty()) {
    // Not used without a fully braked phase, but a wrong name is still wrong.
    InSection(source, "controller", [&] {
      CoordinateIndices(*coordinates_, c.controller.braked_controlled, r, "braked_controlled");
    });
  }
}

void Experiment::BuildPlant(const ExperimentConfig& c, const SourceMap& source, const Vector& q0,
                            const Vector& qd0, const BrakeSchedule& schedule) {
  const int n = plant_model_.dof(), r = controller_model_.num_active();
  // Plant, sensors, actuator.
  PlantOptions po = c.plant.options;
  po.drive = c.actuator.dynamics;  // keys of the actuator section, realised by the plant
  InSection(source, "actuator", [&] { po.drive.Validate(plant_model_); });
  const JointMask engaged0 = schedule.EngagedAt(0.0);
  plant_ = InSection(source, "plant", [&] {
    return std::make_unique<Plant>(plant_model_, po, 0.0, q0, qd0, engaged0);
  });
  const SensorOptions& so = c.sensors;
  sensors_ =
      InSection(source, "sensors", [&] { return std::make_unique<Sensors>(n, so, c.sample_time); });
  const ActuatorOptions& ao = c.actuator.options;
  actuator_ = InSection(source, "actuator", [&] { return std::make_unique<Actuator>(n, ao); });

  LoopOptions lo;
  lo.sample_time = c.sample_time;
  lo.jitter = c.sample_jitter;
  lo.duration = c.duration;
  lo.delay_one_sample = c.actuator.delay;
  lo.seed = c.seed;
  LoopParts parts;
  parts.plant = plant_.get();
  parts.sensors = sensors_.get();
  parts.actuator = actuator_.get();
  parts.released = released_.get();
  parts.braked = braked_.get();
  parts.coordinates = coordinates_.get();
  parts.num_controlled = r;
  parts.brakes = schedule;
  brakes_ = schedule;
  ChainDescription chain = PlantChain(c, source);
  std::vector<EventConfig> events = c.events;
  std::stable_sort(events.begin(), events.end(),
                   [](const EventConfig& a, const EventConfig& b) { return a.time < b.time; });
  for (const EventConfig& ev : events) {
    chain.tip_mass += ev.mass;
    parts.events.push_back({ev.time, Model::FromDescription(chain),
                            "payload of " + NumberText(ev.mass) + " kg attached"});
  }
  if (adaptive_) {
    parts.on_sample = [this](int k, Recording& rec) {
      rec.series[series_estimate_].values.row(k) = adaptive_->estimate().transpose();
      rec.series[series_trace_].values(k, 0) = adaptive_->covariance_trace();
      rec.series[series_excitation_].values(k, 0) = adaptive_->excitation();
    };
  }
  loop_ =
      InSection(source, "", [&] { return std::make_unique<DigitalLoop>(lo, std::move(parts)); });
}

namespace {

// One sentence per switch of controlled coordinates that a singularity policy made, read from
// the recording (the law itself says nothing: it runs inside the control step).
std::string PolicyActions(const Recording& rec, const SingularityGuard::Options& guard) {
  std::string out;
  const int r = static_cast<int>(rec.ref_coordinate.cols());
  auto names = [&](int s) {
    std::string text;
    for (int k = 0; k < r; ++k)
      text += (k ? "," : "") + rec.coordinate_names[rec.ref_coordinate(s, k)];
    return text;
  };
  const std::string primary =
      rec.size && (rec.ref_coordinate.row(0).array() >= 0).all() ? names(0) : "";
  char buf[320];
  for (int s = 1; s < rec.size; ++s) {
    if ((rec.ref_coordinate.row(s).array() == rec.ref_coordinate.row(s - 1).array()).all() ||
        (rec.ref_coordinate.row(s).array() < 0).any() ||
        (rec.ref_coordinate.row(s - 1).array() < 0).any())
      continue;
    const std::string to = names(s), from = names(s - 1);
    const double measure = rec.singularity[s - 1];
    if (to == primary) {
      std::snprintf(buf, sizeof(buf),
                    "t = %.3f s: switched back from %s to %s (the primary measure rose above "
                    "return_threshold %g)",
                    rec.time[s], from.c_str(), to.c_str(), guard.return_threshold);
    } else {
      std::snprintf(buf, sizeof(buf),
                    "t = %.3f s: policy switch: controlling %s instead of %s (normalised measure "
                    "%.3g, acts below %g)",
                    rec.time[s], to.c_str(), from.c_str(), measure, guard.act_threshold);
    }
    out += (out.empty() ? "" : "; ") + std::string(buf);
  }
  return out;
}

}  // namespace

LoopResult Experiment::Run(Recording& recording, const std::function<void(double)>& progress) {
  if (adaptive_) {
    series_estimate_ = recording.AddSeries(kAdaptationEstimate, "SI, per name", adaptive_->names());
    series_trace_ = recording.AddSeries(kAdaptationTrace, "1 (normalised covariance or gain)");
    series_excitation_ = recording.AddSeries(kAdaptationExcitation, "N m");
  }
  LoopResult result = loop_->Run(recording, progress);
  // A switch policy changes the controlled coordinates; a plan (sequential point-to-point) does
  // too, as designed, and is not reported.
  const std::string actions = config_.controller.guard.policy == SingularityGuard::Policy::kSwitch
                                  ? PolicyActions(recording, config_.controller.guard)
                                  : "";
  if (!actions.empty())
    result.message = actions + (result.message.empty() ? "" : "; " + result.message);
  return result;
}

std::unique_ptr<Supervisor> Experiment::MakeSupervisor() {
  // The laws' reset state, as at the start of Run.
  released_->Reset();
  if (braked_) braked_->Reset();
  return std::make_unique<Supervisor>(plant_model_, brakes_, released_.get(), braked_.get());
}

Metrics MetricsOf(const Experiment& experiment, const Recording& recording) {
  const MetricsConfig& m = experiment.config().metrics;
  return ComputeMetrics(recording, experiment.controlled(), experiment.compensating(),
                        m.final_window, m.settling_band, experiment.adaptation());
}

}  // namespace passivearm::experiments
