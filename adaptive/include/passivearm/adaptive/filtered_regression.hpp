// Online regression rows without accelerations: the momentum form of the dynamics
// (momentum_regressor.hpp), d/dt (Y_p θ) + Y_w θ = τ, filtered on both sides by
// F(s) = λ / (s + λ). Since F[ṗ] = λ (p − F[p]), the filtered equation
//
//   F[τ] = (λ (Y_p − F[Y_p]) + F[Y_w]) θ                                  (rows Φ θ = y)
//
// needs q and q̇ only (the sensors' velocity), never q̈. Rows are built for a parametrisation
// π with θ = offset + T π: Φ_π = Φ T, y_π = F[τ] − Φ offset.
//
// Discretisation between samples t_{k-1} and t_k (h = t_k − t_{k-1}, a = e^{−λh}): the torque
// is held over the interval, so F[τ] advances exactly, z ← a z + (1 − a) τ_{k-1}; Y_p and Y_w
// are taken linear between samples, z ← a z + b0 x_{k-1} + b1 x_k with
// b0 = (1 − a − λh a) / (λh), b1 = 1 − a − b0 (the exact response to a linear input).
// At the first sample, and after a pause longer than 2.5 times the last interval, the filters
// restart at the current values (F[τ] at F[Y_w] θ̂, the estimate's static torque), and rows are not
// valid for `settle` / λ seconds while that start-up transient decays.
#pragma once

#include "passivearm/model/model.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm::adaptive {

using ParamMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParams, kMaxParams>;

class FilteredRegression {
 public:
  struct Options {
    double bandwidth = 20.0;  // λ, rad/s
    double settle = 6.0;      // rows valid from settle / λ after a (re)start (e^-6 = 0.25%)
    void Validate() const;    // throws InvalidInput naming the field
  };

  // `set` maps π onto the model's θ; its size must be at most kMaxParams.
  FilteredRegression(const Model& model, const Parametrization& set, const Options& options);

  // One sample: measured q, q̇ at t, the torque held over the interval that ended at t, and the
  // current estimate π̂ (only used to start F[τ]). Returns true when phi() and y() are valid.
  bool Update(double t, const Vector& q, const Vector& qd, const Vector& tau_previous,
              const ParamVector& estimate);
  const RegressorMatrix& phi() const { return phi_; }  // n x size(π)
  const Vector& y() const { return y_; }               // n
  void Reset() { started_ = false; }

 private:
  Model model_;
  ParamMatrix to_standard_;  // 7n x p
  ParamVector offset_;
  Options options_;
  int p_ = 0;
  bool started_ = false;
  double t_last_ = 0.0, valid_from_ = 0.0, last_interval_ = 0.0;
  RegressorMatrix Yp_, Yw_;                // θ-space, this sample
  RegressorMatrix yp_, yw_, yp_f_, yw_f_;  // π-space: this sample (and the last), filtered
  RegressorMatrix yp_last_, yw_last_;
  Vector kp_, kw_, kp_last_, kw_last_, kp_f_, kw_f_, tau_f_;  // offset parts, torque
  RegressorMatrix phi_;
  Vector y_;
};

}  // namespace passivearm::adaptive
