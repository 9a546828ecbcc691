// Experiment configuration: one struct per YAML section. A section that is a core Options
// struct is that struct (its Serialize() names the keys, its in-class initialisers are the
// defaults); a config field that feeds one core field takes that field's default by reference
// (`= LoopOptions{}.sample_time`), so no default is written twice. The loader
// (io/config_yaml.hpp) fills these strictly; the emitter writes the fully resolved config back,
// which is what a result file stores.
//
// Units are SI throughout: m, kg, s, rad, N m. docs/config.md documents every key.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "passivearm/adaptive/adaptive_controller.hpp"
#include "passivearm/adaptive/filtered_regression.hpp"
#include "passivearm/adaptive/gradient_estimator.hpp"
#include "passivearm/adaptive/recursive_least_squares.hpp"
#include "passivearm/control/excitation.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/control/point_to_point.hpp"
#include "passivearm/control/singularity_guard.hpp"
#include "passivearm/model/chain_description.hpp"
#include "passivearm/sim/actuator.hpp"
#include "passivearm/sim/digital_loop.hpp"
#include "passivearm/sim/plant.hpp"
#include "passivearm/sim/sensors.hpp"

namespace passivearm::experiments {

// robot: and controller.model: a preset or a full link list.
struct RobotConfig {
  std::string preset = "paper_arm";  // "paper_arm", or "custom" when links are given
  ChainDescription chain = PaperArm();
  // A model file (as written by `passivearm fit`) replaces the whole section when given.
  std::string model_file;
};

// plant: how the simulated arm is integrated (PlantOptions, with its integrator), and how it
// differs from the robot description.
struct PlantConfig {
  PlantOptions options;   // integrator, rtol, atol, ..., brake_engage, brake_torque, track_energy
  double tip_mass = 0.0;  // kg of payload on the plant only
  // Scale factors on the robot's parameters, by name: mass<i>, inertia<i> (about the centre of
  // mass), rotor<i>, viscous<i>, coulomb<i> (joints and links from 1).
  std::map<std::string, double> scale;
  std::vector<double> coulomb;  // N m of unmodelled Coulomb friction per joint
  // Unmodelled stiction by joint name (q1, ...): the plant's joint sticks (LuGre,
  // chain_description.hpp) with its coulomb (robot + plant.coulomb) as the sliding level.
  std::map<std::string, StictionDescription> stiction;
};

// controller.type: point_to_point (paper §2.2): the goal and the length of each period.
struct PointToPointConfig {
  std::vector<double> goal;  // joint angles; or goal_tip + goal_elbow (2-link arms)
  std::vector<double> goal_tip;
  std::string goal_elbow = "positive";
  // Periods (i) with brakes on, (ii) per passive joint, (iii) with brakes on (s), the speed of
  // the compensating active joints after (i) (rad/s), one brake at a time, and the share of
  // (ii) and (iii) holding the goal before locking: PointToPointController::Options.
  double accelerate_time = PointToPointController::Options{}.accelerate_time;
  double start_velocity = PointToPointController::Options{}.start_velocity;
  double passive_time = PointToPointController::Options{}.passive_time;
  double active_time = PointToPointController::Options{}.active_time;
  bool sequential = PointToPointController::Options{}.sequential;
  double settle_fraction = PointToPointController::Options{}.settle_fraction;
};

// Online adaptation of the law's model (adaptive/): `controller.adaptation`.
struct AdaptationConfig {
  std::string estimator = "none";       // none (no section) | rls | gradient | off (update skipped)
  std::string set = "rod";              // rod (the paper's physical set) | standard
  std::vector<std::string> parameters;  // the adapted entries (required unless none)
  // The filter (rad/s, rows valid from settle / bandwidth after a restart), RLS, gradient law
  // and the excitation gate (N m, both estimators): the adaptive module's Options.
  double filter_bandwidth = adaptive::FilteredRegression::Options{}.bandwidth;
  double settle = adaptive::FilteredRegression::Options{}.settle;
  double forgetting = adaptive::RecursiveLeastSquares::Options{}.forgetting;
  double initial_covariance = adaptive::RecursiveLeastSquares::Options{}.initial_covariance;
  double max_trace = adaptive::RecursiveLeastSquares::Options{}.max_trace;
  double min_trace = adaptive::RecursiveLeastSquares::Options{}.min_trace;
  double gain = adaptive::GradientEstimator::Options{}.gain;
  double normalization = adaptive::GradientEstimator::Options{}.normalization;
  double excitation_threshold = adaptive::RecursiveLeastSquares::Options{}.excitation_threshold;
  bool passive_rows = adaptive::AdaptiveController::Options{}.passive_rows;
  std::map<std::string, double> lower, upper;  // bounds (defaults: 0 / none)
  bool enabled() const { return estimator != "none"; }
};

// The experiment runs no guard unless asked (singularity_policy: stop); SingularityGuard's own
// default, for a guard that is built, is switch.
inline SingularityGuard::Options NoGuard() {
  SingularityGuard::Options o;
  o.policy = SingularityGuard::Policy::kStop;
  return o;
}

struct ControllerConfig {
  // operational | joint_space | point_to_point | excitation
  std::string type = "operational";
  std::optional<RobotConfig> model;             // the model of eq. 14; defaults to the robot
  std::vector<std::string> coordinates;         // p; empty: x, y (, theta, q1, ...)
  std::vector<std::string> controlled = {"y"};  // y (operational) or ψ (joint_space)
  FeedbackOptions feedback;                     // pole, kp, kv, ki, integral_limit, torque_limit
  // How the operational law computes eq. 14: dense (the paper's form) or recursive (O(n)).
  OperationalAlgorithm algorithm = OperationalController::Options{}.algorithm;
  double singularity_threshold = OperationalController::Options{}.singularity_threshold;
  double kinematic_threshold = OperationalController::Options{}.kinematic_threshold;
  // The law while every brake is engaged: computed torque on these coordinates (default: the
  // same as `controlled`).
  std::vector<std::string> braked_controlled;
  PointToPointConfig ptp;  // type: point_to_point only
  // Operational control near dynamic singularities (singularity_guard.hpp): singularity_policy,
  // alternate, act_threshold, return_threshold, replan_time.
  SingularityGuard::Options guard = NoGuard();
  bool predict = true;  // simulate the model first and warn
  // type: excitation (identification logs): open-loop multi-sine torque.
  ExcitationController::Options excitation;
  AdaptationConfig adaptation;
};

// actuator: the drive (ActuatorOptions) and the loop's one-sample computation delay.
struct ActuatorConfig {
  ActuatorOptions options;  // torque_limit, quantization, noise
  DriveDynamics dynamics;   // ripple*, current_bandwidth, gear_* and backlash (plant.hpp)
  bool delay = LoopOptions{}.delay_one_sample;
};

// One profile per controlled coordinate. A value given as the string "start" is the
// coordinate's value in the initial state.
struct ProfileConfig {
  std::string type = "step";      // step | trapezoidal | piecewise_linear | polynomial | sinusoid
  double amplitude = 0.0;         // sinusoid: peak-to-peak, from the start value
  double frequency = 0.5;         // sinusoid, Hz
  std::optional<double> start;    // none = the initial value ("start")
  double goal = 0.0;              // step: final value
  double time = 0.0;              // step time / start of motion, s
  double end_time = 1.0;          // polynomial
  double max_velocity = 0.1;      // trapezoidal
  double max_acceleration = 1.0;  // trapezoidal
  std::vector<std::pair<double, double>> points;  // piecewise_linear: (t, value)
  bool relative = false;  // piecewise_linear: values are offsets from the start value
};

struct InitialConfig {
  std::vector<double> q;           // joint angles; or tip + elbow
  std::vector<double> qd;          // default zeros
  std::vector<double> tip;         // [x, y] for a 2-link arm
  std::string elbow = "positive";  // sign of ψ for tip
};

struct BrakePhaseConfig {
  double time = 0.0;
  std::vector<std::string> engaged;  // joint names (q2, ...)
};

struct EventConfig {
  double time = 0.0;
  std::string type = "attach_payload";
  double mass = 0.0;  // kg added at the tip
};

struct MetricsConfig {
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("final_window", &final_window);
    a->Visit("settling_band", &settling_band);
  }
  double final_window = 0.5;    // s, window of the steady-state error and drift
  double settling_band = 1e-3;  // |y_d - y| band of the settling time (coordinate unit)
};

// Names that become file names (an experiment's, a sweep's): 1 to 100 letters, digits, '_',
// '-' or '.', not starting with '.' (so no hidden file, no '..', no control or bidi characters).
inline bool IsSafeName(const std::string& name) {
  if (name.empty() || name.size() > 100 || name[0] == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}
inline constexpr const char* kSafeNameRule =
    "1 to 100 letters, digits, _, - or ., not starting with .";

struct ExperimentConfig {
  std::string name;
  std::string description;
  RobotConfig robot;
  PlantConfig plant;
  ControllerConfig controller;
  SensorOptions sensors;
  ActuatorConfig actuator;
  std::vector<ProfileConfig> reference;
  InitialConfig initial;
  std::vector<BrakePhaseConfig> brakes;
  std::vector<EventConfig> events;
  double sample_time = LoopOptions{}.sample_time;  // s
  double sample_jitter = LoopOptions{}.jitter;     // s, controller timing jitter
  double duration = LoopOptions{}.duration;        // s
  std::uint64_t seed = LoopOptions{}.seed;
  MetricsConfig metrics;
};

}  // namespace passivearm::experiments
