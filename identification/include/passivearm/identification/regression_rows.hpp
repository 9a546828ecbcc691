// From a log to regression rows: zero-phase low-pass filtering and differentiation, per brake
// segment, aligned with the zero-order-hold torque.
//
// Filter: a second-order Butterworth low-pass run forward and backward (zero phase, fourth-order
// magnitude), with the ends padded by odd reflection. Positions and torques pass the same
// filter, so the equation stays consistent. Alignment: τ_k is held over [t_k, t_{k+1}), so it is
// paired with the state at the interval's midpoint, q_{k+½} = (q_k + q_{k+1}) / 2,
// q̇_{k+½} = (q_{k+1} - q_k) / T, q̈_{k+½} = (q_{k+2} - q_{k+1} - q_k + q_{k-1}) / (2T²);
// that quotient averages the (piecewise constant) accelerations of intervals k-1, k, k+1 with
// weights ¼, ½, ¼, so the torque is averaged the same way, (τ_{k-1} + 2τ_k + τ_{k+1}) / 4.
// Pairing τ_k with a central difference at t_k instead biases the fit by about 1%.
// Segments are maximal runs of one brake state; `edge` samples at both ends of every segment
// are dropped (the filter's transient after the jump in velocity at a brake switch). While a brake
// holds a joint, that joint's row is unknown (the brake's torque): only the active rows are used
// there, with q̇ = q̈ = 0 on locked joints.
#pragma once

#include <vector>

#include "passivearm/dynamics.hpp"
#include "passivearm/identification/log.hpp"
#include "passivearm/model.hpp"

namespace passivearm::identification {

struct FilterOptions {
  double cutoff = 8.0;  // Hz, low-pass cut-off
  int edge = -1;        // samples dropped at segment ends; -1: 10 / (2π cutoff T)
  int decimate = 1;     // keep every k-th row (1: all)
  void Validate(double sample_time) const;
};

struct RegressionSample {
  Vector q, qd, qdd, tau;
  JointMask locked = 0;
  int log = 0;      // index of the log it came from
  double time = 0;  // s, midpoint time
};

// Zero-phase filtering of one signal (a column) with the options' cut-off at sample time T.
Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff, double sample_time);

std::vector<RegressionSample> BuildRegressionSamples(const Model& model,
                                                     const std::vector<IdentificationLog>& logs,
                                                     const FilterOptions& options);

}  // namespace passivearm::identification
