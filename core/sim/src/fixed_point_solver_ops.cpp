#include "fixed_point_solver_ops.hpp"

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "serial_vector_ops.hpp"

namespace passivearm {
namespace {

SUNNonlinearSolverContent_FixedPoint Content(SUNNonlinearSolver S) {
  return static_cast<SUNNonlinearSolverContent_FixedPoint>(S->content);
}

// Solves G(y) = y for the correction `ycor` (in: the initial guess) by plain iteration; N > 0:
// the length known at compile time (the plant's 4 states), N = 0: the vector's own.
template <int N>
int Solve(SUNNonlinearSolver S, N_Vector /*y0*/, N_Vector ycor, N_Vector w, sunrealtype tol,
          booleantype /*call_setup*/, void* mem) {
  if (S == nullptr || ycor == nullptr || w == nullptr || mem == nullptr) return SUN_NLS_MEM_NULL;
  SUNNonlinearSolverContent_FixedPoint c = Content(S);
  if (c->Sys == nullptr || c->CTest == nullptr) return SUN_NLS_MEM_NULL;
  const sunindextype n = N > 0 ? N : NV_LENGTH_S(ycor);
  double* __restrict y = SerialData(ycor);
  double* __restrict previous = SerialData(c->yprev);
  const double* __restrict g = SerialData(c->gy);
  double* __restrict delta = SerialData(c->delta);
  c->niters = 0;
  c->nconvfails = 0;
  for (c->curiter = 0; c->curiter < c->maxiters; ++c->curiter) {
    for (sunindextype i = 0; i < n; ++i) previous[i] = y[i];
    if (c->Sys(ycor, c->gy, mem) != 0) break;  // 6.4.1: any failure is a recoverable one
    for (sunindextype i = 0; i < n; ++i) y[i] = g[i];
    ++c->niters;
    for (sunindextype i = 0; i < n; ++i) delta[i] = y[i] - previous[i];
    const int test = c->CTest(S, ycor, c->delta, tol, w, c->ctest_data);
    if (test == SUN_NLS_SUCCESS) return SUN_NLS_SUCCESS;
    if (test != SUN_NLS_CONTINUE) {
      ++c->nconvfails;
      return test;
    }
  }
  ++c->nconvfails;
  return SUN_NLS_CONV_RECVR;
}

int NumIterations(SUNNonlinearSolver S, long* iterations) {
  *iterations = Content(S)->niters;
  return SUN_NLS_SUCCESS;
}

int CurrentIteration(SUNNonlinearSolver S, int* iteration) {
  *iteration = Content(S)->curiter;
  return SUN_NLS_SUCCESS;
}

int NumConvergenceFailures(SUNNonlinearSolver S, long* failures) {
  *failures = Content(S)->nconvfails;
  return SUN_NLS_SUCCESS;
}

}  // namespace

void InstallCompiledFixedPointOps(SUNNonlinearSolver S) {
  if (SUNNonlinSolGetType(S) != SUNNONLINEARSOLVER_FIXEDPOINT || Content(S)->m != 0) return;
  S->ops->solve = NV_LENGTH_S(Content(S)->yprev) == 4 ? Solve<4> : Solve<0>;
  S->ops->getnumiters = NumIterations;
  S->ops->getcuriter = CurrentIteration;
  S->ops->getnumconvfails = NumConvergenceFailures;
}

}  // namespace passivearm

// The nonlinear solver's generic entry points, for the reason given beside the vector ones
// (serial_vector_ops.cpp): the same table entries and the same answers where one is missing.
int SUNNonlinSolSolve(SUNNonlinearSolver S, N_Vector y0, N_Vector ycor, N_Vector w, sunrealtype tol,
                      sunbooleantype call_setup, void* mem) {
  return S->ops->solve(S, y0, ycor, w, tol, call_setup, mem);
}

int SUNNonlinSolGetNumIters(SUNNonlinearSolver S, long* iterations) {
  if (S->ops->getnumiters != nullptr) return S->ops->getnumiters(S, iterations);
  *iterations = 0;
  return SUN_NLS_SUCCESS;
}

int SUNNonlinSolGetCurIter(SUNNonlinearSolver S, int* iteration) {
  if (S->ops->getcuriter != nullptr) return S->ops->getcuriter(S, iteration);
  *iteration = -1;
  return SUN_NLS_SUCCESS;
}

int SUNNonlinSolGetNumConvFails(SUNNonlinearSolver S, long* failures) {
  if (S->ops->getnumconvfails != nullptr) return S->ops->getnumconvfails(S, failures);
  *failures = 0;
  return SUN_NLS_SUCCESS;
}
