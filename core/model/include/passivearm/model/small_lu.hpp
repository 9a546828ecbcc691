// LU factorisation with partial pivoting for the small matrices of a control step (n <= 8).
//
// Eigen's PartialPivLU dispatches to blocked, BLAS-style kernels that cost more than the
// arithmetic at these sizes; plain loops over bounded storage are several times faster and
// allocate nothing.
#pragma once

#include "passivearm/model/types.hpp"

namespace passivearm {

class SmallLu {
 public:
  // Factorises A (square). A zero pivot is kept (the determinant is then 0 and solves give
  // non-finite values): callers test the determinant or a measure before solving.
  void Compute(const Matrix& A);
  double determinant() const { return det_; }
  // x = A⁻¹ b.
  void Solve(const Vector& b, Vector& x) const;
  // A⁻¹.
  void Inverse(Matrix& inverse) const;

 private:
  int n_ = 0;
  Matrix lu_;
  int perm_[kMaxJoints] = {};
  double det_ = 0.0;
};

}  // namespace passivearm
