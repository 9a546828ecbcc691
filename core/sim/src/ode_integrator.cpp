#include "passivearm/sim/ode_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_math.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "continued_restarts.hpp"
#include "dense_solver_ops.hpp"
#include "fixed_point_solver_ops.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/sim/deviation_rhs.hpp"
#include "passivearm/sim/runge_kutta.hpp"
#include "serial_vector_ops.hpp"

namespace passivearm {
namespace {

// RAII owners of SUNDIALS handles.
struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(_generic_SUNNonlinearSolver* s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct ErkDeleter {
  void operator()(void* mem) const { ERKStepFree(&mem); }
};

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<_generic_N_Vector, VectorDeleter>;
using MatrixPtr = std::unique_ptr<_generic_SUNMatrix, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter>;
using NonlinearSolverPtr = std::unique_ptr<_generic_SUNNonlinearSolver, NonlinearSolverDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;
using ErkPtr = std::unique_ptr<void, ErkDeleter>;

// ARKODE's right-hand-side callback (user data: the OdeRhs, whose Evaluate is noexcept).
int RhsTrampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* rhs = static_cast<OdeRhs*>(user);
  return rhs->Evaluate(t, SerialData(y), SerialData(ydot));
}

// What CVODE's callbacks receive: the right-hand side it integrates and, for the Jacobian, the
// solver itself (its error weights and step size).
struct CvodeCallbackData {
  OdeRhs* rhs = nullptr;
  void* cvode = nullptr;
  long jacobian_rhs = 0;  // right-hand-side calls of the difference-quotient Jacobian
  // Event functions: the original ODE's, so on continued pieces CVODE's deviation z is
  // mapped back to the state y = z + P(t) first.
  OdeRhs* events = nullptr;
  const DeviationRhs* deviation = nullptr;  // null on cold pieces
  double state[DeviationRhs::kMaxSize] = {};
  // Continued pieces: the absolute tolerance of each deviation component (rtol |y| + atol at
  // the state the piece last went on from), read by ContinuedErrorWeights.
  const double* abstol = nullptr;
};

int CvodeRhsTrampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CvodeCallbackData*>(user);
  return d->rhs->Evaluate(t, SerialData(y), SerialData(ydot));
}

int CvodeRootTrampoline(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* d = static_cast<CvodeCallbackData*>(user);
  const double* state = SerialData(y);
  if (d->deviation) {
    d->deviation->ToState(t, state, d->state);
    state = d->state;
  }
  return d->events->EvaluateRoots(t, state, g);
}

// CVODE's error weights on continued pieces, 1 / abstol_i: what CVODE's own would compute at
// rtol 0 (bit for bit), but from tolerances that may change between calls to CVode (calling
// CVodeSVtolerances between steps leaves the solver without its weight function's data).
int ContinuedErrorWeights(N_Vector /*z*/, N_Vector ewt, void* user) {
  const auto* d = static_cast<const CvodeCallbackData*>(user);
  double* w = NV_DATA_S(ewt);
  for (sunindextype i = 0, n = NV_LENGTH_S(ewt); i < n; ++i) {
    if (!(d->abstol[i] > 0.0)) return -1;
    w[i] = 1.0 / d->abstol[i];
  }
  return 0;
}

// The dense difference-quotient Jacobian of CVODE's linear solver interface (cvLsDenseDQJac,
// same increments), written here because SUNDIALS' own clones a vector header at every
// evaluation, and runs unoptimised: column j is (f(y + inc e_j) - f(y)) / inc with
// inc = max(sqrt(u) |y_j|, min_inc / ewt_j).
int DifferenceJacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                       N_Vector f_plus, N_Vector ewt, N_Vector /*tmp3*/) {
  auto* d = static_cast<CvodeCallbackData*>(user);
  if (CVodeGetErrWeights(d->cvode, ewt) != 0) return -1;
  double h = 0.0;
  CVodeGetCurrentStep(d->cvode, &h);
  const sunindextype n = NV_LENGTH_S(y);
  const double uround = std::numeric_limits<double>::epsilon(), srur = std::sqrt(uround);
  const double fnorm = N_VWrmsNorm(fy, ewt);
  const double min_inc =
      fnorm != 0.0 ? 1000.0 * std::abs(h) * uround * static_cast<double>(n) * fnorm : 1.0;
  double* yd = NV_DATA_S(y);
  const double* w = NV_DATA_S(ewt);
  const double* f0 = NV_DATA_S(fy);
  const double* f1 = NV_DATA_S(f_plus);
  for (sunindextype j = 0; j < n; ++j) {
    const double saved = yd[j];
    const double inc = std::max(srur * std::abs(saved), min_inc / w[j]);
    yd[j] += inc;
    const int f = d->rhs->Evaluate(t, yd, NV_DATA_S(f_plus));
    ++d->jacobian_rhs;
    yd[j] = saved;
    if (f != 0) return f;
    const double inc_inv = 1.0 / inc;
    double* column = SUNDenseMatrix_Column(J, j);
    for (sunindextype i = 0; i < n; ++i) column[i] = inc_inv * (f1[i] - f0[i]);
  }
  return 0;
}

