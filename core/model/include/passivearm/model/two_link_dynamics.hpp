// Forward dynamics of a two-joint planar chain in closed form: what the articulated-body
// recursion (articulated_dynamics.hpp) computes at n = 2, written out, with held joints and
// rotors taken off as there. ArticulatedForwardDynamics uses it for every two-joint chain
// (the paper's arm, the recorded double pendulum): about a quarter of the recursion's
// instructions, and the plant's right-hand side is mostly this call.
//
// With link 2's first moment (h_x, h_y) = m_2 (x_c, y_c) in its own frame, L_1 link 1's length,
// I_i the inertia about joint i, J_Mi the rotor inertia, and
//   a_x = c_2 h_x − s_2 h_y,   a_y = s_2 h_x + c_2 h_y   (link 2's moment in link 1's frame),
// the kinetic energy gives
//   M_11 = I_1 + I_2 + m_2 L_1² + 2 L_1 a_x + J_M1,  M_12 = I_2 + L_1 a_x,  M_22 = I_2 + J_M2,
//   h_1 = −L_1 a_y (2 q̇_1 q̇_2 + q̇_2²),            h_2 = L_1 a_y q̇_1²,
// and, for gravity g (an acceleration in the base frame) and R(φ) the rotation by φ,
//   g_2 = −gᵀ R(q_1 + q_2) (−h_y, h_x),
//   g_1 = −gᵀ R(q_1) (−h_y1, h_x1 + m_2 L_1) + g_2.
// M q̈ + h + g = τ is then solved for the free joints (q̈ = 0 on held ones), and a held joint's
// hold supplies (M q̈ + h + g)_i − τ_i. The derivation is in docs/equations.md.
#pragma once

#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// q̈ (2) and the holds' torques (2, 0 on free joints) for the net torques `tau` (friction off)
// of a two-joint `model`; the caller passes q̇ with zeros on held joints. Returns false, with
// q̈ = 0, where the free joints' inertia is not positive definite (an invalid model): the
// recursion's test, a free joint's articulated inertia > 0.
bool TwoLinkForwardDynamics(const Model& model, const double* q, const double* qd,
                            const double* tau, JointMask held, JointMask rotor_off, double* qdd,
                            double* holding);

}  // namespace passivearm
