// The compiled fixed-point solve against SUNDIALS' own: iterates, return codes, counters and the
// iteration index the convergence test reads, bit for bit, on scripted systems that converge,
// run out of iterations, diverge and fail to evaluate; then whole CVODE Adams runs with each.
#include "fixed_point_solver_ops.hpp"

#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sundials_entry_points.hpp"

namespace passivearm {
namespace {

constexpr int kSize = 4;

// G(y) = A y + b with a contraction A; what the convergence test and the system function do
// is scripted, and every call is logged.
struct Script {
  double contraction = 0.5;
  int fail_sys_at = -1;  // call index at which G fails
  int sys_failure = 1;   // its return code
  int diverge_at = -1;   // iteration index at which the test reports divergence
  SUNNonlinearSolver solver = nullptr;
  int sys_calls = 0;
  std::vector<int> iterations_seen;  // SUNNonlinSolGetCurIter inside each test
  std::vector<double> norms;
};

int ScriptedSystem(N_Vector y, N_Vector g, void* mem) {
  auto* s = static_cast<Script*>(mem);
  if (s->sys_calls++ == s->fail_sys_at) return s->sys_failure;
  const double* yd = NV_DATA_S(y);
  double* gd = NV_DATA_S(g);
  for (int i = 0; i < kSize; ++i) {
    gd[i] = 0.1 * (i + 1);
    for (int j = 0; j < kSize; ++j) gd[i] += s->contraction * yd[j] * ((i + j) % 3 - 1) / 3.0;
  }
  return 0;
}

int ScriptedTest(SUNNonlinearSolver solver, N_Vector /*y*/, N_Vector delta, sunrealtype tol,
                 N_Vector weights, void* data) {
  auto* s = static_cast<Script*>(data);
  int m = -1;
  SUNNonlinSolGetCurIter(solver, &m);
  s->iterations_seen.push_back(m);
  const double norm = N_VWrmsNorm(delta, weights);
  s->norms.push_back(norm);
  if (m == s->diverge_at) return SUN_NLS_CONV_RECVR;
  return norm <= tol ? SUN_NLS_SUCCESS : SUN_NLS_CONTINUE;
}

struct Outcome {
  int flag = 0;
  long iterations = 0, failures = 0;
  int current = 0;
  std::vector<double> y, delta;
  Script script;
};

class FixedPointSolverOps : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override { SUNContext_Free(&ctx_); }

  Outcome Solve(bool compiled, Script script, double tol, int max_iterations) {
    N_Vector y = N_VNew_Serial(kSize, ctx_), w = N_VClone(y);
    SUNNonlinearSolver solver = SUNNonlinSol_FixedPoint(y, 0, ctx_);
    if (compiled) InstallCompiledFixedPointOps(solver);
    script.solver = solver;
    EXPECT_EQ(SUNNonlinSolSetSysFn(solver, ScriptedSystem), 0);
    EXPECT_EQ(SUNNonlinSolSetConvTestFn(solver, ScriptedTest, &script), 0);
    EXPECT_EQ(SUNNonlinSolSetMaxIters(solver, max_iterations), 0);
    EXPECT_EQ(SUNNonlinSolInitialize(solver), 0);
    // A stale count from a previous solve, which each solve must reset.
    static_cast<SUNNonlinearSolverContent_FixedPoint>(solver->content)->niters = 17;
    for (int i = 0; i < kSize; ++i) {
      NV_Ith_S(y, i) = 0.3 - 0.2 * i;
      NV_Ith_S(w, i) = 1.0 + i;
    }
    Outcome out;
    out.flag = SUNNonlinSolSolve(solver, y, y, w, tol, SUNFALSE, &script);
    SUNNonlinSolGetNumIters(solver, &out.iterations);
    SUNNonlinSolGetNumConvFails(solver, &out.failures);
    SUNNonlinSolGetCurIter(solver, &out.current);
    const double* delta =
        NV_DATA_S(static_cast<SUNNonlinearSolverContent_FixedPoint>(solver->content)->delta);
    out.y.assign(NV_DATA_S(y), NV_DATA_S(y) + kSize);
    if (out.iterations > 0) out.delta.assign(delta, delta + kSize);  // else never written
    out.script = script;
    SUNNonlinSolFree(solver);
    N_VDestroy(y);
    N_VDestroy(w);
    return out;
  }

