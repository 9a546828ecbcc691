// Experiment configuration: one struct per YAML section, every field with its default. The
// loader (config_yaml.hpp) fills these strictly; the emitter writes the fully resolved config
// back, which is what a result file stores.
//
// Units are SI throughout: m, kg, s, rad, N m. docs/config.md documents every key.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "passivearm/model/chain_description.hpp"

namespace passivearm::experiments {

// robot: and controller.model: a preset or a full link list.
struct RobotConfig {
  std::string preset = "paper_arm";  // "paper_arm", or "custom" when links are given
  ChainDescription chain = PaperArm();
  // A model file (as written by `passivearm fit`) replaces the whole section when given.
  std::string model_file;
};

// plant: how the simulated arm differs from the robot description, and how it is integrated.
struct PlantConfig {
  std::string integrator = "cvode_adams";  // cvode_adams | cvode_bdf | arkode_erk | rk4
  // Defaults meet 1e-8 rad over a 10 s Fig. 5a run against CVODE at rtol 1e-12, atol 1e-14
  // with cold restarts (CVODE restarts every sample, so it needs tight tolerances).
  double rtol = 1e-12;
  double atol = 1e-12;
  double fixed_step = 0.0;            // arkode_erk only; 0 = adaptive
  double initial_step = 0.0;          // s, first step after each restart; 0 = estimate
  std::string restart = "continued";  // cvode_*: continued | cold (IntegratorOptions::restart)
  std::string brake_engage = "lock";  // lock | torque
  double brake_torque = 10.0;         // N m, brake_engage: torque
  bool track_energy = false;          // integrate the friction loss (energy balance)
  double tip_mass = 0.0;              // kg of payload on the plant only
  // Scale factors on the robot's parameters, by name: mass<i>, inertia<i> (about the centre of
  // mass), rotor<i>, viscous<i>, coulomb<i> (joints and links from 1).
  std::map<std::string, double> scale;
  std::vector<double> coulomb;  // N m of unmodelled Coulomb friction per joint
};

struct FeedbackConfig {
  double pole = 10.0;
  std::vector<double> kp, kv, ki;
  double integral_limit = 1e300;  // effectively unbounded
  std::vector<double> torque_limit;
};

// controller.type: point_to_point (paper §2.2): the goal and the length of each period.
struct PointToPointConfig {
  std::vector<double> goal;  // joint angles; or goal_tip + goal_elbow (2-link arms)
  std::vector<double> goal_tip;
  std::string goal_elbow = "positive";
  double accelerate_time = 0.2;  // s, period (i), brakes on
  double start_velocity = 0.5;   // rad/s of the compensating active joints after period (i)
  double passive_time = 1.0;     // s, period (ii) (per passive joint when sequential)
  double active_time = 1.0;      // s, period (iii), brakes on
  bool sequential = false;       // release the brakes one at a time
  double settle_fraction = 0.3;  // share of periods ii and iii holding the goal before locking
};

// Online adaptation of the law's model (adaptive/): `controller.adaptation`.
struct AdaptationConfig {
  std::string estimator = "none";       // none (no section) | rls | gradient | off (update skipped)
  std::string set = "rod";              // rod (the paper's physical set) | standard
  std::vector<std::string> parameters;  // the adapted entries (required unless none)
  double filter_bandwidth = 20.0;       // rad/s
  double settle = 6.0;                  // rows valid from settle / bandwidth after a restart
  double forgetting = 0.998;            // rls
  double initial_covariance = 1e5;      // rls, normalised
  double max_trace = 0.0;               // rls, 0: the initial trace
  double min_trace = 1e-6;              // rls, per parameter
  double gain = 20.0;                   // gradient, 1/s
  double normalization = 1e-4;          // gradient, N m^2
  double excitation_threshold = 0.01;   // N m
  bool passive_rows = true;
  std::map<std::string, double> lower, upper;  // bounds (defaults: 0 / none)
  bool enabled() const { return estimator != "none"; }
};

struct ControllerConfig {
  // operational | joint_space | point_to_point | excitation
  std::string type = "operational";
  std::optional<RobotConfig> model;             // the model of eq. 14; defaults to the robot
  std::vector<std::string> coordinates;         // p; empty: x, y (, theta, q1, ...)
  std::vector<std::string> controlled = {"y"};  // y (operational) or ψ (joint_space)
  FeedbackConfig feedback;
  double singularity_threshold = 1e-3;
  double kinematic_threshold = 1e-6;
  // The law while every brake is engaged: computed torque on these coordinates (default: the
  // same as `controlled`).
  std::vector<std::string> braked_controlled;
  PointToPointConfig ptp;  // type: point_to_point only
  // Operational control near dynamic singularities (singularity_guard.hpp).
  std::string singularity_policy = "stop";  // stop | switch | brake
  std::vector<std::string> alternate;       // coordinates after a switch (default: the others)
  double act_threshold = 0.05;              // measure below which the policy acts
  double return_threshold = 0.15;           // measure above which a switch is undone
  double replan_time = 0.5;                 // s
  bool predict = true;                      // simulate the model first and warn
  // type: excitation (identification logs): open-loop multi-sine torque.
  std::vector<double> excitation_amplitude = {1.0};
  std::vector<double> excitation_frequencies = {0.3, 0.7, 1.3, 2.1, 3.4};
  AdaptationConfig adaptation;
};

struct SensorConfig {
  std::vector<double> encoder_counts;  // counts/rev per joint, 0 = ideal
  std::vector<double> position_noise;  // rad
  std::string velocity = "ideal";      // ideal | filtered_difference
  double velocity_cutoff = 50.0;       // Hz
  std::vector<double> velocity_noise;  // rad/s (ideal velocity only)
};

struct ActuatorConfig {
  std::vector<double> torque_limit;  // N m
  double quantization = 0.0;         // N m
  std::vector<double> noise;         // N m
  bool delay = false;                // one-sample computation delay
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
  double final_window = 0.5;    // s, window of the steady-state error and drift
  double settling_band = 1e-3;  // |y_d - y| band of the settling time (coordinate unit)
};

struct ExperimentConfig {
  std::string name;
  std::string description;
  RobotConfig robot;
  PlantConfig plant;
  ControllerConfig controller;
  SensorConfig sensors;
  ActuatorConfig actuator;
  std::vector<ProfileConfig> reference;
  InitialConfig initial;
  std::vector<BrakePhaseConfig> brakes;
  std::vector<EventConfig> events;
  double sample_time = 0.002;
  double sample_jitter = 0.0;  // s, controller timing jitter (LoopOptions::jitter)
  double duration = 3.0;
  std::uint64_t seed = 1;
  MetricsConfig metrics;
};

}  // namespace passivearm::experiments
