// Absolute angles, rates and joint-origin motion of every link: the forward pass that the
// recursive dynamics, the regressor and the operational coordinates share.
#pragma once

#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

struct LinkStates {
  Vector angle;  // θ_i = q_1 + ... + q_i
  Vector rate;   // ω_i
  Vector accel;  // α_i
  Vector cos_angle, sin_angle;
  // Joint origins o_i (o_0 = base) and their accelerations, one column per joint, plus the tip
  // as column n. Accelerations include the base-acceleration trick for gravity when asked.
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxJoints + 1> origin;
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxJoints + 1> origin_accel;
};

// Planar cross product a_x b_y - a_y b_x.
inline double Cross2(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Fills `s` for state (q, qd, qdd). With include_gravity the base accelerates by -g, so that
// the Newton-Euler backward pass yields gravity torques for free.
void ComputeLinkStates(const Model& model, const Eigen::Ref<const Vector>& q,
                       const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
                       bool include_gravity, LinkStates& s);

}  // namespace passivearm
