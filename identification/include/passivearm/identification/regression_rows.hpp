// From a log to regression rows A π = b of the inverse dynamic model Y(q, q̇, q̈) θ = τ, with
// θ = offset + T π (a parametrisation), per recording segment and brake segment.
//
// Two ways to get rows (FilterOptions::method):
// - kParallel (default): the positions are smoothed only lightly (`position_cutoff`, well
//   above the signal band) and differentiated; the regressor row Y T and the torque are formed
//   sample by sample; then every column of A and b passes the same zero-phase low-pass at
//   `cutoff`. A filter is linear, so the filtered rows still satisfy A π = b exactly where the
//   unfiltered ones do: Coulomb steps and velocity reversals are smeared alike on both sides and
//   no row has to be thrown away. Noise above `cutoff` (differentiated encoder noise, torque
//   noise) is removed from both sides.
// - kPrefilter: positions and torques are filtered at `cutoff` first, then differentiated and
//   the regressor formed on the filtered signals (the earlier method; a Coulomb term evaluated on
//   the filtered velocity then misses the smearing of its step in the torque, hence the
//   reversal guard below).
//
// Alignment with the torque (IdentificationLog::timing):
// - held (a commanded torque, zero-order hold over [t_k, t_{k+1})): paired with the state at
//   the interval's midpoint, q_{k+½} = (q_k + q_{k+1}) / 2, q̇_{k+½} = (q_{k+1} - q_k) / T,
//   q̈_{k+½} = (q_{k+2} - q_{k+1} - q_k + q_{k-1}) / (2T²); that quotient averages the piecewise
//   constant accelerations of intervals k-1, k, k+1 with weights ¼, ½, ¼, so the torque is
//   averaged the same way, (τ_{k-1} + 2τ_k + τ_{k+1}) / 4. Pairing τ_k with a central difference
//   at t_k instead biases the fit by about 1%.
// - sampled (a measured torque, a sample of a continuous signal at t_k): paired with the state
//   at t_k by central differences, q̇_k = (q_{k+1} - q_{k-1}) / 2T,
//   q̈_k = (q_{k+1} - 2q_k + q_{k-1}) / T².
//
// Segments are maximal runs of one recording segment (IdentificationLog::segment) and one brake
// state, also split at gaps; `edge` rows at both ends of every segment are dropped (the
// filter's transient). While a brake holds a joint, that joint's row is unknown (the brake's
// torque): only the other rows are used there, with q̇ = q̈ = 0 on locked joints.
//
// Uneven sampling. The recorded timestamps are kept. An interval longer than `max_gap` times
// the segment's median interval splits it (the pieces are fitted jointly, not bridged). A piece
// whose intervals differ is put on a uniform grid u_j of its median interval T: positions by
// cubic (four-point Lagrange) interpolation; a held torque exactly, through its double integral
// G (piecewise quadratic): τ̄_j = (G(u_{j+2}) - G(u_{j+1}) - G(u_j) + G(u_{j-1})) / (2T²) is the
// torque averaged with the acceleration quotient's own kernel (on a uniform log the ¼ ½ ¼
// average); a sampled torque by linear interpolation.
//
// Corrections (optional, e.g. estimated by the fit): a delay d — the torque logged at t acted
// at t + d, so τ(t) is replaced by τ(t - d) — and a constant encoder offset per joint,
// q_true = q_logged - offset.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "passivearm/identification/log.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm::identification {

enum class RowMethod { kParallel, kPrefilter };
const char* ToString(RowMethod method);

struct FilterOptions {
  RowMethod method = RowMethod::kParallel;
  // Hz: the parallel low-pass on rows and torque (kParallel), or the low-pass on positions and
  // torques before differentiation (kPrefilter).
  double cutoff = 8.0;
  // Hz, kParallel only: positions are smoothed at this cut-off before differentiation, to keep
  // differentiated encoder noise out of the products of velocities; 0: not smoothed;
  // -1: 4 × cutoff (a second-order zero-phase low-pass there changes a signal at cutoff / 2 by
  // 2.4e-4 of its amplitude), or none where that is above 0.4 / T.
  double position_cutoff = -1.0;
  int edge = -1;         // samples dropped at segment ends; -1: 10 / (2π cutoff T)
  int decimate = 1;      // keep every k-th row (1: all)
  double max_gap = 3.0;  // an interval longer than this many median intervals splits the log
  // Rows of a joint whose friction model has a Coulomb term, within this many samples of one of
  // its velocity reversals, are left out. 0: none (the default; parallel filtering needs none);
  // -1: 6 / (2π cutoff T), about the pre-filter's smearing. Reported as RegressionRows::rejected.
  int reversal_guard = 0;
  void Validate(double sample_time) const;
};

struct SignalCorrections {
  double delay = 0.0;              // s, torque-to-position delay d
  Eigen::VectorXd encoder_offset;  // rad per joint (empty: none)
  // rad/s; > 0 replaces the model's Coulomb smoothing velocity v_s in the rows (a correction
  // of the model rather than of a signal, found the same way); 0: the model's.
  double coulomb_smoothing_velocity = 0.0;
};

// One state and torque sample, before any row is formed (kPrefilter: filtered signals).
struct RegressionSample {
  Vector q, qd, qdd, tau;
  JointMask locked = 0;
  // Joints whose velocity changes sign within the reversal guard (0 when the guard is off).
  JointMask near_reversal = 0;
  int log = 0;      // index of the log it came from
  int piece = 0;    // index of the segment (over all logs) it belongs to
  double time = 0;  // s, the time the state is taken at
};

// The stacked rows. `kind` is the joint index for a torque row and n + joint for the zero-torque
// row of a released passive joint. A/b are what the fit uses (filtered with kParallel);
// raw_A/raw_b the same rows before the parallel filter (equal to A/b with kPrefilter), for
// validation on the unfiltered torque.
struct RegressionRows {
  Eigen::MatrixXd A, raw_A;
  Eigen::VectorXd b, raw_b;
  std::vector<int> kind, log, piece;
  std::vector<double> time;
  int samples = 0;   // state samples the rows came from
  int rejected = 0;  // rows left out by the reversal guard
  int rows() const { return static_cast<int>(b.size()); }
};

// Zero-phase filtering of one signal (a column) with the options' cut-off at sample time T.
Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff, double sample_time);

std::vector<RegressionSample> BuildRegressionSamples(const Model& model,
                                                     const std::vector<IdentificationLog>& logs,
                                                     const FilterOptions& options,
                                                     const SignalCorrections& corrections = {});

// The rows of parametrisation `set` on the logs: the active joints' torque rows and, with
// `passive_rows`, the zero-torque rows of released passive joints. The model's structure (and
// its Coulomb shape) is used, not its θ.
RegressionRows BuildRegressionRows(const Model& model, const Parametrization& set,
                                   const std::vector<IdentificationLog>& logs,
                                   const FilterOptions& options,
                                   const SignalCorrections& corrections, bool passive_rows);

// The log's pieces between recording segments, brake switches and gaps, as [first, last]
// sample indices.
std::vector<std::pair<Eigen::Index, Eigen::Index>> LogSegments(const IdentificationLog& log,
                                                               double max_gap);

}  // namespace passivearm::identification
