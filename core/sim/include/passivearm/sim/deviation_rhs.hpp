// The deviation of an ODE's solution from a known polynomial: for y' = f(t, y) and a polynomial
// P(s) = c_0 + c_1 s + ... + c_d s^d in s = t - t0, the deviation z = y - P(t - t0) obeys
//
//   z' = f(t, z + P(t - t0)) - P'(t - t0),   z(t0) = y(t0) - c_0.
//
// It is the same ODE written in other coordinates: integrating z and adding P back gives y.
// The integrator uses it for continued restarts (ode_integrator.hpp): when P already follows
// the solution closely, z and its derivatives are small, and a multistep method that starts at
// order 1 after a discontinuity can take long first steps at the same tolerance.
#pragma once

#include <limits>

#include "passivearm/sim/ode_integrator.hpp"

namespace passivearm {

class DeviationRhs final : public OdeRhs {
 public:
  static constexpr int kMaxSize = 64;
  static constexpr int kMaxDegree = 12;  // CVODE's Adams methods go up to order 12

  // `inner` must outlive this object. Starts with P = 0 (z = y).
  DeviationRhs(int size, OdeRhs* inner);

  // P(s) with coefficients[k * size + i] = c_k[i], k = 0..degree, about t0.
  void SetPolynomial(double t0, int degree, const double* coefficients);
  int degree() const { return degree_; }
  double t0() const { return t0_; }

  // out = P^(k)(t - t0) / k!, the k-th Taylor coefficient of P about t (0 beyond the degree).
  void TaylorCoefficient(int k, double t, double* out) const;
  // All of them at once, out[k * size + i] for k = 0..degree (degree at least P's; 0 beyond
  // P's), by repeated synthetic division in O(degree²) without the binomials: what
  // TaylorCoefficient gives for each k, to rounding.
  void TaylorCoefficients(double t, int degree, double* out) const;
  // y = z + P(t - t0).
  void ToState(double t, const double* z, double* y) const;

  int Evaluate(double t, const double* z, double* zdot) noexcept override;

 private:
  // Evaluate with the size known at compile time (N > 0: the plant's 4 states) or not (N = 0).
  template <int N>
  int EvaluateSized(double t, const double* z, double* zdot) noexcept;

  int size_;
  OdeRhs* inner_;
  int degree_ = 0;
  double t0_ = 0.0;
  double c_[kMaxDegree + 1][kMaxSize] = {};
  double y_[kMaxSize] = {};
  // P(t − t0) and P'(t − t0) at cached_t_ (NaN: none).
  double cached_t_ = std::numeric_limits<double>::quiet_NaN();
  double p_[kMaxSize] = {}, dp_[kMaxSize] = {};
};

}  // namespace passivearm