  // Library and compiled solves of one script agree in every observable.
  Outcome Compare(const Script& script, double tol, int max_iterations, const char* what) {
    const Outcome ref = Solve(false, script, tol, max_iterations);
    const Outcome ours = Solve(true, script, tol, max_iterations);
    EXPECT_EQ(ours.flag, ref.flag) << what;
    EXPECT_EQ(ours.iterations, ref.iterations) << what;
    EXPECT_EQ(ours.failures, ref.failures) << what;
    EXPECT_EQ(ours.current, ref.current) << what;
    EXPECT_EQ(ours.script.sys_calls, ref.script.sys_calls) << what;
    EXPECT_EQ(ours.script.iterations_seen, ref.script.iterations_seen) << what;
    EXPECT_EQ(std::memcmp(ours.y.data(), ref.y.data(), kSize * sizeof(double)), 0) << what;
    if (ref.iterations > 0) {  // before the first iteration the difference is never written
      EXPECT_EQ(std::memcmp(ours.delta.data(), ref.delta.data(), kSize * sizeof(double)), 0)
          << what;
    }
    EXPECT_EQ(ours.script.norms.size(), ref.script.norms.size()) << what;
    if (!ref.script.norms.empty() && ours.script.norms.size() == ref.script.norms.size()) {
      EXPECT_EQ(std::memcmp(ours.script.norms.data(), ref.script.norms.data(),
                            ref.script.norms.size() * sizeof(double)),
                0)
          << what;
    }
    return ref;
  }

