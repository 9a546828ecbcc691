#include "passivearm/sim/runge_kutta.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {

RungeKutta4::RungeKutta4(int size, OdeRhs* rhs) : size_(size), rhs_(rhs) {
  PASSIVEARM_CHECK(size > 0 && size <= 64 && rhs != nullptr);
}

namespace {

// One classical RK4 step of length h from (t0, y), in place; N the state's size when known
// when compiling (its loops unroll), else 0 and `size` at run time. Returns the right-hand
// side's code.
template <int N>
int Step(OdeRhs* rhs, int size, double t0, double h, double* y, double* k1, double* k2, double* k3,
         double* k4, double* tmp) {
  const int n = N > 0 ? N : size;
  int f = rhs->Evaluate(t0, y, k1);
  if (f == 0) {
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    f = rhs->Evaluate(t0 + 0.5 * h, tmp, k2);
  }
  if (f == 0) {
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    f = rhs->Evaluate(t0 + 0.5 * h, tmp, k3);
  }
  if (f == 0) {
    for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
    f = rhs->Evaluate(t0 + h, tmp, k4);
  }
  if (f != 0) return f;
  for (int i = 0; i < n; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return 0;
}

}  // namespace

int RungeKutta4::Integrate(double t, double t_out, double max_step, double* y, long& steps,
                           long& rhs_evals) {
  const double span = t_out - t;
  const long count =
      max_step > 0.0 ? std::max(1L, static_cast<long>(std::ceil(span / max_step - 1e-9))) : 1L;
  const double h = span / static_cast<double>(count);
  // The two-joint plant's state, without and with the energy it tracks, at fixed size.
  const auto step = size_ == 4 ? &Step<4> : size_ == 5 ? &Step<5> : &Step<0>;
  for (long s = 0; s < count; ++s) {
    const int f = step(rhs_, size_, t + s * h, h, y, k1_, k2_, k3_, k4_, tmp_);
    rhs_evals += 4;
    if (f != 0) return f;
    ++steps;
  }
  return 0;
}

}  // namespace passivearm
