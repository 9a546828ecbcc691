#include "passivearm/model/two_link_dynamics.hpp"

#include "passivearm/model/fast_sincos.hpp"

namespace passivearm {

TwoLinkAccelerations TwoLinkFreeAccelerations(const Model& model, double q1, double q2, double qd1,
                                              double qd2, double tau1, double tau2, JointMask held,
                                              JointMask rotor_off, double* holding, bool* valid) {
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

}  // namespace passivearm
