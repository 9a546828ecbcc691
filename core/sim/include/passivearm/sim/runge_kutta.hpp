// Classical fourth-order Runge-Kutta with a fixed step: the fastest plant path. Between samples
// the torque is constant, so the right-hand side is smooth over each interval and a fixed
// step needs neither error control nor restarts.
#pragma once

#include "passivearm/sim/ode_integrator.hpp"

namespace passivearm {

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
