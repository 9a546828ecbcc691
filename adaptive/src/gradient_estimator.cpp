#include "passivearm/adaptive/gradient_estimator.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm::adaptive {

void GradientEstimator::Options::Validate(double sample_time) const {
  Require(std::isfinite(gain) && gain > 0.0 && gain * sample_time < 2.0, "gain",
          "a rate in (0, 2 / sample_time) 1/s", gain);
  Require(std::isfinite(normalization) && normalization > 0.0, "normalization", "a value > 0",
          normalization);
}

GradientEstimator::GradientEstimator(const ParamVector& start, const ParameterBounds& bounds,
                                     const Options& options, double sample_time)
    : Estimator(start, bounds, options.excitation_threshold), options_(options) {
  options.Validate(sample_time);
}

void GradientEstimator::Step(int m, double dt) {
  const auto Phi = phi_n_.topRows(m);
  const double norm2 = Phi.squaredNorm();
  xi_.noalias() +=
      (dt * options_.gain / (options_.normalization + norm2)) * (Phi.transpose() * e_.head(m));
}

}  // namespace passivearm::adaptive
