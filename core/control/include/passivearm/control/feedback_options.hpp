// Options every control law shares: PID gains on the controlled coordinates (eq. 15 / eq. 7),
// integrator bound, and per-joint torque limits.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "passivearm/control/pid.hpp"
#include "passivearm/model/model.hpp"

namespace passivearm {

struct FeedbackOptions {
  // Triple pole at -pole rad/s for every controlled coordinate (K_v = 3λ, K_p = 3λ², K_i = λ³).
  double pole = 10.0;
  // Explicit diagonal gains, one per controlled coordinate; an empty list uses `pole`.
  std::vector<double> kp, kv, ki;
  // Bound on |∫e| per controlled coordinate (in the coordinate's unit times s).
  double integral_limit = std::numeric_limits<double>::infinity();
  // Torque limit per joint (N m), indexed by joint; entries of passive joints are ignored.
  // Empty: unlimited. A single entry applies to every active joint.
  std::vector<double> torque_limit;
  // A law diverging near a singular set (the torque growing like 1/measure, or the arm crossing
  // the set between two samples) must not pass for a working one: a step whose joint
  // accelerations exceed `max_joint_acceleration` (rad/s²), or whose torque exceeds
  // `divergence_factor` times a joint's torque_limit, refuses with the singularity status.
  // The defaults leave a margin of 10 over every shipped experiment (at most 1e3 rad/s²).
  double max_joint_acceleration = 1e4;
  double divergence_factor = 100.0;

  // Every field by its config key (experiments' YAML reader and writer; Drake's pattern).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("pole", &pole);
    a->Visit("kp", &kp);
    a->Visit("kv", &kv);
    a->Visit("ki", &ki);
    a->Visit("integral_limit", &integral_limit);
    a->Visit("torque_limit", &torque_limit);
    a->Visit("max_joint_acceleration", &max_joint_acceleration);
    a->Visit("divergence_factor", &divergence_factor);
  }

  // Throws InvalidInput naming the field (pole, kp[k], torque_limit[i], ...).
  void ValidateFeedback(const Model& model, int r) const;
  PidGains Gains(int r) const { return PidGains::FromOptions(pole, r, kp, kv, ki); }
  // Per-joint limits (infinity where unlimited), size n.
  Vector TorqueLimits(const Model& model) const;
};

// Clips tau to ±limits elementwise; returns true if anything was clipped.
bool ClipTorques(const Vector& limits, Vector& tau);

}  // namespace passivearm
