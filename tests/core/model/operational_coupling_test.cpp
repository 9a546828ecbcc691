// The coupling of eq. 13 against the paper's arm in closed form, and its edge cases.
#include "passivearm/model/operational_coupling.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <vector>

#include "paper_arm_closed_form.hpp"
#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/dynamics.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::PaperClosedForm;
using testing::PaperJacobian;

// y controlled (x compensates) or x controlled (y compensates): M2 H1 is the scalar
// (row ψ of M) · (column of J⁻¹ for the compensating coordinate).
TEST(OperationalCoupling, PaperArmMatchesTheClosedForm) {
  const Model model = Model::FromDescription(PaperArm(0.5));
  const OperationalCoordinates coords = OperationalCoordinates::Cartesian(model);
  for (int controlled : {1, 0}) {
    IndexList y(1);
    y << controlled;
    CouplingData data(model, y);
    EXPECT_EQ(data.compensating[0], 1 - controlled);
    for (double psi : {0.4, 1.2, 2.0, -2.6}) {
      Vector q(2), qd(2);
      q << 0.7, psi;
      qd << 0.3, -0.8;
      const SingularityReport& s = EvaluateCoupling(model, coords, q, qd, 1e-6, &data);
      Matrix M;
      Vector b;
      PaperClosedForm(qd[0], psi, qd[1], 0.5, M, b);
      const Matrix J = PaperJacobian(q[0], psi);
      const Eigen::Matrix2d H = Eigen::Matrix2d(J).inverse();
      const Eigen::Vector2d h1 = H.col(1 - controlled), m2 = M.row(1).transpose();
      const double coupling = m2.dot(h1);
      EXPECT_NEAR(s.det_coupling / coupling, 1.0, 1e-12) << psi;
      EXPECT_NEAR(s.det_jacobian, 0.09 * std::sin(psi), 1e-14) << psi;  // det J = L² sin ψ
      // n - r = 1: |cos| of the angle between the row M2 and the column H1.
      EXPECT_NEAR(s.coupling_measure, std::abs(coupling) / (m2.norm() * h1.norm()), 1e-12);
      EXPECT_NEAR(s.jacobian_measure,
                  std::abs(J.determinant()) / (J.row(0).norm() * J.row(1).norm()), 1e-12);
      EXPECT_LT((data.M - M).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((data.b - b).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(OperationalCoupling, TwoJointTermsEqualTheGeneralDynamics) {
  // Two joints take M and b in closed form: against the composite-rigid-body M and the
  // Newton-Euler b (with gravity, friction and rotors) on random chains.
  Random rng(41);
  for (int trial = 0; trial < 40; ++trial) {
    const Model model = Model::FromDescription(testing::RandomChain(rng, 2, trial % 2 == 0, 1));
    const OperationalCoordinates coords = OperationalCoordinates::Cartesian(model);
    IndexList y(1);
    y << 1;
    CouplingData data(model, y);
    const Vector q = testing::RandomVector(rng, 2, 3.0), qd = testing::RandomVector(rng, 2, 3.0);
    EvaluateCoupling(model, coords, q, qd, 0.0, &data);
    Matrix M;
    Vector b;
    LinkStates links;
    InertiaAndBias(model, q, qd, links, M, b);
    EXPECT_LT((data.M - M).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
    EXPECT_LT((data.b - b).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + b.cwiseAbs().maxCoeff()));
  }
}

// Every number of one evaluation, NaNs equal to NaNs.
void ExpectSameBits(double a, double b, const char* what) {
  EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0)
      << what << ": " << a << " against " << b;
}

// Two joints with one passive (CouplingData::two_joints_one_passive) take a closed form: against
// the general path on the same data with the flag cleared, every number the same bit for bit,
// over random chains with either joint passive, gravity on and off, coordinate sets of x, y,
// the tip angle and the joint angles with every choice of the controlled one, and states on
// and near the kinematic singularity (ψ = 0, where the Cartesian J is singular).
TEST(OperationalCoupling, TwoJointsOnePassiveClosedFormIsTheGeneralPathBitForBit) {
  Random rng(43);
  int coupled = 0, refused = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Model model = Model::FromDescription(testing::RandomChain(rng, 2, trial % 2 == 0, 1));
    ASSERT_EQ(model.num_passive(), 1);
    using C = Coordinate;
    const std::vector<std::vector<C>> sets = {{C::TipX(), C::TipY()},
                                              {C::TipAngle(), C::TipY()},
                                              {C::Joint(0), C::TipX()},
                                              {C::Joint(1), C::Joint(0)}};
    for (const std::vector<C>& set : sets) {
      const OperationalCoordinates coords(model, set);
      for (int controlled : {0, 1}) {
        IndexList y(1);
        y << controlled;
        CouplingData closed(model, y), general(model, y);
        ASSERT_TRUE(closed.two_joints_one_passive);
        general.two_joints_one_passive = false;
        Vector q = testing::RandomVector(rng, 2, M_PI), qd = testing::RandomVector(rng, 2, 3.0);
        if (trial % 5 == 0) q[1] = trial % 10 == 0 ? 0.0 : 1e-9;  // on and near ψ = 0
        const SingularityReport a = EvaluateCoupling(model, coords, q, qd, 1e-6, &closed);
        const SingularityReport b = EvaluateCoupling(model, coords, q, qd, 1e-6, &general);
        ExpectSameBits(a.det_jacobian, b.det_jacobian, "det J");
        ExpectSameBits(a.jacobian_measure, b.jacobian_measure, "Jacobian measure");
        ExpectSameBits(a.det_coupling, b.det_coupling, "det M2H1");
        ExpectSameBits(a.coupling_measure, b.coupling_measure, "coupling measure");
        if (std::isnan(b.det_coupling)) {
          ++refused;
          continue;
        }
        ++coupled;
        for (int i = 0; i < 2; ++i) {
          ExpectSameBits(closed.H1(i, 0), general.H1(i, 0), "H1");
          ExpectSameBits(closed.M2(0, i), general.M2(0, i), "M2");
        }
        ExpectSameBits(closed.M2H1(0, 0), general.M2H1(0, 0), "M2H1");
      }
    }
  }
  EXPECT_GT(coupled, 600);
  EXPECT_GT(refused, 20);  // the singular states took the measure's early return
}

TEST(OperationalCoupling, NoCouplingAtTheKinematicSingularity) {
  const Model model = Model::FromDescription(PaperArm());
  IndexList y(1);
  y << 1;
  CouplingData data(model, y);
  Vector q(2), qd = Vector::Zero(2);
  q << 0.3, 0.0;  // stretched out: sin ψ = 0
  const SingularityReport& s =
      EvaluateCoupling(model, OperationalCoordinates::Cartesian(model), q, qd, 1e-6, &data);
  EXPECT_EQ(s.jacobian_measure, 0.0);
  EXPECT_TRUE(std::isnan(s.coupling_measure));
  EXPECT_TRUE(std::isnan(s.det_coupling));
}

TEST(OperationalCoupling, NonFiniteOrMisSizedStateGivesNaNEverywhere) {
  const Model model = Model::FromDescription(PaperArm());
  const OperationalCoordinates coords = OperationalCoordinates::Cartesian(model);
  IndexList y(1);
  y << 1;
  CouplingData data(model, y);
  Vector q(2), qd = Vector::Zero(2);
  q << 0.3, NAN;
  EXPECT_TRUE(std::isnan(EvaluateCoupling(model, coords, q, qd, 1e-6, &data).det_jacobian));
  const Vector q3 = Vector::Zero(3);
  EXPECT_TRUE(std::isnan(EvaluateCoupling(model, coords, q3, qd, 1e-6, &data).jacobian_measure));
}

TEST(OperationalCoupling, FullyActuatedChainHasNothingToCouple) {
  const Model model = Model::FromDescription(UniformChain({true, true}));
  IndexList y(2);
  y << 0, 1;
  CouplingData data(model, y);
  EXPECT_EQ(data.compensating.size(), 0);
  Vector q(2), qd = Vector::Zero(2);
  q << 0.3, 1.0;
  const SingularityReport& s =
      EvaluateCoupling(model, OperationalCoordinates::Cartesian(model), q, qd, 1e-6, &data);
  EXPECT_EQ(s.det_coupling, 1.0);
  EXPECT_EQ(s.coupling_measure, 1.0);
}

}  // namespace
}  // namespace passivearm
