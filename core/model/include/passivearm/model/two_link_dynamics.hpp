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
// M q̈ + h + g = τ is then solved for the free joints by the adjugate of M (q̈ = 0 on held
// ones), and a held joint's hold supplies (M q̈ + h + g)_i − τ_i. The derivation is in
// docs/equations.md.
#pragma once

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// M's entries, h and g above at one state; g is 0 without gravity.
struct TwoLinkTerms {
  double m11, m12, m22;
  double h1, h2;
  double g1 = 0.0, g2 = 0.0;
};

// The terms from the sines and cosines of q_1 (read only with `gravity`, the model's gravity
// non-zero, which the caller has tested once) and q_2, with J_M left off the joints in
// `rotor_off`. Inline: the plant's and the control law's closed forms share it.
inline TwoLinkTerms TwoLinkInertiaAndBias(const Model& model, bool gravity, double s1, double c1,
                                          double s2, double c2, const double* qd,
                                          JointMask rotor_off) {
  // The parameters' sums (M_11's constant part among them) are the model's, formed with θ:
  // only the angle's terms are left here. L_1 a = R(q_2) L_1 (h_x, h_y) with the angle's sine
  // and cosine multiplied in last: the plant's integrator stages wait on these sums.
  const Model::TwoLinkSums& k = model.two_link_sums();
  const double ax = c2 * k.l1_hx - s2 * k.l1_hy, ay = s2 * k.l1_hx + c2 * k.l1_hy;
  TwoLinkTerms t;
  t.m12 = k.i2 + ax;
  t.m11 = k.m11_rest[(rotor_off & 1u) ? 1 : 0] + 2.0 * ax;
  t.m22 = k.m22[(rotor_off & 2u) ? 1 : 0];
  t.h1 = -(ay * qd[1] * (2.0 * qd[0] + qd[1]));
  t.h2 = ay * qd[0] * qd[0];
  if (gravity) {
    const Vector2& g = model.gravity();
    const double s12 = s1 * c2 + c1 * s2, c12 = c1 * c2 - s1 * s2;
    // −gᵀ R(φ) (−b, a) = −(g_x (−a s − b c) + g_y (a c − b s)) for the moment (a, b).
    const auto gravity_torque = [&g](double s, double c, double a, double b) {
      return g.x() * (a * s + b * c) - g.y() * (a * c - b * s);
    };
    t.g2 = gravity_torque(s12, c12, k.hx, k.hy);
    t.g1 = gravity_torque(s1, c1, k.g1_x, k.g1_y) + t.g2;
  }
  return t;
}

// M (m11, m12, m22 in `inertia`) and b = h + g + friction (in `bias`) with every rotor on: the
// control laws' terms (dynamics.hpp's InertiaAndBias for two joints).
inline void TwoLinkInertiaAndFullBias(const Model& model, bool gravity, double s1, double c1,
                                      double s2, double c2, const double* qd, double* inertia,
                                      double* bias) {
  const TwoLinkTerms t = TwoLinkInertiaAndBias(model, gravity, s1, c1, s2, c2, qd, 0);
  inertia[0] = t.m11;
  inertia[1] = t.m12;
  inertia[2] = t.m22;
  bias[0] = t.h1 + t.g1 + JointFriction(model, 0, qd[0]);
  bias[1] = t.h2 + t.g2 + JointFriction(model, 1, qd[1]);
}

struct TwoLinkAccelerations {
  double qdd1, qdd2;
};

// q̈ and the holds' torques (`holding`, 2, 0 on free joints) for the net torques τ (friction
// off) of a two-joint `model`; the caller passes q̇ with zeros on held joints. `valid` is false,
// with q̈ = 0, where the free joints' inertia is not positive definite (an invalid model): the
// recursion's test, a free joint's articulated inertia > 0. Always inline, arguments and q̈ by
// value: the plant's RK4 stages (Plant::FusedRk4Step) wait on its inputs and outputs, and a call
// with a round trip through memory on each side lengthens that chain.
[[gnu::always_inline]] inline TwoLinkAccelerations TwoLinkFreeAccelerations(
    const Model& model, double q1, double q2, double qd1, double qd2, double tau1, double tau2,
    JointMask held, JointMask rotor_off, double* holding, bool* valid) {
  const bool gravity = model.has_gravity();
  double s1 = 0.0, c1 = 1.0, s2, c2;
  if (gravity) FastSinCos(q1, &s1, &c1);
  FastSinCos(q2, &s2, &c2);
  const double qd[2] = {qd1, qd2};
  const TwoLinkTerms t = TwoLinkInertiaAndBias(model, gravity, s1, c1, s2, c2, qd, rotor_off);
  const double m11 = t.m11, m12 = t.m12, m22 = t.m22;
  // τ − h − g: what the accelerations must balance.
  const double r1 = (tau1 - t.h1) - t.g1, r2 = (tau2 - t.h2) - t.g2;
  holding[0] = holding[1] = 0.0;
  *valid = true;
  TwoLinkAccelerations qdd{0.0, 0.0};
  // The reciprocals depend on q alone, the residuals r on q̇ too: multiplying by them keeps the
  // divisions off the chain from one integrator stage's q̈ to the next's.
  switch (held & 3u) {
    case 0: {  // both free: M⁻¹ by its adjugate; M > 0 iff M_22 > 0 and det M > 0
      const double det = m11 * m22 - m12 * m12;
      if (!(m22 > 0.0) || !(det > 0.0)) break;
      const double inverse = 1.0 / det;
      qdd.qdd1 = (m22 * r1 - m12 * r2) * inverse;
      qdd.qdd2 = (m11 * r2 - m12 * r1) * inverse;
      return qdd;
    }
    case 1: {  // joint 1 held
      if (!(m22 > 0.0)) break;
      qdd.qdd2 = r2 * (1.0 / m22);
      holding[0] = m12 * qdd.qdd2 - r1;
      return qdd;
    }
    case 2: {  // joint 2 held
      if (!(m11 > 0.0)) break;
      qdd.qdd1 = r1 * (1.0 / m11);
      holding[1] = m12 * qdd.qdd1 - r2;
      return qdd;
    }
    default:
      holding[0] = -r1;
      holding[1] = -r2;
      return qdd;
  }
  *valid = false;
  return qdd;
}

// The same through arrays: q̈ into `qdd` (2); returns `valid`.
inline bool TwoLinkForwardDynamics(const Model& model, const double* q, const double* qd,
                                   const double* tau, JointMask held, JointMask rotor_off,
                                   double* qdd, double* holding) {
  bool valid;
  const TwoLinkAccelerations a = TwoLinkFreeAccelerations(model, q[0], q[1], qd[0], qd[1], tau[0],
                                                          tau[1], held, rotor_off, holding, &valid);
  qdd[0] = a.qdd1;
  qdd[1] = a.qdd2;
  return valid;
}

}  // namespace passivearm
