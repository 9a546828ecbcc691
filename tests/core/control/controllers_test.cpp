// The control laws against the model's own forward dynamics (eq. 16: ÿ = a), the analytic
// dynamic-singularity condition of the paper's arm, and input validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "passivearm/control/brake_engaged_controller.hpp"
#include "passivearm/control/joint_space_controller.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

// Achieved acceleration of coordinates `idx` under torque u with the joints in `locked` held.
Vector AchievedAcceleration(const Model& model, const OperationalCoordinates& oc, const Vector& q,
                            const Vector& qd, const Vector& u, const IndexList& idx,
                            JointMask locked = 0) {
  Vector qdd, jd;
  Matrix J;
  ForwardDynamics(model, q, qd, u, locked, qdd);
  oc.Evaluate(q, qd, nullptr, &J, &jd);
  const Vector pdd = J * qdd + jd;
  Vector out(idx.size());
  for (int k = 0; k < idx.size(); ++k) out[k] = pdd[idx[k]];
  return out;
}

// Options controlling a random choice of r of the coordinates, eq. 14 at any acceleration.
OperationalController::Options RandomControlled(Random& rng, const OperationalCoordinates& oc,
                                                int r) {
  std::vector<std::string> names = oc.Names();
  for (int k = static_cast<int>(names.size()) - 1; k > 0; --k)
    std::swap(names[k], names[static_cast<int>(rng.Uniform() * (k + 1))]);
  OperationalController::Options opt;
  opt.controlled.assign(names.begin(), names.begin() + r);
  opt.max_joint_acceleration = std::numeric_limits<double>::infinity();
  return opt;
}

