// Regressors of the momentum (Lagrangian) form of the dynamics, which needs no acceleration:
//
//   d/dt (M(q) q̇) − ∂T/∂q + g(q) + f(q̇) = τ,
//   M(q) q̇ = Y_p(q, q̇) θ          (generalised momentum, p = ∂T/∂q̇),
//   −∂T/∂q + g(q) + f(q̇) = Y_w(q, q̇) θ,
//
// with T the kinetic energy, g the gravity torques and f the viscous and (regularised) Coulomb
// friction, for the standard inertial set θ (parameters.hpp). Filtering both sides with
// λ/(s + λ) turns d/dt p into λ (p − p_f): an online estimator then needs q and q̇ only, never a
// second derivative of noisy encoders (adaptive/filtered_regression.hpp).
//
// Planar chain, link i at absolute angle φ_i = q_1 + .. + q_i with ω_i = φ̇_i and joint origin
// velocity v_i; link i contributes ½ m_i |v_i|² + ω_i v_i · R(φ_i) J s_i + ½ I_i ω_i² to T
// (s_i = (mx_i, my_i), J the 90° rotation, I_i about the joint) and ½ JM_i q̇_i² for its rotor.
// Both matrices are computed in closed form from those terms, without allocation.
#pragma once

#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// Yp and Yw are n x 7n; only the structure of `model` is used (θ is not read).
void MomentumRegressor(const Model& model, const Eigen::Ref<const Vector>& q,
                       const Eigen::Ref<const Vector>& qd, RegressorMatrix& Yp,
                       RegressorMatrix& Yw);

}  // namespace passivearm