// The solvers' own error and warning messages, kept for the failure message instead of going
// to stderr (where they would interleave with a sweep's progress bar). A fixed buffer: the
// handler is called from C and must neither throw nor allocate.
struct SolverMessage {
  char text[320] = {};
};

void KeepSolverMessage(int /*error_code*/, const char* module, const char* function, char* msg,
                       void* user) {
  auto* m = static_cast<SolverMessage*>(user);
  std::snprintf(m->text, sizeof(m->text), "%s %s: %s", module ? module : "",
                function ? function : "", msg ? msg : "");
}

}  // namespace

const char* ToString(IntegratorMethod method) { return NameOf(method); }

IntegratorMethod ParseIntegratorMethod(const std::string& name, const std::string& field) {
  return ParseName<IntegratorMethod>(name, field);
}

const char* ToString(RestartMode mode) { return NameOf(mode); }

RestartMode ParseRestartMode(const std::string& name, const std::string& field) {
  return ParseName<RestartMode>(name, field);
}

void IntegratorOptions::Validate() const {
  Require(std::isfinite(rtol) && rtol > 0.0 && rtol < 1.0, "rtol", "a tolerance in (0, 1)", rtol);
  Require(std::isfinite(atol) && atol > 0.0, "atol", "a tolerance > 0", atol);
  Require(std::isfinite(fixed_step) && fixed_step >= 0.0, "fixed_step", "a step >= 0 s",
          fixed_step);
  Require(fixed_step == 0.0 || method == IntegratorMethod::kArkodeErk ||
              method == IntegratorMethod::kRk4,
          "fixed_step", "0 unless the method is arkode_erk or rk4", fixed_step);
  Require(max_steps > 0, "max_steps", "a count > 0", max_steps);
  Require(std::isfinite(initial_step) && initial_step >= 0.0, "initial_step", "a step >= 0 s",
          initial_step);
}

struct OdeIntegrator::Impl {
  static constexpr int kMaxRoots = 16;
  int size = 0;
  int num_roots = 0;
  int roots_found[kMaxRoots] = {};
  OdeRhs* rhs = nullptr;
  IntegratorOptions options;
  ContextPtr context;
  VectorPtr y;
  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  NonlinearSolverPtr nonlinear_solver;
  CvodePtr cvode;
  ErkPtr erk;
  std::unique_ptr<RungeKutta4> rk4;
  long rk_steps = 0, rk_rhs = 0;
  // Continued and carried restarts: CVODE's state is the deviation from a polynomial.
  std::unique_ptr<ContinuedRestarts> restarts;
  bool initialised = false;
  double t = 0.0;
  std::string error;
  SolverMessage solver_message;
  CvodeCallbackData callback;
  IntegratorStats done;  // counters of the runs before the last re-initialisation

  bool Fail(const std::string& what, int flag) {
    error = what + " failed with flag " + std::to_string(flag);
    if (solver_message.text[0] != '\0') error += " (" + std::string(solver_message.text) + ")";
    return false;
  }

  IntegratorStats Current() const {
    IntegratorStats s = done;
    long steps = 0, rhs_evals = 0;
    if (cvode) {
      CVodeGetNumSteps(cvode.get(), &steps);
      CVodeGetNumRhsEvals(cvode.get(), &rhs_evals);
    } else if (erk) {
      ERKStepGetNumSteps(erk.get(), &steps);
      ERKStepGetNumRhsEvals(erk.get(), &rhs_evals);
    } else {
      steps = rk_steps;
      rhs_evals = rk_rhs;
    }
    s.steps += steps;
    s.rhs_evals += rhs_evals;
    return s;
  }

