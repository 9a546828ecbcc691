// The normalised gradient law on ξ = π / s (estimator.hpp):
//   ξ ← ξ + dt γ Φ̃ᵀ (y − Φ̃ ξ) / (ε + ‖Φ̃‖²_F),
// a discrete ξ̇ = γ Φ̃ᵀ e / (ε + ‖Φ̃‖²): the normalisation keeps the step stable whatever the
// size of the rows (dt γ < 2), ε (N m²) keeps it finite near rest.
#pragma once

#include "passivearm/adaptive/estimator.hpp"

namespace passivearm::adaptive {

class GradientEstimator final : public Estimator {
 public:
  struct Options {
    double gain = 20.0;                  // γ, 1/s
    double normalization = 1e-4;         // ε, N m²
    double excitation_threshold = 0.01;  // N m, the gate
    void Validate(double sample_time) const;
  };
  GradientEstimator(const ParamVector& start, const ParameterBounds& bounds, const Options& options,
                    double sample_time);
  double covariance_trace() const override { return options_.gain * p_; }

 private:
  void Step(int m, double dt) override;
  Options options_;
};

}  // namespace passivearm::adaptive
