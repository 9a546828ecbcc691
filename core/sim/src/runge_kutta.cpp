#include "passivearm/sim/runge_kutta.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {

RungeKutta4::RungeKutta4(int size, OdeRhs* rhs) : size_(size), rhs_(rhs) {
  PASSIVEARM_CHECK(size > 0 && size <= 64 && rhs != nullptr);
}

int RungeKutta4::Integrate(double t, double t_out, double max_step, double* y, long& steps,
                           long& rhs_evals) {
  const double span = t_out - t;
  const long count =
      max_step > 0.0 ? std::max(1L, static_cast<long>(std::ceil(span / max_step - 1e-9))) : 1L;
  const double h = span / static_cast<double>(count);
  const int n = size_;
  for (long s = 0; s < count; ++s) {
    const double t0 = t + s * h;
    int f = rhs_->Evaluate(t0, y, k1_);
    if (f == 0) {
      for (int i = 0; i < n; ++i) tmp_[i] = y[i] + 0.5 * h * k1_[i];
      f = rhs_->Evaluate(t0 + 0.5 * h, tmp_, k2_);
    }
    if (f == 0) {
      for (int i = 0; i < n; ++i) tmp_[i] = y[i] + 0.5 * h * k2_[i];
      f = rhs_->Evaluate(t0 + 0.5 * h, tmp_, k3_);
    }
    if (f == 0) {
      for (int i = 0; i < n; ++i) tmp_[i] = y[i] + h * k3_[i];
      f = rhs_->Evaluate(t0 + h, tmp_, k4_);
    }
    rhs_evals += 4;
    if (f != 0) return f;
    for (int i = 0; i < n; ++i) y[i] += h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    ++steps;
  }
  return 0;
}

}  // namespace passivearm