  bool Continued() const {
    return cvode != nullptr &&
           (options.restart == RestartMode::kContinued || options.restart == RestartMode::kCarried);
  }
};

OdeIntegrator::OdeIntegrator(int size, OdeRhs* rhs, const IntegratorOptions& options, int num_roots)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  Require(size > 0, "size", "a state size > 0", size);
  PASSIVEARM_CHECK(rhs != nullptr);
  PASSIVEARM_CHECK(num_roots >= 0 && num_roots <= Impl::kMaxRoots);
  Require(num_roots == 0 || options.method == IntegratorMethod::kCvodeAdams ||
              options.method == IntegratorMethod::kCvodeBdf,
          "integrator", "cvode_adams or cvode_bdf (events are located by CVODE's root finding)",
          ToString(options.method));
  impl_->num_roots = num_roots;
  impl_->size = size;
  impl_->rhs = rhs;
  impl_->options = options;
  SUNContext ctx = nullptr;
  PASSIVEARM_CHECK(SUNContext_Create(nullptr, &ctx) == 0);
  impl_->context.reset(ctx);
  impl_->y.reset(N_VNew_Serial(size, ctx));
  PASSIVEARM_CHECK(impl_->y != nullptr);
  // Every vector CVODE or ARKODE makes is a clone of this one and inherits its operations.
  InstallCompiledSerialOps(impl_->y.get());
  N_VConst(0.0, impl_->y.get());
}

OdeIntegrator::~OdeIntegrator() {
  // Solvers reference the context: free them first, the context last.
  if (impl_) {
    impl_->cvode.reset();
    impl_->erk.reset();
    impl_->restarts.reset();
    impl_->nonlinear_solver.reset();
    impl_->linear_solver.reset();
    impl_->matrix.reset();
    impl_->y.reset();
    impl_->context.reset();
  }
}