// Two joints with one passive take the coupling's and the law's closed form: against eq. 14
// by the general path (the coupling with CouplingData::two_joints_one_passive cleared, the LU
// solves and Eigen's products as Compute writes them for any chain), the same torque bit for
// bit from the law's own command, over random two-joint chains, Cartesian and mixed coordinate
// sets, either coordinate controlled.
TEST(OperationalController, TwoJointsOnePassiveTorqueIsTheGeneralPathsBitForBit) {
  Random rng(47);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Model model = Model::FromDescription(RandomChain(rng, 2, trial % 2 == 0, 1));
    const OperationalCoordinates oc =
        trial % 3 == 0 ? OperationalCoordinates(model, {Coordinate::TipAngle(), Coordinate::TipY()})
                       : OperationalCoordinates::Cartesian(model);
    const OperationalController::Options opt = RandomControlled(rng, oc, 1);
    OperationalController law(model, oc, opt, nullptr);
    const Vector q = RandomVector(rng, 2, M_PI), qd = RandomVector(rng, 2, 1.5);
    const Vector yd = RandomVector(rng, 1, 0.3), ydv = RandomVector(rng, 1, 0.5),
                 ydd = RandomVector(rng, 1, 2.0);
    const ControlOutput& out = law.Compute(q, qd, yd, ydv, ydd, 0.002);
    if (out.status != ControlStatus::kOk) continue;
    CouplingData c(model, law.controlled());
    c.two_joints_one_passive = false;
    EvaluateCoupling(model, oc, q, qd, opt.kinematic_threshold, &c);
    Vector unit = -c.jdqd, w, xdd;
    unit[c.controlled[0]] += out.command[0];
    c.lu_j.Solve(unit, w);
    Vector qdd = w, rhs(1);
    rhs[0] = -(c.M2.row(0).dot(w) + c.b[model.passive_joints()[0]]);
    c.lu_c.Solve(rhs, xdd);
    qdd.noalias() += c.H1.lazyProduct(xdd);
    const int active = model.active_joints()[0];
    const double general = c.M.row(active).dot(qdd) + c.b[active], ours = out.tau[active];
    EXPECT_EQ(std::memcmp(&general, &ours, sizeof general), 0)
        << "trial " << trial << ": " << ours << " against " << general;
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(OperationalController, Equation14GivesTheCommandedAcceleration) {
  Random rng(41);
  int checked = 0;
  for (int n = 2; n <= 4; ++n) {
    for (int trial = 0; trial < 60; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, trial % 2 == 0));
      const int r = model.num_active();
      const OperationalCoordinates oc = OperationalCoordinates::Cartesian(model);
      const OperationalController::Options opt = RandomControlled(rng, oc, r);
      OperationalController law(model, oc, opt, nullptr);
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 1.5);
      const Vector yd = RandomVector(rng, r, 0.3), ydv = RandomVector(rng, r, 0.5),
                   ydd = RandomVector(rng, r, 2.0);
      const ControlOutput& out = law.Compute(q, qd, yd, ydv, ydd, 0.002);
      if (out.status != ControlStatus::kOk) {
        EXPECT_TRUE(out.singularity.coupling_measure <= 1e-3 ||
                    out.singularity.jacobian_measure <= 1e-6);
        continue;
      }
      ASSERT_TRUE(out.tau.allFinite());
      for (int k = 0; k < model.num_passive(); ++k) {
        EXPECT_EQ(out.tau[model.passive_joints()[k]], 0.0);
      }
      const Vector ydd_achieved = AchievedAcceleration(model, oc, q, qd, out.tau, law.controlled());
      const double scale = std::max(1.0, out.command.cwiseAbs().maxCoeff());
      EXPECT_LT((ydd_achieved - out.command).cwiseAbs().maxCoeff(), 1e-9 * scale)
          << "n " << n << " measure " << out.singularity.coupling_measure;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(OperationalController, PidCommandIsEquation15WithTriplePoleGains) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController::Options opt;
  opt.pole = 10.0;
  OperationalController law(model, OperationalCoordinates::Cartesian(model), opt, nullptr);
  Vector q(2), qd(2);
  q << -0.5, 1.4;
  qd << 0.1, -0.2;
  Vector yd(1), ydv(1), ydd(1);
  yd << 0.05;
  ydv << 0.01;
  ydd << 0.3;
  const double dt = 0.002;
  const ControlOutput& out = law.Compute(q, qd, yd, ydv, ydd, dt);
  ASSERT_EQ(out.status, ControlStatus::kOk);
  const double L = 0.3;
  const double y = L * std::sin(q[0]) + L * std::sin(q[0] + q[1]);
  const double ydot =
      L * (std::cos(q[0]) + std::cos(q[0] + q[1])) * qd[0] + L * std::cos(q[0] + q[1]) * qd[1];
  const double e = 0.05 - y;
  const double expected = 0.3 + 30.0 * (0.01 - ydot) + 300.0 * e + 1000.0 * e * dt;
  EXPECT_NEAR(out.command[0], expected, 1e-12);
}

// For the paper's arm, det(M2 H1) = 0 with y controlled where
// (M21 - M22) cos(φ+ψ) = M22 cos φ, i.e. 3 cos ψ cos(φ+ψ) = 2 cos φ without a tip mass, so
// tan φ = (3 cos²ψ - 2) / (3 cos ψ sin ψ).
double SingularPhiYControlled(double psi) {
  return std::atan((3 * std::cos(psi) * std::cos(psi) - 2) / (3 * std::cos(psi) * std::sin(psi)));
}

TEST(OperationalController, RefusesAtTheKinematicSingularity) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController law(model, OperationalCoordinates::Cartesian(model), {}, nullptr);
  Vector q(2), qd = Vector::Zero(2), one(1);
  q << 0.3, 0.0;  // arm stretched: sin ψ = 0
  one << 0.0;
  const ControlOutput& out = law.Compute(q, qd, one, one, one, 0.0);
  EXPECT_EQ(out.status, ControlStatus::kKinematicSingularity);
  EXPECT_TRUE(out.tau.allFinite());
}

