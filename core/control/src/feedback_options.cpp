#include "passivearm/control/feedback_options.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"
#include "passivearm/model/per_joint.hpp"

namespace passivearm {

void FeedbackOptions::ValidateFeedback(const Model& model, int r) const {
  Gains(r);  // validates pole, kp, kv, ki
  Require(integral_limit > 0.0, "integral_limit", "a bound > 0", integral_limit);
  ValidatePerJoint(torque_limit, model.dof(), "torque_limit", 0.0, true, "a limit > 0 N m");
  Require(max_joint_acceleration > 0.0, "max_joint_acceleration", "a bound > 0 rad/s^2",
          max_joint_acceleration);
  Require(divergence_factor >= 1.0, "divergence_factor", "a factor >= 1", divergence_factor);
}

Vector FeedbackOptions::TorqueLimits(const Model& model) const {
  Vector limits;
  ExpandPerJoint(torque_limit, model.dof(), std::numeric_limits<double>::infinity(), limits);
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
