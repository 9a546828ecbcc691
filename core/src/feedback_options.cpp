#include "passivearm/feedback_options.hpp"

#include <cmath>

#include "passivearm/error.hpp"

namespace passivearm {

void FeedbackOptions::ValidateFeedback(const Model& model, int r) const {
  Gains(r);  // validates pole, kp, kv, ki
  Require(integral_limit > 0.0, "integral_limit", "a bound > 0", integral_limit);
  const int n = model.dof();
  Require(torque_limit.empty() || torque_limit.size() == 1 ||
              static_cast<int>(torque_limit.size()) == n,
          "torque_limit", "0, 1 or " + std::to_string(n) + " entries", torque_limit.size());
  for (size_t i = 0; i < torque_limit.size(); ++i) {
    Require(torque_limit[i] > 0.0, "torque_limit[" + std::to_string(i) + "]", "a limit > 0 N m",
            torque_limit[i]);
  }
}

Vector FeedbackOptions::TorqueLimits(const Model& model) const {
  const int n = model.dof();
  Vector limits = Vector::Constant(n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    if (torque_limit.size() == 1) {
      limits[i] = torque_limit[0];
    } else if (static_cast<int>(torque_limit.size()) == n) {
      limits[i] = torque_limit[i];
    }
  }
  return limits;
}

bool ClipTorques(const Vector& limits, Vector& tau) {
  bool clipped = false;
  for (int i = 0; i < tau.size(); ++i) {
    if (tau[i] > limits[i]) {
      tau[i] = limits[i];
      clipped = true;
    } else if (tau[i] < -limits[i]) {
      tau[i] = -limits[i];
      clipped = true;
    }
  }
  return clipped;
}

}  // namespace passivearm