// Between two samples the arm can jump over a singular set without any sample near it: the law
// must not divide on the far side as if nothing happened (the torque there is finite but
// belongs to the other branch). Each side alone is a good state.
TEST(OperationalController, ACrossingBetweenSamplesIsASingularity) {
  const Model model = Model::FromDescription(PaperArm());
  const auto coords = OperationalCoordinates::Cartesian(model);
  Vector yd(1), z(1), qd = Vector::Zero(2);
  yd << 0.1;
  z << 0.0;
  struct Case {
    Vector before, after;
    ControlStatus status;
    std::string why;
  };
  std::vector<Case> cases;
  Vector a(2), b(2);
  a << 0.3, 0.4;  // either side of the stretched pose ψ = 0 (det J = l1 l2 sin ψ)
  b << 0.3, -0.4;
  cases.push_back({a, b, ControlStatus::kKinematicSingularity, "det J"});
  const double phi = SingularPhiYControlled(1.0);  // either side of det M2H1 = 0 at ψ = 1
  a << phi - 0.3, 1.0;
  b << phi + 0.3, 1.0;
  cases.push_back({a, b, ControlStatus::kDynamicSingularity, "det M2H1"});
  for (const Case& c : cases) {
    OperationalController law(model, coords, {}, nullptr);
    for (const Vector* q : {&c.before, &c.after}) {
      law.Reset();
      ASSERT_EQ(law.Compute(*q, qd, yd, z, z, 0.002).status, ControlStatus::kOk) << c.why;
    }
    law.Reset();
    ASSERT_EQ(law.Compute(c.before, qd, yd, z, z, 0.002).status, ControlStatus::kOk);
    const ControlOutput& out = law.Compute(c.after, qd, yd, z, z, 0.002);
    EXPECT_EQ(out.status, c.status) << c.why;
    EXPECT_NE(std::string(out.refusal).find(c.why + " changed sign"), std::string::npos)
        << out.refusal;
    EXPECT_EQ(out.tau.cwiseAbs().maxCoeff(), 0.0);
    // Reset forgets the side: the same state is then a good start.
    law.Reset();
    EXPECT_EQ(law.Compute(c.after, qd, yd, z, z, 0.002).status, ControlStatus::kOk);
  }
}

// The recursive algorithm against the dense one and against eq. 16 itself: on random chains
// n = 2..8 (Cartesian coordinates, a random choice of the controlled ones) the torques equal the
// dense law's wherever that one runs, and the model's forward dynamics under them gives ÿ = a.
TEST(OperationalController, RecursiveAlgorithmEqualsTheDenseLawAndGivesTheCommand) {
  Random rng(43);
  int compared = 0, beyond_dense = 0;
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < 40; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, trial % 2 == 0));
      const int r = model.num_active();
      const OperationalCoordinates oc = OperationalCoordinates::Cartesian(model);
      OperationalController::Options opt = RandomControlled(rng, oc, r);
      OperationalController dense(model, oc, opt, nullptr);
      opt.algorithm = OperationalAlgorithm::kRecursive;
      OperationalController recursive(model, oc, opt, nullptr);
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 1.5);
      const Vector yd = RandomVector(rng, r, 0.3), ydv = RandomVector(rng, r, 0.5),
                   ydd = RandomVector(rng, r, 2.0);
      const ControlOutput& d = dense.Compute(q, qd, yd, ydv, ydd, 0.002);
      const ControlOutput& c = recursive.Compute(q, qd, yd, ydv, ydd, 0.002);
      if (c.status != ControlStatus::kOk) continue;  // below the recursion's own threshold
      EXPECT_GT(c.singularity.coupling_measure, 1e-3);
      EXPECT_LE(c.singularity.coupling_measure, 1.0 + 1e-12);
      for (int k = 0; k < model.num_passive(); ++k) {
        EXPECT_EQ(c.tau[model.passive_joints()[k]], 0.0);
      }
      const double scale = std::max(1.0, c.command.cwiseAbs().maxCoeff());
      const Vector achieved = AchievedAcceleration(model, oc, q, qd, c.tau, recursive.controlled());
      EXPECT_LT((achieved - c.command).cwiseAbs().maxCoeff(), 1e-9 * scale) << "n " << n;
      if (d.status == ControlStatus::kOk) {
        const double tscale = std::max(1.0, d.tau.cwiseAbs().maxCoeff());
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(c.tau[i], d.tau[i], 1e-10 * tscale) << "n " << n << " joint " << i;
        }
        for (int k = 0; k < r; ++k) EXPECT_NEAR(c.command[k], d.command[k], 1e-12 * scale);
        ++compared;
      } else {
        ++beyond_dense;  // e.g. a singular J the recursion does not need to invert
      }
    }
  }
  EXPECT_GT(compared, 150);
  std::printf("compared %d states; %d where only the recursion runs\n", compared, beyond_dense);
}

