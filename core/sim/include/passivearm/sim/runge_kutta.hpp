// Classical fourth-order Runge-Kutta with a fixed step: the fastest plant path. Between samples
// the torque is constant, so the right-hand side is smooth over each interval and a fixed
// step needs neither error control nor restarts.
#pragma once

#include "passivearm/sim/ode_integrator.hpp"

namespace passivearm {

// One classical RK4 step of length h from (t0, y), in place: `evaluate(t, y, ydot)` is the
// right-hand side (0 ok), N the state's size when known when compiling (its loops unroll), else
// 0 and `size` at run time; k1..k4 and tmp hold `size` each. Returns the first non-zero code.
// A template so that a right-hand side known here inlines into its stages (OdeRhs::FusedRk4Step)
// with the very sums of the stage-by-stage path.
template <int N, typename Evaluate>
inline int Rk4Step(Evaluate&& evaluate, int size, double t0, double h, double* y, double* k1,
                   double* k2, double* k3, double* k4, double* tmp) {
  const int n = N > 0 ? N : size;
  int f = evaluate(t0, y, k1);
  if (f == 0) {
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    f = evaluate(t0 + 0.5 * h, tmp, k2);
  }
  if (f == 0) {
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    f = evaluate(t0 + 0.5 * h, tmp, k3);
  }
  if (f == 0) {
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
    f = evaluate(t0 + h, tmp, k4);
  }
  if (f != 0) return f;
  for (int i = 0; i < n; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return 0;
}

class RungeKutta4 {
 public:
  RungeKutta4(int size, OdeRhs* rhs);
  // Integrates y from t to t_out in steps no longer than max_step (equal steps, at least one).
  // Returns the right-hand side's code (0 ok) of the first failing call.
  int Integrate(double t, double t_out, double max_step, double* y, long& steps, long& rhs_evals);

 private:
  int size_;
  OdeRhs* rhs_;
  double k1_[64], k2_[64], k3_[64], k4_[64], tmp_[64];
};

}  // namespace passivearm
