// The integrator paths against a closed form: a damped oscillator driven by a torque held
// constant over each sample, as the digital loop drives the plant. Cold, continued and carried
// restarts must all follow it, also across a jump of the state; continued ones take fewer steps
// when little changes between samples, carried ones fewer still when the torque moves smoothly
// from sample to sample; a solver failure comes back as a message.
#include "passivearm/sim/ode_integrator.hpp"

#include <gtest/gtest.h>
#include <sundials/sundials_math.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "passivearm/model/random.hpp"
#include "sundials_entry_points.hpp"

namespace passivearm {
namespace {

constexpr double kOmega = 9.0, kZeta = 0.15, kSample = 0.002;

// x'' = u - omega^2 x - 2 zeta omega x'.
class Oscillator final : public OdeRhs {
 public:
  double u = 0.0;
  int Evaluate(double, const double* y, double* ydot) noexcept override {
    ydot[0] = y[1];
    ydot[1] = u - kOmega * kOmega * y[0] - 2.0 * kZeta * kOmega * y[1];
    return 0;
  }
};

// The exact state after `t` seconds at constant u (underdamped closed form).
void ExactStep(double u, double t, double* y) {
  const double xs = u / (kOmega * kOmega), e0 = y[0] - xs, v0 = y[1];
  const double wd = kOmega * std::sqrt(1.0 - kZeta * kZeta);
  const double decay = std::exp(-kZeta * kOmega * t), c = std::cos(wd * t), s = std::sin(wd * t);
  y[0] = xs + decay * (e0 * c + (v0 + kZeta * kOmega * e0) / wd * s);
  y[1] = decay * (v0 * c - (kZeta * kOmega * v0 + kOmega * kOmega * e0) / wd * s);
}

struct Outcome {
  double max_error = 0.0;
  IntegratorStats stats;
};

enum class Torque { kRandom, kConstant, kSmooth };

// 1 s of held torques: random ones, one constant torque (restarted at every sample all the
// same) or a sampled sine (as a closed loop's torque moves); at sample `jump_at` the velocity
// jumps by 0.3 (an impulse).
Outcome Drive(IntegratorMethod method, RestartMode restart, int jump_at = -1,
              Torque torque = Torque::kRandom, bool split_pieces = true) {
  IntegratorOptions o;
  o.method = method;
  o.restart = restart;
  o.rtol = 1e-11;
  o.atol = 1e-11;
  Oscillator rhs;
  OdeIntegrator integrator(2, &rhs, o);
  Random rng(7);
  double y[2] = {0.2, -0.1}, exact[2] = {0.2, -0.1};
  Outcome out;
  for (int k = 0; k < 500; ++k) {
    if (k == jump_at) {
      y[1] += 0.3;
      exact[1] += 0.3;
    }
    rhs.u = torque == Torque::kConstant ? 3.0
            : torque == Torque::kSmooth ? 20.0 * std::sin(7.0 * k * kSample)
                                        : rng.Uniform(-20.0, 20.0);
    EXPECT_TRUE(integrator.Reset(k * kSample, y)) << integrator.error();
    // Two Advance calls per piece: continuing without a restart must work too.
    if (split_pieces) {
      EXPECT_TRUE(integrator.Advance((k + 0.5) * kSample, y)) << integrator.error();
    }
    EXPECT_TRUE(integrator.Advance((k + 1) * kSample, y)) << integrator.error();
    ExactStep(rhs.u, kSample, exact);
    out.max_error = std::max({out.max_error, std::abs(y[0] - exact[0]), std::abs(y[1] - exact[1])});
  }
  out.stats = integrator.stats();
  return out;
}

TEST(OdeIntegrator, EveryRestartModeFollowsTheClosedForm) {
  for (IntegratorMethod m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kCvodeBdf}) {
    for (RestartMode r : {RestartMode::kContinued, RestartMode::kCold, RestartMode::kCarried}) {
      const Outcome o = Drive(m, r);
      EXPECT_LT(o.max_error, 1e-8) << ToString(m) << " " << ToString(r);
      // The Advance() in the middle of each piece goes on without a re-initialisation in
      // every mode (the right-hand side did not change), and a carried restart needs none.
      if (r == RestartMode::kCarried) {
        // Each restart carried or re-initialised, and the polynomial, carried on for longer,
        // re-anchored now and then.
        EXPECT_GE(o.stats.reinits + o.stats.carried, 499) << ToString(m);
        EXPECT_LE(o.stats.reinits + o.stats.carried, 499 + 10) << ToString(m);
      } else {
        EXPECT_EQ(o.stats.reinits, 499) << ToString(m) << " " << ToString(r);
        EXPECT_EQ(o.stats.carried, 0);
      }
    }
  }
}

// A carried restart goes on with CVODE's history through the torque's change: where the torque
// moves smoothly (a closed loop's), most restarts are carried and the path takes far fewer
// steps than continued restarts at the same tolerance; random jumps of ±20 are mostly too
// large to carry (the third derivative jumps) and begin continued pieces.
TEST(OdeIntegrator, CarriedRestartsTakeFewerStepsWhereTheTorqueMovesSmoothly) {
  for (IntegratorMethod m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kCvodeBdf}) {
    const Outcome carried = Drive(m, RestartMode::kCarried, -1, Torque::kSmooth);
    const Outcome continued = Drive(m, RestartMode::kContinued, -1, Torque::kSmooth);
    EXPECT_LT(carried.max_error, 1e-8) << ToString(m);
    EXPECT_GT(carried.stats.carried, 400) << ToString(m);
    EXPECT_LT(carried.stats.steps, 0.6 * continued.stats.steps) << ToString(m);
    EXPECT_LT(carried.stats.rhs_evals, continued.stats.rhs_evals) << ToString(m);
  }
  // Adams runs at orders 3 and above here, where the third derivative's jump is checked: the
  // random jumps fail that check (BDF, mostly at order 2, carries them; their accuracy is in
  // EveryRestartModeFollowsTheClosedForm).
  const Outcome random = Drive(IntegratorMethod::kCvodeAdams, RestartMode::kCarried);
  EXPECT_LT(random.stats.carried, 50);
}