// Both algorithms on the paper arm's analytic singular curve: a refusal with zero, finite torque
// (the dense law's det M2H1 and the recursion's measure vanish there), a determinant that
// changes sign across the curve, and a jump across it between two samples refused.
class AtTheDynamicSingularity : public ::testing::TestWithParam<OperationalAlgorithm> {};

TEST_P(AtTheDynamicSingularity, TheLawRefusesWithoutNaN) {
  const bool dense = GetParam() == OperationalAlgorithm::kDense;
  const Model model = Model::FromDescription(PaperArm());
  OperationalController::Options opt;
  opt.algorithm = GetParam();
  OperationalController law(model, OperationalCoordinates::Cartesian(model), opt, nullptr);
  Vector yd(1), zero1(1);
  yd << 0.1;
  zero1 << 0.0;
  for (double psi : {0.4, 1.0, 1.6, 2.4}) {
    Vector q(2), qd(2);
    q << SingularPhiYControlled(psi), psi;
    qd << 0.3, -0.2;
    law.Reset();
    const ControlOutput& at = law.Compute(q, qd, yd, zero1, zero1, 0.002);
    EXPECT_EQ(at.status, ControlStatus::kDynamicSingularity) << "psi " << psi;
    EXPECT_LT(dense ? std::abs(at.singularity.det_coupling) : at.singularity.coupling_measure, 1e-9)
        << "psi " << psi;
    EXPECT_TRUE(at.tau.allFinite());
    EXPECT_EQ(at.tau.cwiseAbs().maxCoeff(), 0.0);
    Vector qa = q, qb = q;
    qa[0] -= 0.05;
    qb[0] += 0.05;
    law.Reset();
    const double da = law.Compute(qa, qd, yd, zero1, zero1, 0.0).singularity.det_coupling;
    law.Reset();
    const double db = law.Compute(qb, qd, yd, zero1, zero1, 0.0).singularity.det_coupling;
    EXPECT_LT(da * db, 0.0) << "psi " << psi;
  }
  // Across the curve between two samples, each side a good state alone: the second is refused.
  const double phi = SingularPhiYControlled(1.0);
  Vector a(2), b(2), qd = Vector::Zero(2);
  a << phi - 0.3, 1.0;
  b << phi + 0.3, 1.0;
  for (const Vector* side : {&a, &b}) {
    law.Reset();
    ASSERT_EQ(law.Compute(*side, qd, yd, zero1, zero1, 0.002).status, ControlStatus::kOk);
  }
  law.Reset();
  ASSERT_EQ(law.Compute(a, qd, yd, zero1, zero1, 0.002).status, ControlStatus::kOk);
  const ControlOutput& crossed = law.Compute(b, qd, yd, zero1, zero1, 0.002);
  EXPECT_EQ(crossed.status, ControlStatus::kDynamicSingularity);
  EXPECT_NE(
      std::string(crossed.refusal).find(dense ? "det M2H1 changed sign" : "det G changed sign"),
      std::string::npos)
      << crossed.refusal;
}
INSTANTIATE_TEST_SUITE_P(DenseAndRecursive, AtTheDynamicSingularity,
                         ::testing::Values(OperationalAlgorithm::kDense,
                                           OperationalAlgorithm::kRecursive));

