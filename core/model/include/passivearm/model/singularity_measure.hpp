// Singularity diagnostics of a control step and the unit-free measures they report.
#pragma once

#include "passivearm/model/types.hpp"

namespace passivearm {

// Singularity diagnostics of one control step. NaN where a quantity is undefined (e.g. det M2H1
// while the brakes are engaged).
struct SingularityReport {
  double det_coupling = 0.0;  // det(M2 H1) (eq. 13), or det M21 in joint space (eq. 5)
  double det_jacobian = 0.0;  // det J
  // Unit-free measures:
  //   coupling = σ_min(D M2 H1 E), D scaling each row of M2 and E each column of H1 to unit
  //              length. It does not change when a passive joint's torque or a compensating
  //              coordinate is expressed in other units, stays bounded near kinematic
  //              singularities (where det M2H1 grows like 1/sin ψ), and for n - r = 1 it is
  //              |cos| of the angle between the row M2 and the column H1, in [0, 1].
  //   jacobian = |det J| / Π_k ‖J_k‖ (Hadamard ratio of J's rows), in [0, 1].
  double coupling_measure = 0.0;
  double jacobian_measure = 0.0;
};

// σ_min(D_A A B D_B) for the coupling matrix AB = M2 H1 (m x c, c >= m: the m-th singular
// value), where D_A scales every row of A and D_B every column of B to unit length; 1 for an
// empty product, 0 for c < m.
double CouplingMeasure(const Matrix& A, const Matrix& B, const Matrix& AB);

// |det J| / Π_k ‖J_k‖ over the rows J_k; 0 if a row is zero.
double HadamardRatio(const Matrix& J, double det_j);

}  // namespace passivearm