TEST(OdeIntegrator, CarriedRestartSeesAJumpOfTheState) {
  const Outcome o =
      Drive(IntegratorMethod::kCvodeAdams, RestartMode::kCarried, 250, Torque::kSmooth);
  EXPECT_LT(o.max_error, 1e-8);
  EXPECT_GT(o.stats.carried, 400);
}

// With event functions a restart is never carried: CVODE's root search keeps the old
// functions' values at the last step, which a changed right-hand side invalidates.
TEST(OdeIntegrator, CarriedRestartsAreNotCarriedWithEventFunctions) {
  class NoEvent final : public OdeRhs {
   public:
    Oscillator inner;
    int Evaluate(double t, const double* y, double* ydot) noexcept override {
      return inner.Evaluate(t, y, ydot);
    }
    int EvaluateRoots(double, const double*, double* g) noexcept override {
      g[0] = 1.0;
      return 0;
    }
  };
  IntegratorOptions o;
  o.restart = RestartMode::kCarried;
  o.rtol = o.atol = 1e-11;
  NoEvent rhs;
  OdeIntegrator integrator(2, &rhs, o, 1);
  double y[2] = {0.2, -0.1}, exact[2] = {0.2, -0.1}, t_reached = 0.0;
  double max_error = 0.0;
  for (int k = 0; k < 200; ++k) {
    rhs.inner.u = 20.0 * std::sin(7.0 * k * kSample);
    ASSERT_TRUE(integrator.Reset(k * kSample, y)) << integrator.error();
    ASSERT_TRUE(integrator.AdvanceToEvent((k + 1) * kSample, y, &t_reached)) << integrator.error();
    ExactStep(rhs.inner.u, kSample, exact);
    max_error = std::max({max_error, std::abs(y[0] - exact[0]), std::abs(y[1] - exact[1])});
  }
  EXPECT_LT(max_error, 1e-8);
  EXPECT_EQ(integrator.stats().carried, 0);
  EXPECT_EQ(integrator.stats().reinits, 199);
}

