// Forward dynamics of a planar chain by the articulated-body algorithm, with held joints
// (braked or stuck: q̇_i = q̈_i = 0) welded inside the recursion: O(n), no M, no LU.
//
// Solves M(q) q̈ + h(q, q̇) + g(q) = τ for the free joints, q̈ = 0 on held ones, where τ is the
// net joint torque (the caller has taken friction off). It also returns, on each held joint,
// the torque the hold must supply, (M q̈ + h + g)_i − τ_i. Link frames follow relative angles,
// so a chain needs sin and cos of q_2 .. q_n and, only under gravity, of q_1.
// Two-joint chains take the recursion's closed form (two_link_dynamics.hpp). ForwardDynamics
// (dense, dynamics.hpp) is the reference both are tested against.
#pragma once

#include <Eigen/Core>

#include "passivearm/model/model.hpp"
#include "passivearm/model/planar_spatial.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// The workspace of ArticulatedForwardDynamics: fixed-size, nothing allocated per call.
struct ArticulatedData {
  Vector qdd;      // n joint accelerations (0 on held joints)
  Vector holding;  // n: the hold's torque on held joints, 0 on free ones

  double c[kMaxJoints] = {}, s[kMaxJoints] = {};  // cos, sin of q_i (link i in link i − 1)
  planar::Inertia articulated[kMaxJoints];        // IA_i
  planar::Spatial bias[kMaxJoints];               // pA_i
  planar::Spatial velocity[kMaxJoints], coriolis[kMaxJoints], accel[kMaxJoints];
  planar::Spatial U[kMaxJoints];
  double D[kMaxJoints] = {}, inverse_D[kMaxJoints] = {}, u[kMaxJoints] = {};
};

// q̈ for the net torques `tau` (size n) with the joints in `held` held and the rotor inertia
// J_M left off the joints in `rotor_off` (a compliant gear carries its rotor as a state of its
// own). The caller passes q̇ with zeros on held joints. Returns false, with q̈ = 0, where a
// free joint's articulated inertia is not positive (an invalid model).
bool ArticulatedForwardDynamics(const Model& model, const Eigen::Ref<const Vector>& q,
                                const Eigen::Ref<const Vector>& qd,
                                const Eigen::Ref<const Vector>& tau, JointMask held,
                                JointMask rotor_off, ArticulatedData* data);

}  // namespace passivearm
