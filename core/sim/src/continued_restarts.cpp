#include "continued_restarts.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

#include "passivearm/model/error.hpp"
#include "serial_vector_ops.hpp"

namespace passivearm {

ContinuedRestarts::ContinuedRestarts(int size, OdeRhs* rhs, N_Vector like,
                                     const IntegratorOptions& options)
    : size_(size), rhs_(rhs), options_(options), deviation_(size, rhs) {
  abstol_ = N_VClone(like);
  derivative_ = N_VClone(like);
  PASSIVEARM_CHECK(abstol_ != nullptr && derivative_ != nullptr);
}

ContinuedRestarts::~ContinuedRestarts() {
  N_VDestroy(abstol_);
  N_VDestroy(derivative_);
}

const double* ContinuedRestarts::abstol() const { return SerialData(abstol_); }

// Goes on with the current piece for one more Advance: true when every |z_i| is within
// kMaxDeviation of the state's scale |y_i| + atol / rtol, after which the tolerances are set
// from the state the last Advance reached; false (re-anchor) otherwise.
bool ContinuedRestarts::GoOn(const double* z) {
  constexpr double kMaxDeviation = 1e-2;
  const double scale = options_.atol / options_.rtol;
  for (int i = 0; i < size_; ++i) {
    if (!(std::abs(z[i]) <= kMaxDeviation * (std::abs(last_y_[i]) + scale))) return false;
  }
  double* a = SerialData(abstol_);
  for (int i = 0; i < size_; ++i) a[i] = options_.rtol * std::abs(last_y_[i]) + options_.atol;
  return true;
}

// The first step of a continued piece over `span`: the deviation's rate is 0 at the start
// (P's slope is the right-hand side's), so one evaluation of it a thousandth of the span in
// gives its second derivative z'', and the step is CVODE's own rule for order 1,
// h = ½ √(2 / ‖z''‖) in the weighted RMS norm (CVODE's estimate costs two to four
// evaluations), at most span / 20. A restart that changes little gets long first steps; a
// large torque jump, which excites the friction's fast modes, a short one instead of
// several failed error tests.
double ContinuedRestarts::FirstStep(double t, double span) {
  first_step_pending_ = false;
  const double longest = span / 20.0, delta = 1e-3 * span;
  double zero[DeviationRhs::kMaxSize] = {}, rate[DeviationRhs::kMaxSize];
  ++evaluations_;
  if (deviation_.Evaluate(t + delta, zero, rate) != 0) return longest;
  const double* a = SerialData(abstol_);
  double sum = 0.0;
  for (int i = 0; i < size_; ++i) {
    const double w = rate[i] / (delta * a[i]);
    sum += w * w;
  }
  const double norm = std::sqrt(sum / size_);
  return norm > 0.0 ? std::min(0.5 * std::sqrt(2.0 / norm), longest) : longest;
}

bool ContinuedRestarts::AtLastState(double t_now, double t, const double* y0) const {
  bool at = have_last_ && t == t_now && last_span_ > 0.0;
  for (int i = 0; at && i < size_; ++i) at = y0[i] == last_y_[i];
  return at;
}

void ContinuedRestarts::Reached(double t_out, double span, const double* z, double* y) {
  last_span_ = span;
  deviation_.ToState(t_out, z, y);
  for (int i = 0; i < size_; ++i) last_y_[i] = y[i];
  have_last_ = true;
}

// A carried restart at (t, y0), the state the last Advance reached, under a changed
// right-hand side f: CVODE goes on with its history of z = y − P, and P takes on the jumps
// the change makes in y', y'' and y''' at t, so that z stays smooth to its third
// derivative (at CVODE's order 2, which holds no third derivative, to its second), as
// CVODE's Nordsieck history assumes. The old derivatives are P's plus the history's
// (CVodeGetDky, exact at t = t_n); the new ones are f(t, y0) and, along the curve
// Y(s) = y0 + s f + s²/2 y''_old, central differences of f(Y(±ε)):
//   y'' = (f₊ − f₋) / 2ε + O(ε²)  (Y's own y'' drops out), and
//   y''' = (f₊ + f₋ − 2f) / ε² − J (y''_old − y'') + O(ε²),
// the last term (the curve's displacement from the true one) by a difference over that
// same displacement, ε²/2 (y''_old − y''): four evaluations (three at order 2). The next
// derivative's jump is left, and with it an error CVODE's estimate does not see, so at
// order 3 and above a restart whose third derivative jumps by more than kMaxCarriedJump
// tolerances over one step of the next interval (h³/6 in the weighted RMS norm) begins a
// continued piece instead (CheckedThird). So do restarts with event functions (CVODE's root
// search holds the old functions' values), at order 1 and where a probe fails. False: not
// carried, nothing changed but the tolerances.
bool ContinuedRestarts::Carry(void* cvode, double t_now, double t, const double* y0,
                              bool has_events, const double* z) {
  constexpr double kProbeFraction = 1e-2;  // ε over the last interval
  const int n = size_;
  const bool history = !has_events && !first_step_pending_ && AtLastState(t_now, t, y0);
  int order = 0;
  double h = 0.0;
  if (!history || CVodeGetLastOrder(cvode, &order) != 0 || order < 2 ||
      CVodeGetCurrentStep(cvode, &h) != 0 || !GoOn(z))
    return false;
  const int matched = std::min(order, 3);  // derivatives carried over
  // Old derivatives y^(k) = k! c_k + z^(k), with c the Taylor coefficients of P about t.
  const int degree = std::max(3, deviation_.degree());
  deviation_.TaylorCoefficients(t, degree, coefficients_);
  double old_d[4][DeviationRhs::kMaxSize];
  const double factorial[4] = {1.0, 1.0, 2.0, 6.0};
  for (int k = 1; k <= matched; ++k) {
    if (CVodeGetDky(cvode, t, k, derivative_) != 0) return false;
    const double* d = SerialData(derivative_);
    for (int i = 0; i < n; ++i) old_d[k][i] = factorial[k] * coefficients_[k * n + i] + d[i];
  }
  double f[DeviationRhs::kMaxSize], f_plus[DeviationRhs::kMaxSize], f_minus[DeviationRhs::kMaxSize],
      point[DeviationRhs::kMaxSize], second[DeviationRhs::kMaxSize];
  const double eps = kProbeFraction * last_span_, half = 0.5 * eps * eps;
  if (!Probe(t, y0, f)) return false;
  for (int i = 0; i < n; ++i) point[i] = y0[i] + eps * f[i] + half * old_d[2][i];
  if (!Probe(t + eps, point, f_plus)) return false;
  for (int i = 0; i < n; ++i) point[i] = y0[i] - eps * f[i] + half * old_d[2][i];
  if (!Probe(t - eps, point, f_minus)) return false;
  for (int i = 0; i < n; ++i) {
    second[i] = (f_plus[i] - f_minus[i]) / (2.0 * eps);
    point[i] = y0[i] + half * (old_d[2][i] - second[i]);
  }
  double third[DeviationRhs::kMaxSize];
  if (matched == 3 && !CheckedThird(t, eps, f, f_plus, f_minus, point, h, old_d[3], third))
    return false;
  const double* fresh[4] = {nullptr, f, second, third};
  for (int k = 1; k <= matched; ++k) {
    double* c = coefficients_ + k * n;
    for (int i = 0; i < n; ++i) c[i] += (fresh[k][i] - old_d[k][i]) / factorial[k];
  }
  deviation_.SetPolynomial(t, degree, coefficients_);
  have_last_ = false;
  carried_ += 1;
  return true;
}

// One evaluation of the right-hand side for a carried restart, counted with the others.
bool ContinuedRestarts::Probe(double t, const double* y, double* ydot) {
  ++evaluations_;
  return rhs_->Evaluate(t, y, ydot) == 0;
}

// Carry's y''' at order >= 3 into `third`, from the probes and one more evaluation at `point`
// (y0 displaced by ε²/2 (y''_old − y'')); false where that evaluation fails or the jump from
// the history's y''' (old_third) is too large to carry.
bool ContinuedRestarts::CheckedThird(double t, double eps, const double* f, const double* f_plus,
                                     const double* f_minus, const double* point, double h,
                                     const double* old_third, double* third) {
  constexpr double kMaxCarriedJump = 100.0;
  const int n = size_;
  const double half = 0.5 * eps * eps;
  double f_shift[DeviationRhs::kMaxSize];
  if (!Probe(t, point, f_shift)) return false;
  const double step = std::min(h, last_span_), gain = step * step * step / 6.0;
  const double* a = SerialData(abstol_);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    third[i] = (f_plus[i] + f_minus[i] - 2.0 * f[i]) / (eps * eps) - (f_shift[i] - f[i]) / half;
    const double w = gain * (third[i] - old_third[i]) / a[i];
    sum += w * w;
  }
  return std::sqrt(sum / n) <= kMaxCarriedJump;
}

