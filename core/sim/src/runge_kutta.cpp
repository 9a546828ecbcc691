#include "passivearm/sim/runge_kutta.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {

RungeKutta4::RungeKutta4(int size, OdeRhs* rhs) : size_(size), rhs_(rhs) {
  PASSIVEARM_CHECK(size > 0 && size <= 64 && rhs != nullptr);
}

namespace {

// The stage-by-stage step through the virtual right-hand side.
template <int N>
int Step(OdeRhs* rhs, int size, double t0, double h, double* y, double* k1, double* k2, double* k3,
         double* k4, double* tmp) {
  const auto evaluate = [rhs](double t, const double* x, double* xdot) {
    return rhs->Evaluate(t, x, xdot);
  };
  return Rk4Step<N>(evaluate, size, t0, h, y, k1, k2, k3, k4, tmp);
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
    const double t0 = t + s * h;
    int f;
    if (!rhs_->FusedRk4Step(t0, h, y, &f))
      f = step(rhs_, size_, t0, h, y, k1_, k2_, k3_, k4_, tmp_);
    rhs_evals += 4;
    if (f != 0) return f;
    ++steps;
  }
  return 0;
}

}  // namespace passivearm
