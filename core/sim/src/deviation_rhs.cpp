#include "passivearm/sim/deviation_rhs.hpp"

#include <limits>

#include "passivearm/model/error.hpp"

namespace passivearm {

DeviationRhs::DeviationRhs(int size, OdeRhs* inner) : size_(size), inner_(inner) {
  PASSIVEARM_CHECK(size > 0 && size <= kMaxSize && inner != nullptr);
}

void DeviationRhs::SetPolynomial(double t0, int degree, const double* coefficients) {
  PASSIVEARM_CHECK(degree >= 0 && degree <= kMaxDegree);
  t0_ = t0;
  degree_ = degree;
  cached_t_ = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k <= degree; ++k) {
    for (int i = 0; i < size_; ++i) c_[k][i] = coefficients[k * size_ + i];
  }
}

void DeviationRhs::TaylorCoefficient(int k, double t, double* out) const {
  const double s = t - t0_;
  for (int i = 0; i < size_; ++i) out[i] = 0.0;
  // sum_{j >= k} C(j, k) c_j s^(j-k), by Horner in s.
  for (int j = degree_; j >= k; --j) {
    double binomial = 1.0;
    for (int a = 0; a < k; ++a) binomial = binomial * (j - a) / (a + 1);
    for (int i = 0; i < size_; ++i) out[i] = out[i] * s + binomial * c_[j][i];
  }
}

// P(s + u) in powers of u: after pass p of a_j += s a_{j+1} (j = d−1 down to p), a_p is the
// p-th Taylor coefficient about s (Horner's scheme, repeated on the quotient).
void DeviationRhs::TaylorCoefficients(double t, int degree, double* out) const {
  PASSIVEARM_CHECK(degree >= degree_ && degree <= kMaxDegree);
  const double s = t - t0_;
  const int n = size_;
  for (int k = 0; k <= degree; ++k) {
    for (int i = 0; i < n; ++i) out[k * n + i] = k <= degree_ ? c_[k][i] : 0.0;
  }
  for (int pass = 0; pass < degree_; ++pass) {
    for (int j = degree_ - 1; j >= pass; --j) {
      double* a = out + j * n;
      const double* above = a + n;
      for (int i = 0; i < n; ++i) a[i] += s * above[i];
    }
  }
}

// Horner in s for every component at once: the components' chains of dependent
// multiply-adds are independent, so with the degree in the outer loop they overlap.
void DeviationRhs::ToState(double t, const double* z, double* y) const {
  const double s = t - t0_;
  double p[kMaxSize];
  for (int i = 0; i < size_; ++i) p[i] = c_[degree_][i];
  for (int j = degree_ - 1; j >= 0; --j) {
    for (int i = 0; i < size_; ++i) p[i] = p[i] * s + c_[j][i];
  }
  for (int i = 0; i < size_; ++i) y[i] = z[i] + p[i];
}

template <int N>
int DeviationRhs::EvaluateSized(double t, const double* z, double* zdot) noexcept {
  const int n = N > 0 ? N : size_;
  // P and P' at t, by Horner (see ToState), once per t: CVODE's fixed-point iterations
  // evaluate the right-hand side at the same t over and over.
  if (!(t == cached_t_)) {
    const double s = t - t0_;
    for (int i = 0; i < n; ++i) {
      p_[i] = c_[degree_][i];
      dp_[i] = 0.0;
    }
    for (int j = degree_; j >= 1; --j) {
      for (int i = 0; i < n; ++i) {
        dp_[i] = dp_[i] * s + j * c_[j][i];
        p_[i] = p_[i] * s + c_[j - 1][i];
      }
    }
    cached_t_ = t;
  }
  for (int i = 0; i < n; ++i) y_[i] = z[i] + p_[i];
  const int f = inner_->Evaluate(t, y_, zdot);
  for (int i = 0; i < n; ++i) zdot[i] -= dp_[i];
  return f;
}

// The plant's two-link arm has 4 states: its loops unrolled, the same arithmetic.
int DeviationRhs::Evaluate(double t, const double* z, double* zdot) noexcept {
  return size_ == 4 ? EvaluateSized<4>(t, z, zdot) : EvaluateSized<0>(t, z, zdot);
}

}  // namespace passivearm