TEST(OperationalController, RecursiveAlgorithmNeedsNoInverseJacobian) {
  // The stretched pose: det J = 0, so the dense law cannot form H = J⁻¹, but y still has
  // authority through the coupling; the recursion gives the commanded ÿ there.
  const Model model = Model::FromDescription(PaperArm());
  const auto oc = OperationalCoordinates::Cartesian(model);
  Vector q(2), qd(2), yd(1), ydv(1), ydd(1);
  q << 0.3, 0.0;
  qd << 0.2, 0.1;
  yd << 0.1;
  ydv << 0.0;
  ydd << 0.5;
  OperationalController dense(model, oc, {}, nullptr);
  EXPECT_EQ(dense.Compute(q, qd, yd, ydv, ydd, 0.002).status, ControlStatus::kKinematicSingularity);
  OperationalController::Options opt;
  opt.algorithm = OperationalAlgorithm::kRecursive;
  OperationalController recursive(model, oc, opt, nullptr);
  const ControlOutput& out = recursive.Compute(q, qd, yd, ydv, ydd, 0.002);
  ASSERT_EQ(out.status, ControlStatus::kOk) << out.refusal;
  const Vector achieved = AchievedAcceleration(model, oc, q, qd, out.tau, recursive.controlled());
  EXPECT_NEAR(achieved[0], out.command[0], 1e-9 * std::max(1.0, std::abs(out.command[0])));
}

TEST(OperationalController, RecursiveAlgorithmWithoutMeasureAtThresholdZero) {
  // singularity_threshold 0 skips the measure's passes: no measure, the same torques (to
  // rounding: with the measure G comes from its passes by reciprocity, without from unit
  // torque passes).
  const Model model = Model::FromDescription(PaperArm());
  const auto oc = OperationalCoordinates::Cartesian(model);
  OperationalController::Options opt;
  opt.algorithm = OperationalAlgorithm::kRecursive;
  OperationalController with(model, oc, opt, nullptr);
  opt.singularity_threshold = 0.0;
  OperationalController without(model, oc, opt, nullptr);
  Vector q(2), qd(2), yd(1), z(1);
  q << -0.5, 1.4;
  qd << 0.1, -0.2;
  yd << 0.05;
  z << 0.0;
  const ControlOutput& a = with.Compute(q, qd, yd, z, z, 0.002);
  const ControlOutput& b = without.Compute(q, qd, yd, z, z, 0.002);
  ASSERT_EQ(a.status, ControlStatus::kOk);
  ASSERT_EQ(b.status, ControlStatus::kOk);
  EXPECT_TRUE(std::isnan(b.singularity.coupling_measure));
  EXPECT_GT(a.singularity.coupling_measure, 0.0);
  EXPECT_NEAR(a.tau[0], b.tau[0], 1e-12 * std::abs(b.tau[0]));
}

// Far beyond the drive: the unclipped torque above divergence_factor × torque_limit, or a joint
// acceleration above max_joint_acceleration, is refused instead of clipped.
TEST(OperationalController, ADivergingStepIsRefusedNotClipped) {
  const Model model = Model::FromDescription(PaperArm());
  const auto coords = OperationalCoordinates::Cartesian(model);
  Vector q(2), qd = Vector::Zero(2), yd(1), z(1);
  q << -0.5, 1.4;
  z << 0.0;
  yd << 0.3;  // far away: about 70 N m and 130 rad/s² unclipped
  OperationalController::Options o;
  OperationalController free_law(model, coords, o, nullptr);
  const ControlOutput& free_out = free_law.Compute(q, qd, yd, z, z, 0.01);
  ASSERT_EQ(free_out.status, ControlStatus::kOk);
  const double tau = std::abs(free_out.tau[0]);
  o.torque_limit = {tau / 5};
  o.divergence_factor = 10.0;  // 5 x the limit: clipped
  OperationalController clipping(model, coords, o, nullptr);
  EXPECT_EQ(clipping.Compute(q, qd, yd, z, z, 0.01).status, ControlStatus::kOk);
  EXPECT_TRUE(clipping.Compute(q, qd, yd, z, z, 0.01).saturated);
  o.divergence_factor = 4.0;  // 5 x the limit: refused
  OperationalController refusing(model, coords, o, nullptr);
  const ControlOutput& out = refusing.Compute(q, qd, yd, z, z, 0.01);
  EXPECT_EQ(out.status, ControlStatus::kDynamicSingularity);
  EXPECT_NE(std::string(out.refusal).find("diverges"), std::string::npos);
  EXPECT_EQ(out.tau.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(refusing.pid().integral()[0], 0.0);  // nothing committed
  o = {};
  o.max_joint_acceleration = 1.0;  // rad/s²
  OperationalController slow(model, coords, o, nullptr);
  EXPECT_EQ(slow.Compute(q, qd, yd, z, z, 0.01).status, ControlStatus::kDynamicSingularity);
  Vector p;
  coords.Evaluate(q, qd, &p, nullptr, nullptr);
  Vector on(1);
  on << p[1];  // on the reference, at rest, in the horizontal plane: q̈ = 0
  EXPECT_EQ(slow.Compute(q, qd, on, z, z, 0.01).status, ControlStatus::kOk);
}

TEST(OperationalController, NonFiniteOrMisSizedMeasurementIsAStatus) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController law(model, OperationalCoordinates::Cartesian(model), {}, nullptr);
  Vector q(2), qd(2), one(1);
  q << 0.3, std::nan("");
  qd.setZero();
  one << 0.0;
  EXPECT_EQ(law.Compute(q, qd, one, one, one, 0.0).status, ControlStatus::kInvalidMeasurement);
  Vector q3 = Vector::Zero(3);
  EXPECT_EQ(law.Compute(q3, qd, one, one, one, 0.0).status, ControlStatus::kInvalidMeasurement);
}

