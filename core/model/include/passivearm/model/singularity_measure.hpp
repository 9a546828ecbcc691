// Unit-free singularity measures (see SingularityReport in controller.hpp for the definitions).
#pragma once

#include "passivearm/model/types.hpp"

namespace passivearm {

// σ_min(D_A A B D_B) for the coupling matrix AB = M2 H1, where D_A scales every row of A and
// D_B every column of B to unit length; 1 for an empty product.
double CouplingMeasure(const Matrix& A, const Matrix& B, const Matrix& AB);

// |det J| / Π_k ‖J_k‖ over the rows J_k; 0 if a row is zero.
double HadamardRatio(const Matrix& J, double det_j);

}  // namespace passivearm
