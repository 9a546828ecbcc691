// Equation-error identification (inverse dynamic model) on Ceres: the torque rows
// Y(q, q̇, q̈) θ = τ of every active joint, and the zero-torque rows of every released passive
// joint, solved for the free entries of a parametrisation (θ = offset + T π), with bounds that
// keep masses, inertias and friction non-negative, optional Gaussian priors, and weighted least
// squares (each row kind scaled by its residual standard deviation from a first pass).
//
// Identifiability comes first: the stacked regressor of the free entries is reduced by QR with
// column pivoting (base_parameters.hpp). Where free entries are not separately identifiable and
// no prior separates them, the fit reports the identifiable combinations with their values and
// standard deviations, status kNotIdentifiable, and no estimate of the split.
//
// Beyond θ: a constant torque offset per active joint (extra unknowns "tau0_1", ... with a
// column of ones on that joint's rows: a current sensor's or amplifier's bias), and, optionally,
// the nonlinear corrections of regression_rows.hpp — a delay between torque and position and
// constant encoder offsets — estimated by variable projection: Ceres minimises over the
// corrections the residual of the linear fit solved inside (numeric central differences), then
// the linear fit runs once more with the corrections found. An encoder offset is only
// identifiable where the parametrisation fixes the direction of the first moments (the rod set):
// in the standard set an offset of joint 1 or 2 is a rotation of (mx, my), and the fit reports
// the corrections' Jacobian as rank deficient.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "passivearm/identification/regression_rows.hpp"
#include "passivearm/model/base_parameters.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm::identification {

struct EquationErrorOptions {
  std::vector<std::string> free;                            // entries of the parametrisation to fit
  std::map<std::string, std::pair<double, double>> priors;  // name -> (mean, std)
  bool weighted = true;  // weighted least squares (by each row kind's residual level)
  // Choose `weighted` by cross-validation over the logs' segments (recordings): each segment's
  // torque is predicted by the same fit on all the others, with and without the weights, and
  // the choice whose filtered NRMS² summed over segments and joints is smaller is fitted on
  // everything. Needs at least 2 segments; costs 2 fits per segment more.
  bool cross_validate_weighting = false;
  bool passive_rows = true;  // use the zero-torque rows
  // Standard set only: every link whose inertia I_i is fitted keeps I_i >= (mx_i² + my_i²) / m_i
  // (a non-negative inertia about its centre of mass), by fitting the slack
  // I_i - (mx_i² + my_i²) / m_i >= 0 instead of I_i. Masses, rotor inertias and friction are
  // >= 0 with or without it.
  bool physical = false;
  FilterOptions filter;
  int max_lag = 200;           // samples, for the residual autocorrelation behind the std inflation
  bool torque_offset = false;  // a constant torque offset per active joint ("tau0_<joint>")
  // Known corrections; with the estimate_* options, the starting point of their estimate.
  SignalCorrections corrections;
  bool estimate_delay = false;               // estimate the torque-to-position delay
  double max_delay = 0.02;                   // s, |delay| bound when estimated
  std::vector<int> estimate_encoder_offset;  // joints (0-based) whose encoder offset is estimated
  // Also estimate the Coulomb smoothing velocity v_s (on log v_s, within [1e-4, 10] rad/s),
  // starting from corrections.coulomb_smoothing_velocity or else the model's.
  bool estimate_coulomb_smoothing = false;
  void Validate() const;
};

// The corrections' names ("delay", "offset_q1", ...) and values after a fit.
struct CorrectionEstimate {
  std::vector<std::string> names;
  Eigen::VectorXd value, stddev;  // s, rad or rad/s
  bool identifiable = true;       // the corrections' Jacobian has full rank
};

// kNoConvergence: the solver stopped at its iteration limit; the estimate is not a minimum.
enum class FitStatus { kOk, kNotIdentifiable, kSolverFailure, kNoConvergence };
const char* ToString(FitStatus status);

// Whether the entries with a prior pin every direction the data cannot see (`report`'s null
// space): a prior on any entry of a dependent group separates it, whichever entry the reduction
// happened to call dependent.
bool PriorsResolve(const BaseParameterReport& report,
                   const std::map<std::string, std::pair<double, double>>& priors);