TEST(OperationalController, TorqueLimitClipsAndFreezesTheIntegrator) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController::Options opt;
  opt.torque_limit = {0.5};
  opt.divergence_factor = std::numeric_limits<double>::infinity();  // clip, never refuse
  OperationalController law(model, OperationalCoordinates::Cartesian(model), opt, nullptr);
  Vector q(2), qd = Vector::Zero(2), yd(1), z(1);
  q << -0.5, 1.4;
  yd << 0.3;  // far away: large torque
  z << 0.0;
  const ControlOutput& out = law.Compute(q, qd, yd, z, z, 0.01);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(std::abs(out.tau[0]), 0.5, 1e-15);
  EXPECT_EQ(law.pid().integral()[0], 0.0);
}

// The hand-over: a law taking over continues the previous law's integral (same size only), and
// its first command carries K_i ∫e = λ³ ∫e (eq. 15) with no error yet.
TEST(TrackingController, TakeOverContinuesTheIntegralOfTheSameSize) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController::Options opt;
  opt.pole = 10.0;
  OperationalController law(model, OperationalCoordinates::Cartesian(model), opt, nullptr);
  Vector q(2), qd = Vector::Zero(2), z = Vector::Zero(1);
  q << -0.5, 1.4;
  ControlOutput previous;
  previous.Resize(2, 1);
  previous.integral[0] = 0.002;
  law.TakeOver(previous);
  EXPECT_EQ(law.pid().integral()[0], 0.002);
  Vector p;
  OperationalCoordinates::Cartesian(model).Evaluate(q, qd, &p, nullptr, nullptr);
  Vector y(1);
  y << p[1];  // on the reference: e = ė = 0
  const ControlOutput& out = law.Compute(q, qd, y, z, z, 0.0);
  ASSERT_EQ(out.status, ControlStatus::kOk);
  EXPECT_NEAR(out.command[0], 1000.0 * 0.002, 1e-12);
  EXPECT_EQ(out.integral[0], 0.002);
  previous.Resize(2, 2);  // another law's two coordinates: nothing to continue
  previous.integral.setConstant(0.5);
  law.TakeOver(previous);
  EXPECT_EQ(law.pid().integral()[0], 0.0);
  previous.Resize(2, 1);
  previous.integral[0] = 0.002;
  law.TakeOver(previous);
  law.Reset();  // forgets
  EXPECT_EQ(law.pid().integral()[0], 0.0);
}

