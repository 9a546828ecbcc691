#include "passivearm/model/two_link_dynamics.hpp"

#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {

bool TwoLinkForwardDynamics(const Model& model, const double* q, const double* qd,
                            const double* tau, JointMask held, JointMask rotor_off, double* qdd,
                            double* holding) {
  const double* theta = model.theta().data();
  const auto at = [theta](int joint, StandardParam p) { return theta[StandardIndex(joint, p)]; };
  const double L1 = model.length(0);
  const double m2 = at(1, StandardParam::kMass), hx = at(1, StandardParam::kMomentX),
               hy = at(1, StandardParam::kMomentY), I2 = at(1, StandardParam::kInertia);
  double s2, c2;
  FastSinCos(q[1], &s2, &c2);
  const double ax = L1 * (c2 * hx - s2 * hy), ay = L1 * (s2 * hx + c2 * hy);
  const double rotor1 = (rotor_off & 1u) ? 0.0 : at(0, StandardParam::kRotor);
  const double rotor2 = (rotor_off & 2u) ? 0.0 : at(1, StandardParam::kRotor);
  const double m12 = I2 + ax;
  const double m11 = at(0, StandardParam::kInertia) + m2 * L1 * L1 + m12 + ax + rotor1;
  const double m22 = I2 + rotor2;
  // τ − h − g: what the accelerations must balance.
  double r1 = tau[0] + ay * qd[1] * (2.0 * qd[0] + qd[1]);
  double r2 = tau[1] - ay * qd[0] * qd[0];
  const Vector2& g = model.gravity();
  if (g.x() != 0.0 || g.y() != 0.0) {
    double s1, c1;
    FastSinCos(q[0], &s1, &c1);
    const double s12 = s1 * c2 + c1 * s2, c12 = c1 * c2 - s1 * s2;
    // −gᵀ R(φ) (−b, a) = −(g_x (−a s − b c) + g_y (a c − b s)) for the moment (a, b).
    const auto gravity_torque = [&g](double s, double c, double a, double b) {
      return g.x() * (a * s + b * c) - g.y() * (a * c - b * s);
    };
    const double g2 = gravity_torque(s12, c12, hx, hy);
    const double g1 = gravity_torque(s1, c1, at(0, StandardParam::kMomentX) + m2 * L1,
                                     at(0, StandardParam::kMomentY)) +
                      g2;
    r1 -= g1;
    r2 -= g2;
  }
  holding[0] = holding[1] = 0.0;
  qdd[0] = qdd[1] = 0.0;
  switch (held & 3u) {
    case 0: {  // both free: the recursion's pivots are M_22 and M_11 − M_12² / M_22
      const double d1 = m11 - m12 * m12 / m22;
      if (!(m22 > 0.0) || !(d1 > 0.0)) return false;
      qdd[0] = (r1 - m12 / m22 * r2) / d1;
      qdd[1] = (r2 - m12 * qdd[0]) / m22;
      return true;
    }
    case 1:  // joint 1 held
      if (!(m22 > 0.0)) return false;
      qdd[1] = r2 / m22;
      holding[0] = m12 * qdd[1] - r1;
      return true;
    case 2:  // joint 2 held
      if (!(m11 > 0.0)) return false;
      qdd[0] = r1 / m11;
      holding[1] = m12 * qdd[0] - r2;
      return true;
    default:
      holding[0] = -r1;
      holding[1] = -r2;
      return true;
  }
}

}  // namespace passivearm
