// How a CVODE piece begins, goes on and restarts with continued and carried restarts
// (ode_integrator.hpp, IntegratorOptions::restart). On such a piece CVODE integrates the
// deviation z = y − P from a polynomial P (deviation_rhs.hpp); this class holds P and what it
// is built from (the state the last Advance reached, CVODE's history read through
// CVodeGetDky), sets CVODE's state z where a piece begins, and the absolute tolerances the
// error weights are computed from. CVODE itself (creation, re-initialisation, stepping) stays
// with the integrator. Private to core/sim: only ode_integrator.cpp includes it.
#pragma once

#include <sundials/sundials_nvector.h>

#include "passivearm/sim/deviation_rhs.hpp"
#include "passivearm/sim/ode_integrator.hpp"

namespace passivearm {

class ContinuedRestarts {
 public:
  // `rhs` is the ODE's right-hand side and must outlive this object; `like` is a vector of the
  // state's length (cloned for the tolerances and the history's derivatives).
  ContinuedRestarts(int size, OdeRhs* rhs, N_Vector like, const IntegratorOptions& options);
  ~ContinuedRestarts();
  ContinuedRestarts(const ContinuedRestarts&) = delete;
  ContinuedRestarts& operator=(const ContinuedRestarts&) = delete;

  // CVODE's right-hand side on these pieces.
  DeviationRhs* deviation() { return &deviation_; }
  // rtol |y_i| + atol at the state where the piece began or last went on, per component.
  const double* abstol() const;

  // A restart at (t, y0) of the CVODE solver `cvode`, which stands at t_now with state z
  // (z is CVODE's own vector; Begin writes it). Carry: a carried restart, CVODE not
  // re-initialised (the rules are in the .cpp); true when carried, with P changed and z as it
  // was. Begin: a new piece, P set (continuing the last one where y0 is the state it reached)
  // and z = 0, for the caller to re-initialise CVODE with; returns the right-hand side's code
  // at (t, y0), 0 when it succeeded (else nothing but the history is changed).
  bool Carry(void* cvode, double t_now, double t, const double* y0, bool has_events,
             const double* z);
  int Begin(void* cvode, double t_now, double t, const double* y0, double* z);
  // Before an Advance that no restart preceded: true to go on with the piece (the tolerances
  // set from the state last reached), false when P must be re-anchored first (a restart at
  // last_state()).
  bool GoOn(const double* z);
  // A piece began and no Advance ran since: its first step is still to be chosen.
  bool first_step_pending() const { return first_step_pending_; }
  // The first step of that piece over `span` from t (and the pending flag cleared).
  double FirstStep(double t, double span);
  void Advancing() { first_step_pending_ = false; }
  // CVODE reached t_out, `span` after the last stop, with state z: y = z + P there, kept as
  // the state the next restart may continue from.
  void Reached(double t_out, double span, const double* z, double* y);
  const double* last_state() const { return last_y_; }

  long evaluations() const { return evaluations_; }  // right-hand sides called here
  long carried() const { return carried_; }          // restarts carried through

 private:
  // A restart at (t, y0) goes on from the state the last Advance reached (at t_now, the
  // integrator's time), not yet used by a restart: neither time nor state jumped.
  bool AtLastState(double t_now, double t, const double* y0) const;
  bool Probe(double t, const double* y, double* ydot);
  bool CheckedThird(double t, double eps, const double* f, const double* f_plus,
                    const double* f_minus, const double* point, double h, const double* old_third,
                    double* third);

  int size_;
  OdeRhs* rhs_;
  IntegratorOptions options_;
  DeviationRhs deviation_;
  N_Vector abstol_ = nullptr, derivative_ = nullptr;
  double coefficients_[(DeviationRhs::kMaxDegree + 1) * DeviationRhs::kMaxSize] = {};
  double last_y_[DeviationRhs::kMaxSize] = {};  // the state the last Advance reached
  bool have_last_ = false;
  int fresh_degree_ = 0;     // coefficients of P refreshed from CVODE's history
  double fresh_step_ = 0.0;  // CVODE's step size when they were
  double last_span_ = 0.0;   // length of the last Advance
  bool first_step_pending_ = false;
  long evaluations_ = 0;
  long carried_ = 0;
};

}  // namespace passivearm