TEST(OperationalController, OptionsNameTheBadField) {
  const Model model = Model::FromDescription(PaperArm());
  const auto oc = OperationalCoordinates::Cartesian(model);
  auto field_of = [&](OperationalController::Options o) -> std::string {
    try {
      OperationalController law(model, oc, o, nullptr);
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return "";
  };
  OperationalController::Options o;
  o.controlled = {"x", "y"};
  EXPECT_EQ(field_of(o), "controlled");
  o.controlled = {"z"};
  EXPECT_EQ(field_of(o), "controlled[0]");
  o = {};
  o.pole = -1;
  EXPECT_EQ(field_of(o), "pole");
  o = {};
  o.kp = {1.0, 2.0};
  EXPECT_EQ(field_of(o), "kp");
  o = {};
  o.torque_limit = {1.0, -2.0};
  EXPECT_EQ(field_of(o), "torque_limit[1]");
  o = {};
  o.singularity_threshold = 2.0;
  EXPECT_EQ(field_of(o), "singularity_threshold");
  o = {};
  o.max_joint_acceleration = 0.0;
  EXPECT_EQ(field_of(o), "max_joint_acceleration");
  o = {};
  o.divergence_factor = 0.5;
  EXPECT_EQ(field_of(o), "divergence_factor");
}

TEST(JointSpaceController, Equation6GivesTheDesiredPassiveAcceleration) {
  Random rng(42);
  int checked = 0;
  for (int n = 2; n <= 4; ++n) {
    for (int trial = 0; trial < 40; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, true, n / 2));
      JointSpaceController law(model, {}, nullptr);
      const int r = model.num_active();
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 1.5);
      const Vector pd = RandomVector(rng, r, 1.0), pdv = RandomVector(rng, r, 1.0),
                   pdd = RandomVector(rng, r, 3.0);
      const ControlOutput& out = law.Compute(q, qd, pd, pdv, pdd, 0.0);
      if (out.status != ControlStatus::kOk) continue;
      const auto oc = OperationalCoordinates::JointAngles(model);
      const Vector achieved = AchievedAcceleration(model, oc, q, qd, out.tau, law.psi());
      EXPECT_LT((achieved - out.command).cwiseAbs().maxCoeff(),
                1e-9 * std::max(1.0, out.command.cwiseAbs().maxCoeff()));
      // ψ contains every passive joint.
      for (int k = 0; k < model.num_passive(); ++k) {
        EXPECT_TRUE((law.psi().array() == model.passive_joints()[k]).any());
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
}

TEST(JointSpaceController, SequentialReleaseMovesOnePassiveJointWithTheOthersLocked) {
  // One actuator, two passive joints: only one may be free at a time.
  Random rng(44);
  const Model model = Model::FromDescription(UniformChain({true, false, false}, 1.0, 0.3),
                                             /*sequential_release=*/true);
  for (int free_joint : {1, 2}) {
    JointSpaceController::Options o;
    o.locked = JointMask{1} << (free_joint == 1 ? 2 : 1);
    JointSpaceController law(model, o, nullptr);
    ASSERT_EQ(law.psi()[0], free_joint);
    for (int trial = 0; trial < 20; ++trial) {
      const Vector q = RandomVector(rng, 3, M_PI);
      Vector qd = RandomVector(rng, 3, 1.0);
      qd[free_joint == 1 ? 2 : 1] = 0.0;
      const Vector pd = RandomVector(rng, 1, 1.0), pdv = RandomVector(rng, 1, 1.0),
                   pdd = RandomVector(rng, 1, 3.0);
      const ControlOutput& out = law.Compute(q, qd, pd, pdv, pdd, 0.0);
      if (out.status != ControlStatus::kOk) continue;
      const Vector achieved = AchievedAcceleration(
          model, OperationalCoordinates::JointAngles(model), q, qd, out.tau, law.psi(), o.locked);
      EXPECT_NEAR(achieved[0], out.command[0], 1e-9 * std::max(1.0, std::abs(out.command[0])));
    }
  }
  // Both passive joints free at once is refused: one actuator cannot hold two.
  JointSpaceController::Options both;
  EXPECT_THROW(JointSpaceController(model, both, nullptr), InvalidInput);
  // And the operational law needs r >= n - r.
  EXPECT_THROW(OperationalController(model, OperationalCoordinates::Cartesian(model), {}, nullptr),
               InvalidInput);
}

TEST(JointSpaceController, PaperArmDeterminantIsM21) {
  const Model model = Model::FromDescription(PaperArm());
  JointSpaceController law(model, {}, nullptr);
  Vector q(2), qd = Vector::Zero(2), z = Vector::Zero(1);
  q << 0.2, 0.9;
  const ControlOutput& out = law.Compute(q, qd, z, z, z, 0.0);
  EXPECT_NEAR(out.singularity.det_coupling, 0.09 / 3 + 0.09 * std::cos(0.9) / 2, 1e-14);
  // M21 = m2 L² (1/3 + cos ψ / 2) = 0 at cos ψ = -2/3.
  q << 0.2, std::acos(-2.0 / 3.0);
  EXPECT_EQ(law.Compute(q, qd, z, z, z, 0.0).status, ControlStatus::kDynamicSingularity);
}

TEST(JointSpaceController, PsiMustHoldEveryPassiveJoint) {
  const Model model = Model::FromDescription(PaperArm());
  JointSpaceController::Options o;
  o.psi = {"q1"};
  try {
    JointSpaceController law(model, o, nullptr);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "psi");
  }
  o.psi = {"q7"};
  try {
    JointSpaceController law(model, o, nullptr);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "psi[0]");
  }
}

