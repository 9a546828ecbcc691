// Recursive least squares with exponential forgetting on the normalised parameters ξ = π / s
// (estimator.hpp), for vector measurements (one row per joint):
//   S = f I + Φ̃ P Φ̃ᵀ,  K = P Φ̃ᵀ S⁻¹,  ξ ← ξ + K (y − Φ̃ ξ),  P ← (P − K Φ̃ P) / f.
// The covariance is bounded: if trace P exceeds max_trace it is scaled down (no wind-up when the
// forgetting divides P through poorly excited directions), and if it falls below min_trace a
// multiple of I is added (the estimator never freezes for ever). P is kept symmetric.
#pragma once

#include <Eigen/Cholesky>

#include "passivearm/adaptive/estimator.hpp"
#include "passivearm/adaptive/filtered_regression.hpp"

namespace passivearm::adaptive {

class RecursiveLeastSquares final : public Estimator {
 public:
  struct Options {
    double forgetting = 0.998;  // f per update: memory about T / (1 - f) = 1 s at 2 ms
    // P0 = this · I on the normalised entries: a weak prior (σ ≈ 300 scales), so that weakly
    // excited combinations are still learnt from exact data (a strong prior would hold them).
    double initial_covariance = 1e5;
    double max_trace = 0.0;              // 0: the initial trace
    double min_trace = 1e-6;             // per parameter, times p
    double excitation_threshold = 0.01;  // N m, the gate
    void Validate() const;               // throws InvalidInput naming the field
  };
  RecursiveLeastSquares(const ParamVector& start, const ParameterBounds& bounds,
                        const Options& options);
  double covariance_trace() const override { return P_.trace(); }
  const ParamMatrix& covariance() const { return P_; }  // normalised
  void Reset() override;

 private:
  void Step(int m, double dt) override;
  Options options_;
  ParamMatrix P_, PPhiT_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints> S_;
  Eigen::LDLT<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>>
      ldlt_;
  RegressorMatrix K_;
  Vector w_;
  double max_trace_ = 0.0;
};

}  // namespace passivearm::adaptive
