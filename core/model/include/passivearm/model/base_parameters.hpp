// Base-parameter reduction: which combinations of a parametrisation's entries the dynamics can
// reveal at all, found numerically by QR with column pivoting on regressors stacked over random
// states (all rows, active and passive).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "passivearm/model/model.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {

struct BaseParameterOptions {
  int samples = 60;                     // random states stacked
  std::uint64_t seed = 1;               // of the random states
  double max_velocity = 3.0;            // rad/s, |q̇| bound of the samples
  double max_acceleration = 10.0;       // rad/s^2, |q̈| bound
  double rank_tolerance = 1e-9;         // |R_kk| / |R_00| below this ends the rank
  double coefficient_tolerance = 1e-9;  // smaller coefficients are dropped from combinations
  void Validate() const;
};

// One identifiable combination: terms[0] is the leading entry with coefficient 1.
struct BaseCombination {
  std::vector<std::pair<std::string, double>> terms;
  std::string ToString() const;  // e.g. "JM1 + 0.03 m1"
};

struct BaseParameterReport {
  std::string parametrization;
  int num_params = 0;
  int rank = 0;
  double condition_number = 0.0;       // of the column-scaled stacked regressor's base part
  std::vector<BaseCombination> base;   // rank combinations, identifiable
  std::vector<std::string> no_effect;  // entries whose regressor column is zero
  std::vector<std::string> dependent;  // entries identifiable only inside a combination
  Eigen::MatrixXd null_space;          // num_params x (num_params - rank), named by rows
  std::vector<std::string> names;      // row names of null_space
  Eigen::MatrixXd base_map;            // rank x num_params: β = base_map π
  std::string ToString() const;        // the human-readable report
};

BaseParameterReport ComputeBaseParameters(const Model& model, const Parametrization& set,
                                          const BaseParameterOptions& options = {});

// The same reduction on a given stacked regressor (rows: equations, columns: entries of `names`).
BaseParameterReport ReduceRegressor(const Eigen::MatrixXd& W, const std::vector<std::string>& names,
                                    const std::string& parametrization,
                                    const BaseParameterOptions& options = {});

}  // namespace passivearm