TEST(BrakeEngagedController, ComputedTorqueOnTheLockedChain) {
  Random rng(43);
  for (int n = 2; n <= 4; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true, n / 2));
    const int r = model.num_active();
    const auto joints = OperationalCoordinates::JointAngles(model);
    BrakeEngagedController law(model, joints, {}, nullptr);
    JointMask locked = 0;
    for (int k = 0; k < model.num_passive(); ++k)
      locked |= JointMask{1} << model.passive_joints()[k];
    Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 1.0);
    for (int k = 0; k < model.num_passive(); ++k) qd[model.passive_joints()[k]] = 0.0;
    const Vector yd = RandomVector(rng, r, 1.0), ydv = RandomVector(rng, r, 1.0),
                 ydd = RandomVector(rng, r, 3.0);
    const ControlOutput& out = law.Compute(q, qd, yd, ydv, ydd, 0.0);
    ASSERT_EQ(out.status, ControlStatus::kOk);
    const Vector achieved =
        AchievedAcceleration(model, joints, q, qd, out.tau, law.controlled(), locked);
    EXPECT_LT((achieved - out.command).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(BrakeEngagedController, TipCoordinateWithTheBrakeOn) {
  const Model model = Model::FromDescription(PaperArm());
  BrakeEngagedController::Options o;
  o.controlled = {"y"};
  const auto oc = OperationalCoordinates::Cartesian(model);
  BrakeEngagedController law(model, oc, o, nullptr);
  Vector q(2), qd(2), yd(1), ydv(1), ydd(1);
  q << -0.4, 1.2;
  qd << 0.5, 0.0;
  yd << 0.02;
  ydv << 0.1;
  ydd << 0.5;
  const ControlOutput& out = law.Compute(q, qd, yd, ydv, ydd, 0.0);
  ASSERT_EQ(out.status, ControlStatus::kOk);
  const Vector achieved = AchievedAcceleration(model, oc, q, qd, out.tau, law.controlled(), 0b10);
  EXPECT_NEAR(achieved[0], out.command[0], 1e-10);
}

TEST(PidGains, TriplePolePlacesAllThreePolesAtMinusLambda) {
  const PidGains g = PidGains::TriplePole(7.0, 1);
  // s³ + Kv s² + Kp s + Ki = (s + 7)³ = s³ + 21 s² + 147 s + 343.
  EXPECT_DOUBLE_EQ(g.kv[0], 21.0);
  EXPECT_DOUBLE_EQ(g.kp[0], 147.0);
  EXPECT_DOUBLE_EQ(g.ki[0], 343.0);
}

TEST(PidLaw, IntegralIsBounded) {
  PidLaw pid(PidGains::TriplePole(1.0, 1), 0.01);
  Vector e(1), z(1), a;
  e << 1.0;
  z << 0.0;
  for (int k = 0; k < 100; ++k) {
    pid.Command(e, z, z, 0.1, a);
    pid.Commit();
  }
  EXPECT_DOUBLE_EQ(pid.integral()[0], 0.01);
}

}  // namespace
}  // namespace passivearm