bool OdeIntegrator::Reset(double t, const double* y0) {
  Impl& s = *impl_;
  const IntegratorOptions& o = s.options;
  const bool continued =
      (o.restart == RestartMode::kContinued || o.restart == RestartMode::kCarried) &&
      (o.method == IntegratorMethod::kCvodeAdams || o.method == IntegratorMethod::kCvodeBdf);
  if (continued) {
    if (!s.restarts) s.restarts = std::make_unique<ContinuedRestarts>(s.size, s.rhs, s.y.get(), o);
    double* z = SerialData(s.y.get());
    if (o.restart == RestartMode::kCarried && s.initialised &&
        s.restarts->Carry(s.cvode.get(), s.t, t, y0, s.num_roots > 0, z)) {
      s.t = t;
      return true;
    }
    const int f = s.restarts->Begin(s.cvode.get(), s.t, t, y0, z);
    if (f != 0) return s.Fail("the right-hand side at the restart", f);
  } else {
    double* y = SerialData(s.y.get());
    for (int i = 0; i < s.size; ++i) y[i] = y0[i];
  }
  s.t = t;
  if (o.method == IntegratorMethod::kRk4) {
    if (!s.rk4) {
      s.rk4 = std::make_unique<RungeKutta4>(s.size, s.rhs);
      s.initialised = true;
    } else {
      s.done.reinits += 1;
    }
    return true;
  }
  if (!s.initialised) {
    SUNContext ctx = s.context.get();
    if (o.method == IntegratorMethod::kArkodeErk) {
      s.erk.reset(ERKStepCreate(RhsTrampoline, t, s.y.get(), ctx));
      if (!s.erk) return s.Fail("ERKStepCreate", -1);
      void* mem = s.erk.get();
      int f = ERKStepSetUserData(mem, s.rhs);
      if (f == 0) f = ERKStepSetErrHandlerFn(mem, KeepSolverMessage, &s.solver_message);
      if (f == 0) f = ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5);
      if (f == 0) f = ERKStepSStolerances(mem, o.rtol, o.atol);
      if (f == 0) f = ERKStepSetMaxNumSteps(mem, o.max_steps);
      if (f == 0 && o.fixed_step > 0.0) f = ERKStepSetFixedStep(mem, o.fixed_step);
      if (f == 0 && o.fixed_step == 0.0 && o.initial_step > 0.0)
        f = ERKStepSetInitStep(mem, o.initial_step);
      if (f != 0) return s.Fail("ERKStep set-up", f);
    } else {
      const bool adams = o.method == IntegratorMethod::kCvodeAdams;
      s.cvode.reset(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx));
      if (!s.cvode) return s.Fail("CVodeCreate", -1);
      void* mem = s.cvode.get();
      int f = CVodeSetErrHandlerFn(mem, KeepSolverMessage, &s.solver_message);
      if (f == 0) f = CVodeInit(mem, CvodeRhsTrampoline, t, s.y.get());
      s.callback.rhs = continued ? static_cast<OdeRhs*>(s.restarts->deviation()) : s.rhs;
      s.callback.cvode = mem;
      s.callback.events = s.rhs;
      s.callback.deviation = continued ? s.restarts->deviation() : nullptr;
      if (f == 0) f = CVodeSetUserData(mem, &s.callback);
      if (f == 0 && s.num_roots > 0) {
        // Only falls through zero are events (a function that starts at 0 and rises is not).
        int directions[Impl::kMaxRoots];
        for (int k = 0; k < s.num_roots; ++k) directions[k] = -1;
        f = CVodeRootInit(mem, s.num_roots, CvodeRootTrampoline);
        if (f == 0) f = CVodeSetRootDirection(mem, directions);
        if (f == 0) f = CVodeSetNoInactiveRootWarn(mem);
      }
      if (f == 0) {
        s.callback.abstol = continued ? s.restarts->abstol() : nullptr;
        f = continued ? CVodeWFtolerances(mem, ContinuedErrorWeights)
                      : CVodeSStolerances(mem, o.rtol, o.atol);
      }
      if (f == 0) f = CVodeSetMaxNumSteps(mem, o.max_steps);
      if (f == 0 && o.initial_step > 0.0) f = CVodeSetInitStep(mem, o.initial_step);
      if (f != 0) return s.Fail("CVode set-up", f);
      if (adams) {
        // Adams needs the fixed-point solver set explicitly.
        s.nonlinear_solver.reset(SUNNonlinSol_FixedPoint(s.y.get(), 0, ctx));
        InstallCompiledFixedPointOps(s.nonlinear_solver.get());
        f = CVodeSetNonlinearSolver(mem, s.nonlinear_solver.get());
      } else {
        s.matrix.reset(SUNDenseMatrix(s.size, s.size, ctx));
        // Before CVodeSetLinearSolver, which clones the matrix for the saved Jacobian.
        InstallCompiledDenseMatrixOps(s.matrix.get());
        s.linear_solver.reset(SUNLinSol_Dense(s.y.get(), s.matrix.get(), ctx));
        InstallCompiledDenseSolverOps(s.linear_solver.get());
        f = CVodeSetLinearSolver(mem, s.linear_solver.get(), s.matrix.get());
        if (f == 0) f = CVodeSetJacFn(mem, DifferenceJacobian);
        if (f == 0) {
          s.nonlinear_solver.reset(SUNNonlinSol_Newton(s.y.get(), ctx));
          f = CVodeSetNonlinearSolver(mem, s.nonlinear_solver.get());
        }
      }
      if (f != 0) return s.Fail("CVode solver set-up", f);
    }
    s.initialised = true;
    return true;
  }
  s.done = s.Current();
  s.done.reinits += 1;
  int f;
  if (s.erk) {
    f = ERKStepReInit(s.erk.get(), RhsTrampoline, t, s.y.get());
    if (f == 0 && o.fixed_step > 0.0) f = ERKStepSetFixedStep(s.erk.get(), o.fixed_step);
    if (f == 0 && o.fixed_step == 0.0 && o.initial_step > 0.0)
      f = ERKStepSetInitStep(s.erk.get(), o.initial_step);
  } else {
    f = CVodeReInit(s.cvode.get(), t, s.y.get());
    if (f == 0 && o.initial_step > 0.0) {
      f = CVodeSetInitStep(s.cvode.get(), o.initial_step);
    }
  }
  if (f != 0) return s.Fail("re-initialisation", f);
  return true;
}

bool OdeIntegrator::event(int k) const {
  PASSIVEARM_CHECK(k >= 0 && k < impl_->num_roots);
  return impl_->roots_found[k] != 0;
}