// Advance() after Advance() with no Reset() between: a continued piece goes on through them
// (each re-initialisation would start CVODE at order 1 again) and re-anchors its polynomial
// only once the deviation from it is no longer small, so a long piece stays on the closed form.
TEST(OdeIntegrator, ALongContinuedPieceReAnchorsOnlyAsItsPolynomialDrifts) {
  IntegratorOptions o;
  o.restart = RestartMode::kContinued;
  o.rtol = 1e-11;
  o.atol = 1e-11;
  Oscillator rhs;
  rhs.u = 3.0;
  OdeIntegrator integrator(2, &rhs, o);
  double y[2] = {0.2, -0.1}, exact[2] = {0.2, -0.1};
  ASSERT_TRUE(integrator.Reset(0.0, y)) << integrator.error();
  double max_error = 0.0;
  const int samples = 1000;
  for (int k = 0; k < samples; ++k) {
    ASSERT_TRUE(integrator.Advance((k + 1) * kSample, y)) << integrator.error();
    ExactStep(rhs.u, kSample, exact);
    max_error = std::max({max_error, std::abs(y[0] - exact[0]), std::abs(y[1] - exact[1])});
  }
  EXPECT_LT(max_error, 1e-8);
  const IntegratorStats s = integrator.stats();
  EXPECT_GT(s.reinits, 0);             // the first polynomial (a line) drifts off the oscillation
  EXPECT_LT(s.reinits, samples / 10);  // but most Advance() calls go straight on
}

TEST(OdeIntegrator, ContinuedRestartSeesAJumpOfTheState) {
  // The previous piece's polynomial no longer fits after the jump; the integrator must notice
  // and start the polynomial afresh rather than integrate the wrong deviation.
  const Outcome o = Drive(IntegratorMethod::kCvodeAdams, RestartMode::kContinued, 250);
  EXPECT_LT(o.max_error, 1e-8);
}

TEST(OdeIntegrator, ContinuedRestartsAreCheapWhenLittleChanges) {
  // A restart that changes nothing still costs a cold start its whole ramp from order 1; the
  // continued one starts from a polynomial that already fits. (With a large random torque jump
  // at every sample the two cost about the same; the Fig. 5a loop is in between.)
  const Outcome continued =
      Drive(IntegratorMethod::kCvodeAdams, RestartMode::kContinued, -1, Torque::kConstant, false);
  const Outcome cold =
      Drive(IntegratorMethod::kCvodeAdams, RestartMode::kCold, -1, Torque::kConstant, false);
  EXPECT_LT(continued.max_error, 1e-8);
  EXPECT_LT(continued.stats.steps, 0.8 * cold.stats.steps);
  EXPECT_LT(continued.stats.rhs_evals, 0.8 * cold.stats.rhs_evals);
}

TEST(OdeIntegrator, OtherPathsFollowTheClosedFormToo) {
  for (IntegratorMethod m : {IntegratorMethod::kArkodeErk, IntegratorMethod::kRk4}) {
    const Outcome o = Drive(m, RestartMode::kContinued);  // restart mode: CVODE only
    EXPECT_LT(o.max_error, m == IntegratorMethod::kRk4 ? 1e-7 : 1e-8) << ToString(m);
  }
}

TEST(OdeIntegrator, ASolverFailureIsAMessageNotStderr) {
  for (IntegratorMethod m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kArkodeErk}) {
    IntegratorOptions o;
    o.method = m;
    o.rtol = 1e-30;  // far below the unit roundoff
    o.atol = 1e-30;
    Oscillator rhs;
    rhs.u = 1.0;
    OdeIntegrator integrator(2, &rhs, o);
    double y[2] = {0.2, -0.1};
    ASSERT_TRUE(integrator.Reset(0.0, y));
    ::testing::internal::CaptureStderr();
    EXPECT_FALSE(integrator.Advance(kSample, y));
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    // The solver's own explanation, with the time it failed at.
    EXPECT_NE(integrator.error().find("At t = "), std::string::npos) << integrator.error();
  }
}