// For a fit whose free entries the data cannot all separate: the fewest entries whose values,
// kept from the starting model, remove every direction that neither the data nor the priors
// pin (masses first, then rotor inertias, link inertias, first moments, friction; never an
// entry with a prior). Fixing them and fitting the rest reproduces the identifiable
// combinations (`report` of the full fit).
std::vector<std::string> EntriesToKeep(
    const BaseParameterReport& report,
    const std::map<std::string, std::pair<double, double>>& priors);

// First moments and torque offsets may have either sign; masses, inertias, friction may not.
bool SignFreeParameter(const std::string& name);

struct FitResult {
  std::string method = "equation error";
  FitStatus status = FitStatus::kOk;
  std::string message;
  std::vector<std::string> names;  // the free entries
  Eigen::VectorXd estimate, stddev;
  Eigen::MatrixXd covariance, correlation;
  BaseParameterReport identifiability;                     // of the free entries on this data
  std::vector<double> combination_value, combination_std;  // one per identifiable combination
  Eigen::VectorXd full;                        // the whole parametrisation vector after the fit
  Eigen::VectorXd residuals;                   // weighted, all rows
  std::map<std::string, double> residual_rms;  // per row kind ("tau1", "passive2", ...), N m
  double inflation = 1.0;                      // variance factor for correlated residuals
  // How well the log excites each free entry: the share of its (weighted) regressor column that
  // the other columns do not explain, 1 / ((AᵀA)⁻¹_ii ‖a_i‖²), in (0, 1]: 1 = independent of the
  // others, near 0 = nearly collinear (poorly excited on its own).
  Eigen::VectorXd excitation;
  int rows = 0;                   // rows used
  int samples = 0;                // state samples they came from
  int rejected = 0;               // rows left out by the reversal guard (0 unless it is on)
  std::string solver_message;     // Ceres' own summary of the final solve
  Eigen::VectorXd torque_offset;  // N m per joint (0 where not fitted)
  SignalCorrections corrections;  // as used by the final linear fit
  CorrectionEstimate estimated;   // the estimated corrections (empty if none)
  bool weighted = true;           // the weighting used
  // With cross_validate_weighting: the folds and each choice's mean over folds of the summed
  // squared NRMS (NaN otherwise).
  int cv_folds = 0;
  double cv_weighted = std::numeric_limits<double>::quiet_NaN();
  double cv_unweighted = std::numeric_limits<double>::quiet_NaN();
  std::string Report() const;  // human-readable
};

// `values`: the whole parametrisation vector with the values of every entry not fitted.
// FitResult::names and estimate hold the free entries of the set, then the torque offsets.
FitResult FitEquationError(const Model& model, const Parametrization& set,
                           const Eigen::VectorXd& values,
                           const std::vector<IdentificationLog>& logs,
                           const EquationErrorOptions& options);

}  // namespace passivearm::identification

namespace passivearm::identification {

// How well a model predicts the torque of logs it was not fitted to, per active joint, on the
// same rows as the fit (same segments, alignment and edges): `rms` and `nrms` compare predicted
// and logged torque both through the fit's filter (the parallel filter with
// RowMethod::kParallel), `raw_rms` and `raw_nrms` before it (the regressor on the lightly
// smoothed states against the torque as logged). NRMS = RMS(predicted - logged) / RMS(logged):
// 0 perfect, 1 no better than predicting zero. A log whose torque only drives the arm through
// friction (a joint left unpowered) has a small RMS(logged), so its NRMS is large.
struct TorquePrediction {
  std::vector<std::string> joints;  // "tau1", ...
  Eigen::VectorXd rms, nrms;        // N m, 1 (filtered)
  Eigen::VectorXd raw_rms, raw_nrms;
  Eigen::VectorXi count;  // rows per joint
  int samples = 0;        // the largest count
  // Row by row (active joints only), for plots: the sample time, the joint, the filtered
  // measured torque and the prediction through the same filter.
  Eigen::VectorXd time, measured, predicted;
  Eigen::VectorXi joint;  // 0-based joint index
  Eigen::VectorXi piece;  // the continuous piece (segment, gap-free stretch) of the row
};

// `full`: the whole parametrisation vector of the model to evaluate; `torque_offset` (N m per
// joint, may be empty) is added to its prediction.
TorquePrediction PredictTorque(const Model& model, const Parametrization& set,
                               const Eigen::VectorXd& full, const Eigen::VectorXd& torque_offset,
                               const std::vector<IdentificationLog>& logs,
                               const FilterOptions& filter, const SignalCorrections& corrections);

}  // namespace passivearm::identification
