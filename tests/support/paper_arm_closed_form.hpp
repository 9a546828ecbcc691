// The paper's arm in closed form (docs/equations.md, eq. 17-19 with a tip point mass m_t): the
// independent oracle for the general algorithms on that arm.
#pragma once

#include <cmath>

#include "passivearm/model/types.hpp"

namespace passivearm::testing {

// M(q) and b(q, q̇) of eq. 17 (horizontal, uniform rods, m1 2 kg, m2 1 kg, L 0.3 m, D1 2.2,
// JM 0.24), with a point mass mt at the tip.
inline void PaperClosedForm(double phi_d, double psi, double psi_d, double mt, Matrix& M,
                            Vector& b) {
  const double m1 = 2.0, m2 = 1.0, L = 0.3, D1 = 2.2, JM = 0.24;
  const double L2 = L * L, c = std::cos(psi), s = std::sin(psi);
  M.resize(2, 2);
  M(0, 0) = m1 * L2 / 3 + 4 * m2 * L2 / 3 + m2 * L2 * c + JM + mt * L2 * (2 + 2 * c);
  M(0, 1) = M(1, 0) = m2 * L2 / 3 + m2 * L2 * c / 2 + mt * L2 * (1 + c);
  M(1, 1) = m2 * L2 / 3 + mt * L2;
  const double h = (m2 / 2 + mt) * L2 * s;
  b.resize(2);
  b[0] = -2 * h * phi_d * psi_d - h * psi_d * psi_d + D1 * phi_d;
  b[1] = h * phi_d * phi_d;
}

// The tip Jacobian of eq. 19, rows (x, y), columns (φ, ψ).
inline Matrix PaperJacobian(double phi, double psi) {
  const double L = 0.3, s1 = std::sin(phi), c1 = std::cos(phi);
  const double s12 = std::sin(phi + psi), c12 = std::cos(phi + psi);
  Matrix J(2, 2);
  J << L * (-s1 - s12), -L * s12, L * (c1 + c12), L * c12;
  return J;
}

}  // namespace passivearm::testing
