// `passivearm fit`: equation-error identification from logs (identification/equation_error.hpp),
// with its HDF5 result and a model YAML that an experiment config can name as
// controller.model: {model_file: ...}.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "passivearm/experiments/config.hpp"

namespace passivearm::experiments {

struct FitCommand {
  std::vector<std::string> logs;       // HDF5 logs (passivearm/1 layout)
  std::string model;                   // experiment config or model YAML: geometry and fixed values
  std::string params = "m1,m2,D1,JM";  // rod-set names, or "base" (standard set, base combinations)
  std::vector<std::string> fix;        // NAME=VALUE
  std::vector<std::string> prior;      // NAME=MEAN+-STD
  std::string output = "out/fit";      // writes OUTPUT.h5 and OUTPUT.yaml
  std::string method = "equation";     // equation | output (output error, started from equation)
  double cutoff = 8.0;                 // Hz, zero-phase low-pass
  double max_gap = 3.0;                // an interval > max_gap median intervals splits a log
  bool torque_offset = false;          // fit a constant torque offset per active joint
  bool estimate_delay = false;         // estimate the torque-to-position delay
  std::string encoder_offset;          // joints whose encoder offset is estimated ("q1,q2")
  std::vector<double> gear_ratio;     // per joint: also report J_M / N² (motor-side rotor inertia)
  std::vector<std::string> validate;  // held-back logs: torque prediction on them
  double holdout = 0.0;               // hold back this final share of every fitted log
  bool overwrite = false;
};

// The robot with the values of a rod-set vector π (masses, rotor inertias, viscous and Coulomb
// friction, tip mass); inertias given explicitly scale with their link's mass.
RobotConfig WithRodParameters(const RobotConfig& robot, const Eigen::VectorXd& full);

// A model file (`model:` plus a comment header), as `fit` writes it, usable as
// controller.model: {model_file: ...}.
std::string ModelFileText(const RobotConfig& robot, const std::string& header);

// Returns the exit status: 0 fitted; 2 bad input, or parameters that the data cannot separate
// (the report says which combinations can be identified and asks for --fix or --prior).
int RunFitCommand(const FitCommand& command);

}  // namespace passivearm::experiments