// A fixed step far below the sample interval fails at the step budget instead of running for
// hours (rk4 had no budget; 1e-12 s hung).
TEST(OdeIntegrator, Rk4StopsAtMaxStepsPerInterval) {
  IntegratorOptions o;
  o.method = IntegratorMethod::kRk4;
  o.fixed_step = 1e-9;
  o.max_steps = 1000;
  Oscillator rhs;
  OdeIntegrator integrator(2, &rhs, o);
  double y[2] = {0.2, -0.1};
  ASSERT_TRUE(integrator.Reset(0.0, y));
  EXPECT_FALSE(integrator.Advance(kSample, y));
  EXPECT_NE(integrator.error().find("max_steps"), std::string::npos) << integrator.error();
  EXPECT_EQ(y[0], 0.2);           // nothing integrated
  o.fixed_step = kSample / 1000;  // exactly the budget
  OdeIntegrator enough(2, &rhs, o);
  ASSERT_TRUE(enough.Reset(0.0, y));
  EXPECT_TRUE(enough.Advance(kSample, y)) << enough.error();
}

TEST(OdeIntegrator, RejectsAnUnknownRestartMode) {
  EXPECT_EQ(ParseRestartMode("cold", "plant.restart"), RestartMode::kCold);
  EXPECT_EQ(ParseRestartMode("continued", "plant.restart"), RestartMode::kContinued);
  EXPECT_EQ(ParseRestartMode("carried", "plant.restart"), RestartMode::kCarried);
  try {
    ParseRestartMode("warm", "plant.restart");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("plant.restart"), std::string::npos) << e.what();
  }
}

// SUNDIALS' power functions as the program defines them (ode_integrator.cpp): bound first, and
// bit for bit the library's own on the step-size choice's arguments (a positive base, 1/k) and
// on the edges (zero, negative, infinite and NaN bases, negative and extreme integer powers).
TEST(SundialsEntryPoints, PowerFunctionsAreBoundAndGiveTheLibrarysBits) {
  testing::ExpectBoundToTheProgram({{"SUNRpowerI", reinterpret_cast<void*>(&SUNRpowerI)},
                                    {"SUNRpowerR", reinterpret_cast<void*>(&SUNRpowerR)}});
  using PowerI = sunrealtype (*)(sunrealtype, int);
  using PowerR = sunrealtype (*)(sunrealtype, sunrealtype);
  const auto library_i = testing::LibraryEntryPointAs<PowerI>("SUNRpowerI");
  const auto library_r = testing::LibraryEntryPointAs<PowerR>("SUNRpowerR");
  ASSERT_TRUE(library_i && library_r);
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> bases = {0.0, -0.0, -1.5, 1.0, 2.0, 1e-300, 1e300, inf, -inf, nan};
  Random rng(3);
  for (int k = 0; k < 200; ++k) bases.push_back(std::exp(rng.Uniform(-30.0, 30.0)));
  for (double base : bases) {
    for (int e : {0, 1, 2, 3, 5, 12, -1, -3, 40, INT_MIN}) {
      EXPECT_TRUE(same(SUNRpowerI(base, e), library_i(base, e))) << base << "^" << e;
    }
    for (double e : {1.0, 0.5, 1.0 / 3.0, 0.25, 1.0 / 6.0, 1.0 / 13.0, -0.5, 0.0, 2.5}) {
      EXPECT_TRUE(same(SUNRpowerR(base, e), library_r(base, e))) << base << "^" << e;
    }
  }
  EXPECT_EQ(SUNRpowerR(-2.0, 0.5), 0.0);  // not positive: 0, as documented
  EXPECT_EQ(SUNRpowerI(2.0, -2), 0.25);
}

}  // namespace
}  // namespace passivearm