  SUNContext ctx_ = nullptr;
};

TEST_F(FixedPointSolverOps, ConvergeAsTheLibraryDoes) {
  const Outcome out = Compare(Script{}, 1e-6, 30, "converging");
  EXPECT_EQ(out.flag, SUN_NLS_SUCCESS);
  EXPECT_GT(out.iterations, 3);  // several iterations, each seen by the test with its index
  EXPECT_EQ(out.script.iterations_seen.back(), out.iterations - 1);
}

TEST_F(FixedPointSolverOps, RunOutOfIterationsAsTheLibraryDoes) {
  const Outcome out = Compare(Script{}, 1e-14, 3, "out of iterations");
  EXPECT_EQ(out.flag, SUN_NLS_CONV_RECVR);
  EXPECT_EQ(out.iterations, 3);
  EXPECT_EQ(out.failures, 1);
}

TEST_F(FixedPointSolverOps, ReportDivergenceAsTheLibraryDoes) {
  Script script;
  script.diverge_at = 1;
  const Outcome out = Compare(script, 1e-14, 5, "diverging");
  EXPECT_EQ(out.flag, SUN_NLS_CONV_RECVR);
  EXPECT_EQ(out.iterations, 2);
  EXPECT_EQ(out.failures, 1);
}

TEST_F(FixedPointSolverOps, TreatAFailedSystemEvaluationAsTheLibraryDoes) {
  for (int code : {1, -1}) {
    for (int at : {0, 2}) {
      Script script;
      script.fail_sys_at = at;
      script.sys_failure = code;
      const Outcome out = Compare(script, 1e-14, 5, "failed evaluation");
      // SUNDIALS 6.4.1 returns a recoverable failure whatever the system function returned.
      EXPECT_EQ(out.flag, SUN_NLS_CONV_RECVR) << code << " at " << at;
      EXPECT_EQ(out.iterations, at);
      EXPECT_EQ(out.failures, 1);
    }
  }
}

TEST_F(FixedPointSolverOps, LeaveAnAcceleratedSolverAlone) {
  N_Vector y = N_VNew_Serial(kSize, ctx_);
  SUNNonlinearSolver accelerated = SUNNonlinSol_FixedPoint(y, 2, ctx_);
  SUNNonlinearSolver plain = SUNNonlinSol_FixedPoint(y, 0, ctx_);
  const auto library_solve = accelerated->ops->solve;
  InstallCompiledFixedPointOps(accelerated);
  InstallCompiledFixedPointOps(plain);
  EXPECT_EQ(accelerated->ops->solve, library_solve);
  EXPECT_NE(plain->ops->solve, library_solve);
  SUNNonlinSolFree(accelerated);
  SUNNonlinSolFree(plain);
  N_VDestroy(y);
}

// Van der Pol, y'' = mu (1 - y^2) y' - y: at mu = 30 CVODE's Adams iterations fail to converge
// now and then, which exercises the failure path inside the integrator.
int VanDerPol(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
  const double mu = *static_cast<double*>(user);
  const double* v = NV_DATA_S(y);
  NV_Ith_S(ydot, 0) = v[1];
  NV_Ith_S(ydot, 1) = mu * (1.0 - v[0] * v[0]) * v[1] - v[0];
  return 0;
}

struct AdamsRun {
  double y[2] = {};
  long steps = 0, iterations = 0, failures = 0, error_failures = 0;
};

AdamsRun RunAdams(SUNContext ctx, double mu, bool compiled) {
  N_Vector y = N_VNew_Serial(2, ctx);
  NV_Ith_S(y, 0) = 2.0;
  NV_Ith_S(y, 1) = 0.0;
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  CVodeInit(mem, VanDerPol, 0.0, y);
  CVodeSetUserData(mem, &mu);
  CVodeSStolerances(mem, 1e-10, 1e-12);
  CVodeSetMaxNumSteps(mem, 1000000);
  SUNNonlinearSolver solver = SUNNonlinSol_FixedPoint(y, 0, ctx);
  if (compiled) InstallCompiledFixedPointOps(solver);
  CVodeSetNonlinearSolver(mem, solver);
  AdamsRun run;
  double t = 0.0;
  EXPECT_GE(CVode(mem, 10.0, y, &t, CV_NORMAL), 0);
  run.y[0] = NV_Ith_S(y, 0);
  run.y[1] = NV_Ith_S(y, 1);
  CVodeGetNumSteps(mem, &run.steps);
  CVodeGetNumNonlinSolvIters(mem, &run.iterations);
  CVodeGetNumNonlinSolvConvFails(mem, &run.failures);
  CVodeGetNumErrTestFails(mem, &run.error_failures);
  CVodeFree(&mem);
  SUNNonlinSolFree(solver);
  N_VDestroy(y);
  return run;
}

TEST_F(FixedPointSolverOps, GiveCvodeTheLibrarysAdamsRunBitForBit) {
  long failures_seen = 0;
  for (double mu : {1.0, 30.0}) {
    const AdamsRun ref = RunAdams(ctx_, mu, false), ours = RunAdams(ctx_, mu, true);
    EXPECT_EQ(std::memcmp(ours.y, ref.y, sizeof ref.y), 0) << "mu " << mu;
    EXPECT_EQ(ours.steps, ref.steps) << "mu " << mu;
    EXPECT_EQ(ours.iterations, ref.iterations) << "mu " << mu;
    EXPECT_EQ(ours.failures, ref.failures) << "mu " << mu;
    EXPECT_EQ(ours.error_failures, ref.error_failures) << "mu " << mu;
    EXPECT_GT(ref.iterations, ref.steps);
    EXPECT_TRUE(std::isfinite(ref.y[0]));
    failures_seen += ref.failures;
  }
  EXPECT_GT(failures_seen, 0);  // the failure path ran inside CVODE
}

// The solver's generic entry points the program defines (fixed_point_solver_ops.cpp): bound
// first, and with the library's answers where the table lacks an entry.
TEST_F(FixedPointSolverOps, EntryPointsAreBoundAndAnswerAsTheLibrarysDo) {
  testing::ExpectBoundToTheProgram(
      {{"SUNNonlinSolSolve", reinterpret_cast<void*>(&SUNNonlinSolSolve)},
       {"SUNNonlinSolGetNumIters", reinterpret_cast<void*>(&SUNNonlinSolGetNumIters)},
       {"SUNNonlinSolGetCurIter", reinterpret_cast<void*>(&SUNNonlinSolGetCurIter)},
       {"SUNNonlinSolGetNumConvFails", reinterpret_cast<void*>(&SUNNonlinSolGetNumConvFails)}});
  using CountFn = int (*)(SUNNonlinearSolver, long*);
  using IterFn = int (*)(SUNNonlinearSolver, int*);
  const auto num_iters = testing::LibraryEntryPointAs<CountFn>("SUNNonlinSolGetNumIters");
  const auto fails = testing::LibraryEntryPointAs<CountFn>("SUNNonlinSolGetNumConvFails");
  const auto cur_iter = testing::LibraryEntryPointAs<IterFn>("SUNNonlinSolGetCurIter");
  ASSERT_TRUE(num_iters && fails && cur_iter);
  N_Vector y = N_VNew_Serial(kSize, ctx_);
  SUNNonlinearSolver solver = SUNNonlinSol_FixedPoint(y, 0, ctx_);
  InstallCompiledFixedPointOps(solver);
  auto* c = static_cast<SUNNonlinearSolverContent_FixedPoint>(solver->content);
  c->niters = 7;
  c->curiter = 3;
  c->nconvfails = 2;
  for (bool with_ops : {true, false}) {
    if (!with_ops) {
      solver->ops->getnumiters = nullptr;
      solver->ops->getcuriter = nullptr;
      solver->ops->getnumconvfails = nullptr;
    }
    long a = -5, b = -5, fa = -5, fb = -5;
    int ia = -5, ib = -5;
    EXPECT_EQ(SUNNonlinSolGetNumIters(solver, &a), num_iters(solver, &b));
    EXPECT_EQ(SUNNonlinSolGetNumConvFails(solver, &fa), fails(solver, &fb));
    EXPECT_EQ(SUNNonlinSolGetCurIter(solver, &ia), cur_iter(solver, &ib));
    EXPECT_EQ(a, b);
    EXPECT_EQ(fa, fb);
    EXPECT_EQ(ia, ib);
    EXPECT_EQ(a, with_ops ? 7 : 0);
    EXPECT_EQ(fa, with_ops ? 2 : 0);
    EXPECT_EQ(ia, with_ops ? 3 : -1);
  }
  SUNNonlinSolFree(solver);
  N_VDestroy(y);
}

}  // namespace
}  // namespace passivearm
