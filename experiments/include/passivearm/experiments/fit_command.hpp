// `passivearm fit`: equation-error identification from logs (identification/equation_error.hpp),
// with its HDF5 result and a model YAML that an experiment config can name as
// controller.model: {model_file: ...}.
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <string>
#include <vector>

#include "passivearm/experiments/config.hpp"

namespace passivearm::experiments {

struct FitCommand {
  std::vector<std::string> logs;  // HDF5 logs (passivearm/1 layout)
  std::string model;              // experiment config or model YAML: geometry and fixed values
  // "base": the standard set, its identifiable combinations fitted (the default: it works on
  // every model); or rod-set names (m1,m2,D1,JM,...).
  std::string params = "base";
  std::vector<std::string> fix;     // NAME=VALUE
  std::vector<std::string> prior;   // NAME=MEAN+-STD
  std::string output = "out/fit";   // writes OUTPUT.h5 and OUTPUT.yaml
  std::string method = "equation";  // equation | output (output error, started from equation)
  double cutoff = 8.0;              // Hz, zero-phase low-pass (parallel filter)
  std::string rows = "parallel";    // parallel | prefilter (identification/regression_rows.hpp)
  double position_cutoff = -1.0;    // Hz, smoothing before differentiation; -1 4 x cutoff
  int reversal_guard = 0;           // samples around velocity reversals left out; 0 none
  std::string torque = "auto";      // auto | commanded | measured
  double max_gap = 3.0;             // an interval > max_gap median intervals splits a log
  bool torque_offset = false;       // fit a constant torque offset per active joint
  bool estimate_delay = false;      // estimate the torque-to-position delay
  bool estimate_coulomb_smoothing = false;  // also fit the Coulomb smoothing velocity v_s
  // Row weights: residual (each row kind by its residual level), none, or cv (whichever of the
  // two predicts each recording better from the others, identification's
  // cross_validate_weighting).
  std::string weighting = "residual";
  std::string encoder_offset;         // joints whose encoder offset is estimated ("q1,q2")
  std::vector<double> gear_ratio;     // per joint: also report J_M / N² (motor-side rotor inertia)
  std::vector<std::string> validate;  // held-back logs: torque prediction on them
  double holdout = 0.0;               // hold back this final share of every fitted log
  bool overwrite = false;
  // Also draw OUTPUT.png (experiments/python/plot.py with Debian's /usr/bin/python3): the
  // held-out torque measured and predicted, the residuals, the estimates with ±2σ.
  bool plot = false;
  // Standard set: if the free estimate is not physically consistent, fit again keeping every
  // fitted link inertia at least (mx^2 + my^2) / m (EquationErrorOptions::physical).
  bool physical = false;
  bool allow_large = false;  // lift the kMaxFitMemory limit
};

// The regression's memory (rows of the regressor and the torque, their filtered copies, the
// solver's workspace), estimated from the samples before any row is made: `samples` over the
// fitted logs, n joints, p parameters; output error adds each window's state and Jacobian.
double FitMemoryEstimate(long long samples, int n, int p, bool output_error);
inline constexpr double kMaxFitMemory = 4.0 * 1024 * 1024 * 1024;  // 4 GiB
// The fit's wall time, estimated from bench_fit's rates (five real recordings: equation error
// 8.6 µs a sample, output error 1.9 ms a sample on 2 joints), times (n / 2)²; an order of
// magnitude.
double FitSecondsEstimate(long long samples, int n, bool output_error);
inline constexpr double kMaxFitSeconds = 3600.0;
// Throws InvalidInput("logs", ...) above kMaxFitMemory or kMaxFitSeconds unless `allow_large`.
void CheckFitSize(long long samples, int n, int p, bool output_error, bool allow_large);

// The robot with the values of a rod-set vector π (masses, rotor inertias, viscous and Coulomb
// friction, tip mass); inertias given explicitly scale with their link's mass.
RobotConfig WithRodParameters(const RobotConfig& robot, const Eigen::VectorXd& full);

// A model file (`model:` plus a comment header), as `fit` writes it, usable as
// controller.model: {model_file: ...}.
std::string ModelFileText(const RobotConfig& robot, const std::string& header);

// Returns the exit status: 0 fitted; 1 the solver failed or stopped before convergence (the
// result file is written with that status); 2 bad input, an existing output without
// --overwrite (checked before any work), or rod-set parameters the data cannot separate (the
// report says which combinations can be identified and asks for --fix or --prior). With `base`,
// entries the data cannot separate keep the starting model's values, said so in the model file.
int RunFitCommand(const FitCommand& command, std::ostream& out, std::ostream& err);

}  // namespace passivearm::experiments
