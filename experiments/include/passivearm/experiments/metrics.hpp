// Summary metrics of a run (docs/results.md gives the definitions with their units).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "passivearm/model/types.hpp"
#include "passivearm/sim/recording.hpp"

namespace passivearm::experiments {

// One interval of a run in which the same coordinates are controlled (a singularity policy's
// switch starts a new one).
struct PhaseMetrics {
  double start = 0.0, end = 0.0;        // s, first and last sample of the phase
  std::vector<std::string> controlled;  // the coordinates the reference columns drive here
  Eigen::VectorXd rms_error;            // per column: sqrt(mean (y_d - y_true)^2) in the phase
  Eigen::VectorXd final_error;          // per column: mean |y_d - y_true| over the phase's last
                                        // min(final_window, phase length)
};

struct Metrics {
  double final_window = 0.5;    // s
  double settling_band = 1e-3;  // coordinate unit
  // The coordinates controlled at the end of the run (after any switch) and the others; the
  // per-coordinate metrics below refer to these.
  std::vector<std::string> controlled, compensating, joints;
  // Per controlled coordinate: mean |y_d - y| over the final window, from the measured and from
  // the true coordinate.
  Eigen::VectorXd steady_state_error_measured, steady_state_error_true;
  // Per controlled coordinate: sqrt(mean (y_d - y_true)^2) over the whole run.
  Eigen::VectorXd rms_tracking_error;
  // Per controlled coordinate: first time after which |y_d - y_true| stays within the band;
  // NaN if it never settles.
  Eigen::VectorXd settling_time;
  // Per controlled coordinate, for a step (the final reference differs from where the last
  // phase starts by more than settling_band): how far the coordinate went past the final
  // reference, max(0, max sign(step) (y - y_d,end)), in its unit; NaN when not a step.
  Eigen::VectorXd overshoot;
  // Per joint: max |τ| commanded, and max |τ| that acted on the plant (after delay, limits,
  // quantisation, noise; the commanded one may exceed the drive's limit).
  Eigen::VectorXd max_abs_torque, max_abs_torque_applied;
  // Every phase, in time order (one when no switch happened).
  std::vector<PhaseMetrics> phases;
  // Per compensating coordinate: least-squares slope of the true coordinate over the final
  // window (unit/s).
  Eigen::VectorXd drift_velocity;
  // With online adaptation (else NaN): the first time, not before the plant's last event, after
  // which every adapted entry stays within 5% of the plant's value to the end of the run; and
  // the largest relative error of the entries at the end.
  double adaptation_time_to_5_percent = NAN;
  double adaptation_final_error = NAN;
};

// What an adaptive run is judged against: the adapted entries' names, the plant's values of
// them after its last event, and that event's time (0 without events).
struct AdaptationTruth {
  std::vector<std::string> names;
  Eigen::VectorXd values;
  double from = 0.0;
};
// The series an adaptive run adds to its Recording.
inline constexpr const char* kAdaptationEstimate = "/adaptation/theta";  // N x p, SI per name
inline constexpr const char* kAdaptationTrace = "/adaptation/p_trace";   // N
inline constexpr const char* kAdaptationExcitation = "/adaptation/excitation";  // N, N m

// `adaptation`: with online adaptation, what the estimate (the kAdaptationEstimate series) is
// judged against; without it (no names), the adaptation metrics stay NaN.
Metrics ComputeMetrics(const Recording& rec, const IndexList& controlled,
                       const IndexList& compensating, double final_window, double settling_band,
                       const AdaptationTruth& adaptation = {});

// The mean and the sample standard deviation (n − 1; 0 for one value) of a metric over runs.
// Values that are all equal give that value and exactly 0, where the plain formula left rounding
// noise ("25 ± 3.6e-15" for a torque at its limit in every run); others the corrected two-pass
// formula, which takes out the error of the rounded mean.
struct SampleStatistics {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = 0.0;
};
SampleStatistics MeanAndSd(const std::vector<double>& values);

// A short human-readable summary, one line per coordinate.
std::string FormatMetrics(const Metrics& m);

// The unit of an operational coordinate by its name (x, y: m; theta, q1..: rad), of its rate or
// of its acceleration.
std::string CoordinateUnit(const std::string& name, bool rate = false, bool accel = false);

}  // namespace passivearm::experiments
