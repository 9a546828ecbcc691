// The restarts' polynomial without CVODE where none is needed, and with it where the history
// is read: a new piece starts at the state with the right-hand side's slope and z = 0; the
// piece goes on only while z is small against the state; a carried restart refuses without
// a history, after a jump of the state and with event functions, and where it carries, P
// takes on the new right-hand side's derivatives at the restart (known here in closed form).
#include "continued_restarts.hpp"

#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>

namespace passivearm {
namespace {

constexpr double kOmega = 3.0;

// x'' = u − ω² x: with u held, y' = (v, u − ω² x), y'' = (u − ω² x, −ω² v),
// y''' = (−ω² v, −ω² (u − ω² x)).
class Spring final : public OdeRhs {
 public:
  double u = 0.0;
  int Evaluate(double, const double* y, double* ydot) noexcept override {
    ydot[0] = y[1];
    ydot[1] = u - kOmega * kOmega * y[0];
    return 0;
  }
};

struct Cvode {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver solver = nullptr;
  Cvode() {
    SUNContext_Create(nullptr, &context);
    y = N_VNew_Serial(2, context);
  }
  ~Cvode() {
    CVodeFree(&mem);
    SUNNonlinSolFree(solver);
    N_VDestroy(y);
    SUNContext_Free(&context);
  }
};

// CVODE's callbacks on a continued piece, as the integrator sets them up: the deviation's
// right-hand side, and error weights 1 / abstol_i from the restarts' tolerances.
struct Callbacks {
  DeviationRhs* deviation;
  const double* abstol;
};

int DeviationRhsTrampoline(double t, N_Vector z, N_Vector zdot, void* user) {
  return static_cast<Callbacks*>(user)->deviation->Evaluate(t, NV_DATA_S(z), NV_DATA_S(zdot));
}

int Weights(N_Vector, N_Vector ewt, void* user) {
  const double* a = static_cast<Callbacks*>(user)->abstol;
  for (int i = 0; i < 2; ++i) NV_DATA_S(ewt)[i] = 1.0 / a[i];
  return 0;
}

TEST(ContinuedRestarts, ANewPieceStartsAtTheStateWithTheSlope) {
  Spring rhs;
  rhs.u = 2.0;
  Cvode c;
  IntegratorOptions o;
  ContinuedRestarts r(2, &rhs, c.y, o);
  const double y0[2] = {0.3, -0.4};
  double z[2] = {5.0, 5.0};
  ASSERT_EQ(r.Begin(nullptr, 0.0, 0.0, y0, z), 0);  // no history: CVODE is not read
  EXPECT_EQ(z[0], 0.0);
  EXPECT_EQ(z[1], 0.0);
  EXPECT_TRUE(r.first_step_pending());
  double p[2], slope[2];
  r.deviation()->TaylorCoefficient(0, 0.0, p);
  r.deviation()->TaylorCoefficient(1, 0.0, slope);
  EXPECT_EQ(p[0], 0.3);
  EXPECT_EQ(p[1], -0.4);
  EXPECT_EQ(slope[0], -0.4);
  EXPECT_DOUBLE_EQ(slope[1], 2.0 - kOmega * kOmega * 0.3);
  EXPECT_DOUBLE_EQ(r.abstol()[0], o.rtol * 0.3 + o.atol);
  EXPECT_EQ(r.evaluations(), 1);
  // Nothing to carry from: no Advance reached a state yet.
  EXPECT_FALSE(r.Carry(nullptr, 0.0, 0.0, y0, false, z));
  EXPECT_EQ(r.carried(), 0);
}

TEST(ContinuedRestarts, APieceGoesOnOnlyWhileTheDeviationIsSmall) {
  Spring rhs;
  Cvode c;
  IntegratorOptions o;
  ContinuedRestarts r(2, &rhs, c.y, o);
  const double y0[2] = {0.5, 0.0};
  double z[2];
  ASSERT_EQ(r.Begin(nullptr, 0.0, 0.0, y0, z), 0);
  double y[2];
  const double reached[2] = {1e-4, -2e-4};
  r.Reached(0.002, 0.002, reached, y);
  EXPECT_EQ(r.last_state()[0], y[0]);
  // 1% of |y_i| + atol / rtol (= 1 at the defaults) bounds |z_i|.
  const double small[2] = {1e-3, 1e-3}, large[2] = {1e-3, 2e-2};
  EXPECT_TRUE(r.GoOn(small));
  EXPECT_FALSE(r.GoOn(large));
}

// A real CVODE Adams piece of the spring, then a torque step carried through: P's first three
// derivatives at the restart are the new right-hand side's (closed form above) to the
// accuracy of the probes and of CVODE's history.
TEST(ContinuedRestarts, ACarriedRestartTakesOnTheNewDerivatives) {
  Spring rhs;
  rhs.u = 1.0;
  Cvode c;
  IntegratorOptions o;
  o.rtol = o.atol = 1e-11;
  ContinuedRestarts r(2, &rhs, c.y, o);
  const double y0[2] = {0.2, 0.1};
  ASSERT_EQ(r.Begin(nullptr, 0.0, 0.0, y0, NV_DATA_S(c.y)), 0);
  c.mem = CVodeCreate(CV_ADAMS, c.context);
  ASSERT_NE(c.mem, nullptr);
  Callbacks callbacks{r.deviation(), r.abstol()};
  ASSERT_EQ(CVodeInit(c.mem, DeviationRhsTrampoline, 0.0, c.y), 0);
  ASSERT_EQ(CVodeSetUserData(c.mem, &callbacks), 0);
  ASSERT_EQ(CVodeWFtolerances(c.mem, Weights), 0);
  c.solver = SUNNonlinSol_FixedPoint(c.y, 0, c.context);
  ASSERT_EQ(CVodeSetNonlinearSolver(c.mem, c.solver), 0);
  double y[2], t = 0.0;
  for (int k = 1; k <= 50; ++k) {  // 50 samples of 2 ms, one piece going on
    if (k > 1) {
      ASSERT_TRUE(r.GoOn(NV_DATA_S(c.y)));
    }
    r.Advancing();
    double reached = 0.0;
    ASSERT_EQ(CVodeSetStopTime(c.mem, 0.002 * k), 0);
    ASSERT_GE(CVode(c.mem, 0.002 * k, c.y, &reached, CV_NORMAL), 0);
    r.Reached(0.002 * k, 0.002, NV_DATA_S(c.y), y);
    t = 0.002 * k;
  }
  int order = 0;
  CVodeGetLastOrder(c.mem, &order);
  ASSERT_GE(order, 3);
  rhs.u = 1.05;  // a small torque step: within what a carried restart takes
  // Not carried after a jump of the state, or with event functions (nothing changes then).
  const double jumped[2] = {y[0], y[1] + 0.1};
  EXPECT_FALSE(r.Carry(c.mem, t, t, jumped, false, NV_DATA_S(c.y)));
  EXPECT_FALSE(r.Carry(c.mem, t, t, y, true, NV_DATA_S(c.y)));
  EXPECT_EQ(r.evaluations(), 1);  // Begin's slope only
  ASSERT_TRUE(r.Carry(c.mem, t, t, y, false, NV_DATA_S(c.y)));
  EXPECT_EQ(r.carried(), 1);
  const double w2 = kOmega * kOmega;
  const double d1[2] = {y[1], rhs.u - w2 * y[0]};
  const double d2[2] = {d1[1], -w2 * d1[0]};
  const double d3[2] = {d2[1], -w2 * d2[0]};
  double c1[2], c2[2], c3[2];
  r.deviation()->TaylorCoefficient(1, t, c1);
  r.deviation()->TaylorCoefficient(2, t, c2);
  r.deviation()->TaylorCoefficient(3, t, c3);
  // P's derivatives plus the deviation's (CVODE's history, which the carry leaves as it was)
  // are those of the solution under the new torque.
  double z1[2], z2[2], z3[2];
  N_Vector dky = N_VClone(c.y);
  CVodeGetDky(c.mem, t, 1, dky);
  for (int i = 0; i < 2; ++i) z1[i] = NV_DATA_S(dky)[i];
  CVodeGetDky(c.mem, t, 2, dky);
  for (int i = 0; i < 2; ++i) z2[i] = NV_DATA_S(dky)[i];
  CVodeGetDky(c.mem, t, 3, dky);
  for (int i = 0; i < 2; ++i) z3[i] = NV_DATA_S(dky)[i];
  N_VDestroy(dky);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(c1[i] + z1[i], d1[i], 1e-9) << i;
    EXPECT_NEAR(2.0 * c2[i] + z2[i], d2[i], 1e-7) << i;
    EXPECT_NEAR(6.0 * c3[i] + z3[i], d3[i], 1e-4) << i;
  }
  EXPECT_EQ(r.evaluations(), 1 + 4);  // the slope and the four probes
  // The history is used once: a second restart at the same state is not carried.
  EXPECT_FALSE(r.Carry(c.mem, t, t, y, false, NV_DATA_S(c.y)));
}

}  // namespace
}  // namespace passivearm
