// Rigid-body dynamics of a planar chain, M(q) q̈ + b(q, q̇) = u, evaluated with the model's θ.
//
// b = h(q, q̇) + friction(q̇) + g(q): Coriolis/centrifugal, viscous D q̇ + regularised Coulomb
// C tanh(q̇ / v_s), and gravity. All functions are recursive (Newton-Euler for inverse
// dynamics, composite rigid bodies for M), work for any n <= kMaxJoints and never allocate.
#pragma once

#include <cstdint>

#include "passivearm/model/link_states.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// τ = M(q) q̈ + b(q, q̇) by recursive Newton-Euler.
void InverseDynamics(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
                     Vector& tau);

// M(q) by the composite-rigid-body recursion (symmetric positive definite).
void InertiaMatrix(const Model& model, const Eigen::Ref<const Vector>& q, Matrix& M);

// M and b together from one forward pass, which is left in `s` for reuse (e.g. by
// OperationalCoordinates::Evaluate). The cheapest way to get the terms of a control law.
void InertiaAndBias(const Model& model, const Eigen::Ref<const Vector>& q,
                    const Eigen::Ref<const Vector>& qd, LinkStates& s, Matrix& M, Vector& b);

// b(q, q̇) = h + friction + gravity.
void BiasForces(const Model& model, const Eigen::Ref<const Vector>& q,
                const Eigen::Ref<const Vector>& qd, Vector& b);

// Coriolis and centrifugal part h(q, q̇) alone (no friction, no gravity).
void CoriolisCentrifugal(const Model& model, const Eigen::Ref<const Vector>& q,
                         const Eigen::Ref<const Vector>& qd, Vector& h);

// Gravity torques g(q).
void GravityTorques(const Model& model, const Eigen::Ref<const Vector>& q, Vector& g);

// Friction torques D q̇ + C tanh(q̇ / v_s).
void FrictionTorques(const Model& model, const Eigen::Ref<const Vector>& qd, Vector& f);

// One joint's D q̇ + C tanh(q̇ / v_s) (atan for that Coulomb shape), inline for the plant's
// right-hand side.
inline double JointFriction(const Model& model, int joint, double qd) {
  const double* theta = model.theta().data();
  const double viscous = theta[StandardIndex(joint, StandardParam::kViscous)];
  const double coulomb = theta[StandardIndex(joint, StandardParam::kCoulomb)];
  // tanh costs more than the rest: skipped without Coulomb friction.
  return viscous * qd + (coulomb != 0.0
                             ? coulomb * CoulombFactor(model.coulomb_shape(),
                                                       qd / model.coulomb_smoothing_velocity())
                             : 0.0);
}

// Forward dynamics with the joints in `locked` held by their brakes: solves
// M_FF q̈_F = (u - b)_F for the free joints F and sets q̈ = 0 on locked joints. The caller
// passes q̇ with zeros on locked joints. If brake_torque is given it receives, on locked joints,
// the torque the brake must supply (M q̈ + b - u), and 0 elsewhere.
void ForwardDynamics(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& u,
                     JointMask locked, Vector& qdd, Vector* brake_torque = nullptr);

// The same solve from M and b already computed: q̈_F = M_FF⁻¹ (u - b)_F, q̈ = 0 on locked
// joints. Returns false if M_FF is singular (q̈ is then zero).
bool SolveFreeAccelerations(const Matrix& M, const Vector& b, const Eigen::Ref<const Vector>& u,
                            JointMask locked, Vector& qdd);

// ½ q̇ᵀ M(q) q̇, by one O(n) pass over the link velocities (M is not formed).
double KineticEnergy(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd);

// Potential energy in the gravity field (zero at the base), so that E = T + V is conserved
// without friction and torques.
double PotentialEnergy(const Model& model, const Eigen::Ref<const Vector>& q);

}  // namespace passivearm
