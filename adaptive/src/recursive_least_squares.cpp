#include "passivearm/adaptive/recursive_least_squares.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm::adaptive {

void RecursiveLeastSquares::Options::Validate() const {
  Require(forgetting > 0.0 && forgetting <= 1.0, "forgetting", "a factor in (0, 1]", forgetting);
  Require(std::isfinite(initial_covariance) && initial_covariance > 0.0, "initial_covariance",
          "a value > 0", initial_covariance);
  Require(std::isfinite(max_trace) && max_trace >= 0.0, "max_trace", "a trace >= 0 (0: initial)",
          max_trace);
  Require(std::isfinite(min_trace) && min_trace >= 0.0, "min_trace", "a value >= 0", min_trace);
}

RecursiveLeastSquares::RecursiveLeastSquares(const ParamVector& start,
                                             const ParameterBounds& bounds, const Options& options)
    : Estimator(start, bounds, options.excitation_threshold), options_(options) {
  options.Validate();
  max_trace_ = options.max_trace > 0 ? options.max_trace : options.initial_covariance * p_;
  Require(max_trace_ > options.min_trace * p_, "max_trace", "a trace above min_trace * p",
          max_trace_);
  P_.setIdentity(p_, p_);
  P_ *= options.initial_covariance;
  PPhiT_.setZero(p_, kMaxJoints);
  S_.setZero(kMaxJoints, kMaxJoints);
  K_.setZero(kMaxJoints, p_);
  w_.setZero(kMaxJoints);
}

void RecursiveLeastSquares::Reset() {
  Estimator::Reset();
  P_.setIdentity(p_, p_);
  P_ *= options_.initial_covariance;
}

void RecursiveLeastSquares::Step(int m, double) {
  const auto Phi = phi_n_.topRows(m);
  PPhiT_.resize(p_, m);
  PPhiT_.noalias() = P_ * Phi.transpose();
  S_.resize(m, m);
  S_.noalias() = Phi * PPhiT_;
  S_.diagonal().array() += options_.forgetting;
  ldlt_.compute(S_);
  // K = P Φ̃ᵀ S⁻¹ (p x m); ξ += K e; P = (P − K Φ̃ P) / f.
  w_.resize(m);
  w_ = ldlt_.solve(e_.head(m));
  xi_.noalias() += PPhiT_ * w_;
  K_.resize(m, p_);
  K_ = ldlt_.solve(PPhiT_.transpose());  // S⁻¹ Φ̃ P, m x p
  P_.noalias() -= PPhiT_ * K_;
  P_ /= options_.forgetting;
  for (int i = 0; i < p_; ++i) {
    for (int j = 0; j < i; ++j) P_(i, j) = P_(j, i) = 0.5 * (P_(i, j) + P_(j, i));
  }
  const double trace = P_.trace();
  if (trace > max_trace_) {
    P_ *= max_trace_ / trace;
  } else if (trace < options_.min_trace * p_) {
    P_.diagonal().array() += (options_.min_trace * p_ - trace) / p_;
  }
}

}  // namespace passivearm::adaptive
