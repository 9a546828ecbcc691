// Online estimators of a parametrisation's vector π (θ = offset + T π) from the filtered rows
// Φ π = y (filtered_regression.hpp), with what they share: normalisation, projection and the
// excitation gate.
//
// Normalisation: each entry has a scale s_i (its size |π0_i|; for an entry that starts at 0,
// such as an unknown payload, the largest value of the same kind — masses, first moments,
// inertias, viscous or Coulomb friction — in the whole parameter vector), and the estimators work
// on ξ = π / s with rows Φ̃ = Φ diag(s), so that gains and covariances are unit-free. Projection:
// after every update π is clipped into [lower, upper] (defaults: 0 for masses, inertias and
// friction, unbounded for first moments mx, my; no upper bound), so the model stays physically
// meaningful. Excitation gate: the measure is ‖Φ̃‖_F of the sample's rows, in N m — the torque the
// parameters at their scale explain in the filtered equation. Below `excitation_threshold`
// (the arm at rest, or moving too little to tell) the update is skipped entirely: no forgetting,
// no covariance growth, no drift.
#pragma once

#include <string>
#include <vector>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm::adaptive {

struct ParameterBounds {
  ParamVector lower, upper, scale;
};

// The defaults above for a parametrisation and its starting values; `all_names` and
// `all_values` (e.g. the whole rod set) give the scales of entries that start at 0.
ParameterBounds DefaultBounds(const Parametrization& set, const Eigen::VectorXd& start,
                              const std::vector<std::string>& all_names,
                              const Eigen::VectorXd& all_values);

class Estimator {
 public:
  virtual ~Estimator() = default;
  // One update from the rows in `rows` (a joint mask) of Φ (n x p) and y (n), dt the sample
  // interval. Returns false when the gate skipped it. Allocation-free.
  bool Update(const RegressorMatrix& phi, const Vector& y, JointMask rows, double dt);
  const ParamVector& estimate() const { return estimate_; }  // π̂ (SI)
  double excitation() const { return excitation_; }          // N m, of the last call
  virtual double covariance_trace() const = 0;               // of the normalised covariance (gain)
  // Back to the start: π̂ = start, covariance (or gain) as constructed.
  virtual void Reset();
  const ParameterBounds& bounds() const { return bounds_; }

 protected:
  Estimator(const ParamVector& start, const ParameterBounds& bounds, double excitation_threshold);
  // Updates xi_ from the normalised rows phi_n_ (m x p) and error e_ (m).
  virtual void Step(int m, double dt) = 0;

  ParamVector start_, estimate_, xi_;
  ParameterBounds bounds_;
  double threshold_ = 0.0, excitation_ = 0.0;
  int p_ = 0;
  RegressorMatrix phi_n_;  // normalised rows, m x p
  Vector e_;               // prediction errors, m
};

}  // namespace passivearm::adaptive
