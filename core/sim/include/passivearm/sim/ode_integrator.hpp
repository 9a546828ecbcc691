// The ODE integrators of the plant, all from SUNDIALS 6.4 (this file pair, the kernels it
// installs, core/sim/src/serial_vector_ops, dense_solver_ops and fixed_point_solver_ops, and
// core/sim/src/continued_restarts, which builds the continued and carried restarts, are the
// only places that touch the SUNDIALS API; every handle is owned by an RAII type inside them).
//
// - kCvodeAdams: CVODE, Adams-Moulton with fixed-point iteration (the reference integrator).
// - kCvodeBdf:   CVODE, BDF with Newton iteration and a dense linear solver (stiff plants).
// - kArkodeErk:  ARKODE ERKStep, explicit Dormand-Prince 5(4), adaptive or with a fixed step.
// - kRk4:        passivearm's own classical Runge-Kutta 4 with a fixed step (runge_kutta.hpp),
//                the fastest path: no SUNDIALS overhead on a 4-state system.
//
// A restart (Reset) follows every discontinuity of the right-hand side; on the CVODE paths it
// is either cold (CVODE re-initialised at (t, y), order 1, its own first step) or continued:
// CVODE then integrates the deviation from the previous piece's interpolating polynomial, with
// the polynomial's slope set to the new right-hand side (deviation_rhs.hpp). It is the same ODE
// at the same tolerances; on the paper's arm with a 2 ms sample it needs about a sixth fewer
// steps and a quarter fewer right-hand sides, because the first steps after the restart no
// longer have to resolve the whole curve. An Advance() that no Reset() preceded (the
// right-hand side did not change) goes on with CVODE's history; the polynomial is re-anchored
// only once the deviation from it is no longer small against the state.
// A carried restart (opt-in) does not re-initialise CVODE where the state did not jump (a new
// torque at the state the last Advance() reached): the jumps of y', y'' and y''' that the new
// right-hand side makes there (its slope, and central differences along its Taylor curve) are
// added to the polynomial, so the deviation stays smooth and CVODE goes on at its order and
// step size. Where that third-derivative jump is large, with event functions, after a jump of
// the state or at order 1, it begins a continued piece instead.
// docs/architecture.md, "The plant's integrators", has the details and the numbers.
//
// The right-hand side is an OdeRhs; its Evaluate() is called from C and must not throw (it is
// noexcept, and returns a code: 0 ok, > 0 recoverable, < 0 fatal).
#pragma once

#include <memory>
#include <string>

#include "passivearm/model/named_enum.hpp"

namespace passivearm {

class OdeRhs {
 public:
  virtual ~OdeRhs() = default;
  virtual int Evaluate(double t, const double* y, double* ydot) noexcept = 0;
  // The event functions g_k(t, y), k below the integrator's num_roots: AdvanceToEvent stops
  // where one falls through zero (from > 0 to <= 0). Called from C: returns 0, or non-zero
  // to fail the step.
  virtual int EvaluateRoots(double /*t*/, const double* /*y*/, double* /*g*/) noexcept { return 0; }
  // One classical RK4 step of length h from (t0, y), in place, with Evaluate inlined into the
  // stages (runge_kutta.hpp's Rk4Step, the same sums as stage by stage): rk4 asks for it first,
  // and a right-hand side that has none for the present state returns false. *code is
  // Evaluate's first non-zero code, or 0.
  virtual bool FusedRk4Step(double /*t0*/, double /*h*/, double* /*y*/, int* /*code*/) noexcept {
    return false;
  }
};

enum class IntegratorMethod { kCvodeAdams, kCvodeBdf, kArkodeErk, kRk4 };
enum class RestartMode { kContinued, kCold, kCarried };

constexpr std::array<NamedValue<IntegratorMethod>, 4> EnumNames(IntegratorMethod) {
  return {{{IntegratorMethod::kCvodeAdams, "cvode_adams"},
           {IntegratorMethod::kCvodeBdf, "cvode_bdf"},
           {IntegratorMethod::kArkodeErk, "arkode_erk"},
           {IntegratorMethod::kRk4, "rk4"}}};
}
constexpr std::array<NamedValue<RestartMode>, 3> EnumNames(RestartMode) {
  return {{{RestartMode::kContinued, "continued"},
           {RestartMode::kCold, "cold"},
           {RestartMode::kCarried, "carried"}}};
}
const char* ToString(IntegratorMethod method);
// "cvode_adams", "cvode_bdf", "arkode_erk", "rk4"; throws InvalidInput naming `field`.
IntegratorMethod ParseIntegratorMethod(const std::string& name, const std::string& field);
const char* ToString(RestartMode mode);
// "continued", "cold", "carried"; throws InvalidInput naming `field`.
RestartMode ParseRestartMode(const std::string& name, const std::string& field);

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kCvodeAdams;
  double rtol = 1e-12;  // relative tolerance (adaptive methods)
  double atol = 1e-12;  // absolute tolerance, rad and rad/s
  // kArkodeErk: a fixed step in s (0: adaptive with rtol/atol); it is shortened at sample
  // instants. kRk4: the longest step (0: one step per Advance()); each Advance() is split
  // into equal steps.
  double fixed_step = 0.0;
  long max_steps = 100000;  // per Advance()
  // CVODE paths: how a restart begins (see above). With kContinued and kCarried the error
  // weights are 1 / (rtol |y_i| + atol) at the state where the piece began or last went on.
  RestartMode restart = RestartMode::kContinued;
  // First step after every restart, s. 0: CVODE's own estimate on cold restarts (a few extra
  // right-hand-side calls); on continued ones the order-1 step the deviation's second
  // derivative allows (one extra call), at most a twentieth of the first interval.
  double initial_step = 0.0;

  // Config keys: `integrator` is the method.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("integrator", &method);
    a->Visit("rtol", &rtol);
    a->Visit("atol", &atol);
    a->Visit("fixed_step", &fixed_step);
    a->Visit("max_steps", &max_steps);
    a->Visit("restart", &restart);
    a->Visit("initial_step", &initial_step);
  }
  void Validate() const;  // throws InvalidInput naming the field
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;  // including the slope at each continued restart
  long reinits = 0;
  long carried = 0;  // restarts carried through without re-initialising (kCarried)
};

class OdeIntegrator {
 public:
  // `rhs` must outlive the integrator. With num_roots > 0 the method must be a CVODE one: its
  // root finding locates the events of rhs->EvaluateRoots (InvalidInput naming `integrator`).
  OdeIntegrator(int size, OdeRhs* rhs, const IntegratorOptions& options, int num_roots = 0);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  // Restarts the method at (t, y): call after every discontinuity (new torque, brake switch).
  // Returns false with error() set on failure.
  bool Reset(double t, const double* y);
  // Integrates to exactly t_out and writes the state to y. Returns false with error() set.
  // With event functions use AdvanceToEvent (calling this one then is an internal error,
  // checked).
  bool Advance(double t_out, double* y) { return AdvanceToEvent(t_out, y, nullptr); }
  // Integrates to t_out, or to the first event before it (located by CVODE to its tolerance):
  // *t_reached is where it stopped and y the state there; event(k) says whether g_k fired.
  bool AdvanceToEvent(double t_out, double* y, double* t_reached);
  bool event(int k) const;

  const std::string& error() const;
  IntegratorStats stats() const;
  const IntegratorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace passivearm