bool OdeIntegrator::AdvanceToEvent(double t_out, double* y_out, double* t_stop) {
  Impl& s = *impl_;
  PASSIVEARM_CHECK(s.initialised);
  PASSIVEARM_CHECK(s.num_roots == 0 || t_stop != nullptr);
  for (int k = 0; k < s.num_roots; ++k) s.roots_found[k] = 0;
  if (!(t_out > s.t)) {
    s.error = "Advance: t_out " + NumberText(t_out) + " is not after t " + NumberText(s.t);
    return false;
  }
  double t_reached = s.t;
  s.solver_message.text[0] = '\0';
  int f;
  if (s.rk4) {
    // The same step budget as the adaptive methods: a tiny fixed step fails, it does not hang.
    const double steps = s.options.fixed_step > 0.0 ? (t_out - s.t) / s.options.fixed_step : 1.0;
    if (steps > static_cast<double>(s.options.max_steps) + 0.5) {
      s.error = "rk4: " + std::to_string(steps) + " steps of fixed_step " +
                NumberText(s.options.fixed_step) + " s in one interval, more than max_steps " +
                std::to_string(s.options.max_steps);
      return false;
    }
    double* y = SerialData(s.y.get());
    f = s.rk4->Integrate(s.t, t_out, s.options.fixed_step, y, s.rk_steps, s.rk_rhs);
    if (f != 0) return s.Fail("rk4 right-hand side", f);
  } else if (s.erk) {
    // Re-set the stop time every call: re-initialisation keeps the old one.
    f = ERKStepSetStopTime(s.erk.get(), t_out);
    if (f == 0) f = ERKStepEvolve(s.erk.get(), t_out, s.y.get(), &t_reached, ARK_NORMAL);
  } else {
    // An Advance() that no Reset() preceded has the same right-hand side as the last one, so
    // CVODE goes on with its history (a re-initialisation would start again at order 1). The
    // error weights follow the state, and the polynomial is re-anchored once the deviation is
    // no longer small against the state: extrapolated further, P could run away from the
    // solution and y = z + P lose digits.
    ContinuedRestarts* r = s.Continued() ? s.restarts.get() : nullptr;
    if (r && !r->first_step_pending() && !r->GoOn(SerialData(s.y.get())) &&
        !Reset(s.t, r->last_state()))
      return false;
    f = CVodeSetStopTime(s.cvode.get(), t_out);
    if (f == 0 && r && r->first_step_pending() && s.options.initial_step == 0.0)
      f = CVodeSetInitStep(s.cvode.get(), r->FirstStep(s.t, t_out - s.t));
    if (r) r->Advancing();
    if (f == 0) f = CVode(s.cvode.get(), t_out, s.y.get(), &t_reached, CV_NORMAL);
  }
  if (f < 0) return s.Fail(s.erk ? "ERKStepEvolve" : "CVode", f);
  if (f == CV_ROOT_RETURN && s.cvode) {
    if (CVodeGetRootInfo(s.cvode.get(), s.roots_found) != 0) return s.Fail("CVodeGetRootInfo", -1);
    t_out = t_reached;  // the event, before (or at) the requested time
  }
  if (t_stop) *t_stop = t_out;
  const double span = t_out - s.t;
  s.t = t_out;
  const double* y = SerialData(s.y.get());
  if (s.Continued()) {
    s.restarts->Reached(t_out, span, y, y_out);
  } else {
    for (int i = 0; i < s.size; ++i) y_out[i] = y[i];
  }
  return true;
}

const std::string& OdeIntegrator::error() const { return impl_->error; }
IntegratorStats OdeIntegrator::stats() const {
  IntegratorStats s = impl_->Current();
  s.rhs_evals += impl_->callback.jacobian_rhs;
  if (impl_->restarts) {
    s.rhs_evals += impl_->restarts->evaluations();
    s.carried = impl_->restarts->carried();
  }
  return s;
}
const IntegratorOptions& OdeIntegrator::options() const { return impl_->options; }

}  // namespace passivearm

// SUNDIALS' two power functions, which CVODE and ARKODE call at every step-size and order choice:
// defined in the program for the reason given beside the vector entry points
// (serial_vector_ops.cpp), with the library's results: the same products in the same order for
// an integer power, the same pow() for a real one (0 for a base that is not positive).
sunrealtype SUNRpowerI(sunrealtype base, int exponent) {
  // |INT_MIN| is not an int; the library's loop then runs no times, and so does this one.
  const int count = exponent == std::numeric_limits<int>::min() ? exponent : std::abs(exponent);
  sunrealtype product = 1.0;
  for (int i = 1; i <= count; ++i) product *= base;
  return exponent < 0 ? 1.0 / product : product;
}

sunrealtype SUNRpowerR(sunrealtype base, sunrealtype exponent) {
  if (base <= 0.0) return 0.0;
  return std::pow(base, exponent);
}
