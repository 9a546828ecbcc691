#include "passivearm/model/small_lu.hpp"

#include <cmath>
#include <utility>

namespace passivearm {

void SmallLu::Compute(const Matrix& A) {
  n_ = static_cast<int>(A.rows());
  lu_ = A;
  // Closed forms for the sizes of a 2-link arm (J is 2 x 2, M2 H1 is 1 x 1).
  if (n_ == 1) {
    det_ = A(0, 0);
    return;
  }
  if (n_ == 2) {
    det_ = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    return;
  }
  det_ = 1.0;
  for (int i = 0; i < n_; ++i) perm_[i] = i;
  for (int k = 0; k < n_; ++k) {
    int pivot = k;
    double best = std::abs(lu_(k, k));
    for (int i = k + 1; i < n_; ++i) {
      if (std::abs(lu_(i, k)) > best) {
        best = std::abs(lu_(i, k));
        pivot = i;
      }
    }
    if (pivot != k) {
      lu_.row(k).swap(lu_.row(pivot));
      std::swap(perm_[k], perm_[pivot]);
      det_ = -det_;
    }
    const double d = lu_(k, k);
    det_ *= d;
    if (d == 0.0) continue;
    for (int i = k + 1; i < n_; ++i) {
      const double f = lu_(i, k) / d;
      lu_(i, k) = f;
      for (int j = k + 1; j < n_; ++j) lu_(i, j) -= f * lu_(k, j);
    }
  }
}

void SmallLu::Solve(const Vector& b, Vector& x) const {
  x.resize(n_);
  if (n_ == 1) {
    x[0] = b[0] / det_;
    return;
  }
  if (n_ == 2) {
    x[0] = (lu_(1, 1) * b[0] - lu_(0, 1) * b[1]) / det_;
    x[1] = (lu_(0, 0) * b[1] - lu_(1, 0) * b[0]) / det_;
    return;
  }
  for (int i = 0; i < n_; ++i) {
    double s = b[perm_[i]];
    for (int j = 0; j < i; ++j) s -= lu_(i, j) * x[j];
    x[i] = s;
  }
  for (int i = n_ - 1; i >= 0; --i) {
    double s = x[i];
    for (int j = i + 1; j < n_; ++j) s -= lu_(i, j) * x[j];
    x[i] = s / lu_(i, i);
  }
}

void SmallLu::Inverse(Matrix& inverse) const {
  inverse.resize(n_, n_);
  if (n_ == 1) {
    inverse(0, 0) = 1.0 / det_;
    return;
  }
  if (n_ == 2) {
    inverse(0, 0) = lu_(1, 1) / det_;
    inverse(0, 1) = -lu_(0, 1) / det_;
    inverse(1, 0) = -lu_(1, 0) / det_;
    inverse(1, 1) = lu_(0, 0) / det_;
    return;
  }
  Vector e(n_), col;
  for (int c = 0; c < n_; ++c) {
    e.setZero();
    e[c] = 1.0;
    Solve(e, col);
    inverse.col(c) = col;
  }
}

}  // namespace passivearm
