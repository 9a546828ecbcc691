#include "passivearm/sim/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "passivearm/model/error.hpp"
#include "passivearm/model/per_joint.hpp"

namespace passivearm {

void ActuatorOptions::Validate(int n) const {
  ValidatePerJoint(torque_limit, n, "torque_limit", 0.0, true, "a limit > 0 N m");
  Require(std::isfinite(quantization) && quantization >= 0.0, "quantization", "a step >= 0 N m",
          quantization);
  ValidatePerJoint(noise, n, "noise", 0.0, false, "a standard deviation >= 0 N m");
}

Actuator::Actuator(int n, const ActuatorOptions& options)
    : n_(n), quantization_(options.quantization) {
  options.Validate(n);
  ExpandPerJoint(options.torque_limit, n, std::numeric_limits<double>::infinity(), limit_);
  ExpandPerJoint(options.noise, n, 0.0, noise_);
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
