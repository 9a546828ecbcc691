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
//
// Uneven sampling. Real controllers are not exactly periodic: the recorded timestamps are kept,
// and torque τ_k is held over [t_k, t_{k+1}) whatever its length. An interval longer than
// `max_gap` times the log's median interval splits the log (the pieces are fitted jointly, not
// bridged). A piece whose intervals differ is put on a uniform grid u_j of its median interval T:
// positions by cubic (four-point Lagrange) interpolation, and the torque exactly, through its
// double integral G (piecewise quadratic for a held signal): the acceleration quotient above is
// the second difference of q, and the same second difference of G,
// τ̄_j = (G(u_{j+2}) - G(u_{j+1}) - G(u_j) + G(u_{j-1})) / (2T²), is the torque averaged with the
// quotient's own kernel. On a uniform log that is the ¼ ½ ¼ average, so both cases agree.
//
// Coulomb friction: see RegressionSample::near_reversal.
//
// Corrections (optional, e.g. estimated by the fit): a measurement delay d — the torque logged at
// t acted at t + d, so τ(t) is replaced by τ(t - d) — and a constant encoder offset per joint,
// q_true = q_logged - offset.
#pragma once

#include <vector>

#include "passivearm/dynamics.hpp"
#include "passivearm/identification/log.hpp"
#include "passivearm/model.hpp"

namespace passivearm::identification {

struct FilterOptions {
  double cutoff = 8.0;   // Hz, low-pass cut-off
  int edge = -1;         // samples dropped at segment ends; -1: 10 / (2π cutoff T)
  int decimate = 1;      // keep every k-th row (1: all)
  double max_gap = 3.0;  // an interval longer than this many median intervals splits the log
  // Samples within this many samples of a velocity reversal of a joint are marked (see
  // RegressionSample::near_reversal); -1: 6 / (2π cutoff T), about the filter's smearing.
  int reversal_guard = -1;
  void Validate(double sample_time) const;
};

struct SignalCorrections {
  double delay = 0.0;              // s, torque-to-position delay d
  Eigen::VectorXd encoder_offset;  // rad per joint (empty: none)
};

struct RegressionSample {
  Vector q, qd, qdd, tau;
  JointMask locked = 0;
  // Joints whose velocity changes sign within reversal_guard samples. Coulomb friction jumps
  // there, and the filter smears the jump in the torque but not in C sign(q̇) evaluated on the
  // filtered velocity: a fit with Coulomb friction leaves those joints' rows out.
  JointMask near_reversal = 0;
  int log = 0;      // index of the log it came from
  double time = 0;  // s, midpoint time
};

// Zero-phase filtering of one signal (a column) with the options' cut-off at sample time T.
Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff, double sample_time);

std::vector<RegressionSample> BuildRegressionSamples(const Model& model,
                                                     const std::vector<IdentificationLog>& logs,
                                                     const FilterOptions& options,
                                                     const SignalCorrections& corrections = {});

// The log's pieces between brake switches and gaps, as [first, last] sample indices.
std::vector<std::pair<Eigen::Index, Eigen::Index>> LogSegments(const IdentificationLog& log,
                                                               double max_gap);

}  // namespace passivearm::identification
