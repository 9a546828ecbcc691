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
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "passivearm/base_parameters.hpp"
#include "passivearm/identification/regression_rows.hpp"
#include "passivearm/parameters.hpp"

namespace passivearm::identification {

struct EquationErrorOptions {
  std::vector<std::string> free;                            // entries of the parametrisation to fit
  std::map<std::string, std::pair<double, double>> priors;  // name -> (mean, std)
  bool weighted = true;                                     // weighted least squares
  bool passive_rows = true;                                 // use the zero-torque rows
  FilterOptions filter;
  int max_lag = 200;  // samples, for the residual autocorrelation behind the std inflation
  void Validate() const;
};

enum class FitStatus { kOk, kNotIdentifiable, kSolverFailure };
const char* ToString(FitStatus status);

struct FitResult {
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
  double inflation = 1.0;                      // variance factor for filter-correlated residuals
  // How well the log excites each free entry: the share of its (weighted) regressor column that
  // the other columns do not explain, 1 / ((AᵀA)⁻¹_ii ‖a_i‖²), in (0, 1]: 1 = independent of the
  // others, near 0 = nearly collinear (poorly excited on its own).
  Eigen::VectorXd excitation;
  int rows = 0;
  std::string Report() const;  // human-readable
};

// `values`: the whole parametrisation vector with the values of every entry not fitted.
FitResult FitEquationError(const Model& model, const Parametrization& set,
                           const Eigen::VectorXd& values,
                           const std::vector<IdentificationLog>& logs,
                           const EquationErrorOptions& options);

}  // namespace passivearm::identification