// Sets P for a continued restart at (t, y0) and CVODE's state to z = 0. When y0 is the state
// the integrator reached, P continues the previous piece: its Taylor coefficients at t are the
// old polynomial's plus CVODE's Nordsieck history of the deviation, up to the order CVODE last
// used. A piece that ended at a low order keeps the old polynomial's higher coefficients for
// one more piece (they were fresh one piece ago; without them every other piece starts
// badly). Else (a jump of the state) P starts afresh from y0. Either way its value is y0 and
// its slope f(t, y0), the new right-hand side's.
//
// The k-th Nordsieck entry carries an error of about the tolerance over CVODE's step h;
// extrapolated over the next interval S it grows like (S / h)^k. A coefficient is used only
// while that factor stays below kMaxExtrapolationGain, so a piece that ended with tiny steps
// (after an error-test failure) does not hand on a polynomial that runs away.
int ContinuedRestarts::Begin(void* cvode, double t_now, double t, const double* y0, double* z) {
  constexpr double kMaxExtrapolationGain = 100.0;
  const int n = size_;
  const bool history = AtLastState(t_now, t, y0);
  int degree = 1, fresh = 1;
  double last_step = 0.0;
  if (history) {
    int order = 0;
    CVodeGetLastOrder(cvode, &order);
    CVodeGetCurrentStep(cvode, &last_step);  // not shortened to reach t
    fresh = std::max(1, std::min(order, DeviationRhs::kMaxDegree));
    degree = std::max(fresh, fresh_degree_);
    const double* d = SerialData(derivative_);
    double factorial = 1.0, gain = 1.0, carried_gain = 1.0;
    for (int k = 2; k <= degree; ++k) {
      factorial *= k;
      gain *= last_span_ / last_step;
      carried_gain *= 2.0 * last_span_ / fresh_step_;
      if (k <= fresh ? gain > kMaxExtrapolationGain : carried_gain > kMaxExtrapolationGain) {
        degree = k - 1;
        fresh = std::min(fresh, degree);
        break;
      }
      double* c = coefficients_ + k * n;
      deviation_.TaylorCoefficient(k, t, c);
      if (k > fresh) continue;
      if (CVodeGetDky(cvode, t, k, derivative_) != 0) {
        degree = fresh = k - 1;
        break;
      }
      for (int i = 0; i < n; ++i) c[i] += d[i] / factorial;
    }
  }
  fresh_degree_ = fresh;
  fresh_step_ = last_step;
  have_last_ =
      false;  // the history is used once: a second restart before any Advance starts afresh
  for (int i = 0; i < n; ++i) coefficients_[i] = y0[i];
  const int f = rhs_->Evaluate(t, y0, coefficients_ + n);
  ++evaluations_;
  if (f != 0) return f;
  deviation_.SetPolynomial(t, degree, coefficients_);
  double* a = SerialData(abstol_);
  for (int i = 0; i < n; ++i) {
    z[i] = 0.0;
    a[i] = options_.rtol * std::abs(y0[i]) + options_.atol;
  }
  first_step_pending_ = true;
  return 0;
}

}  // namespace passivearm
