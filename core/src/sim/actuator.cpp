#include "passivearm/sim/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "passivearm/error.hpp"

namespace passivearm {

void ActuatorOptions::Validate(int n) const {
  Require(torque_limit.empty() || torque_limit.size() == 1 ||
              static_cast<int>(torque_limit.size()) == n,
          "torque_limit", "0, 1 or " + std::to_string(n) + " entries", torque_limit.size());
  for (size_t i = 0; i < torque_limit.size(); ++i) {
    Require(torque_limit[i] > 0.0, "torque_limit[" + std::to_string(i) + "]", "a limit > 0 N m",
            torque_limit[i]);
  }
  Require(std::isfinite(quantization) && quantization >= 0.0, "quantization", "a step >= 0 N m",
          quantization);
  Require(noise.empty() || noise.size() == 1 || static_cast<int>(noise.size()) == n, "noise",
          "0, 1 or " + std::to_string(n) + " entries", noise.size());
  for (size_t i = 0; i < noise.size(); ++i) {
    Require(std::isfinite(noise[i]) && noise[i] >= 0.0, "noise[" + std::to_string(i) + "]",
            "a standard deviation >= 0 N m", noise[i]);
  }
}

Actuator::Actuator(int n, const ActuatorOptions& options)
    : n_(n), quantization_(options.quantization) {
  options.Validate(n);
  limit_ = Vector::Constant(n, std::numeric_limits<double>::infinity());
  noise_ = Vector::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (options.torque_limit.size() == 1)
      limit_[i] = options.torque_limit[0];
    else if (static_cast<int>(options.torque_limit.size()) == n)
      limit_[i] = options.torque_limit[i];
    if (options.noise.size() == 1)
      noise_[i] = options.noise[0];
    else if (static_cast<int>(options.noise.size()) == n)
      noise_[i] = options.noise[i];
  }
}

void Actuator::Apply(const Vector& u, JointMask active, Random& rng, Vector& applied) const {
  applied.resize(n_);
  for (int i = 0; i < n_; ++i) {
    if (!(active & (JointMask{1} << i))) {
      applied[i] = 0.0;
      continue;
    }
    double v = u[i];
    if (quantization_ > 0.0) v = std::round(v / quantization_) * quantization_;
    if (noise_[i] > 0.0) v += noise_[i] * rng.Normal();
    applied[i] = std::clamp(v, -limit_[i], limit_[i]);
  }
}

}  // namespace passivearm
