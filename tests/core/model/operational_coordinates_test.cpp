// Operational coordinates: the paper's eq. 18-19, and J, J̇q̇ against finite differences.
#include "passivearm/model/operational_coordinates.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "passivearm/model/error.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

TEST(OperationalCoordinates, PaperArmMatchesEquations18And19) {
  const Model model = Model::FromDescription(PaperArm());
  const OperationalCoordinates oc = OperationalCoordinates::Cartesian(model);
  Vector q(2), qd(2), p, jd;
  q << 0.7, 1.3;
  qd.setZero();
  Matrix J;
  oc.Evaluate(q, qd, &p, &J, &jd);
  const double L = 0.3, f = q[0], s = q[0] + q[1];
  EXPECT_NEAR(p[0], L * std::cos(f) + L * std::cos(s), 1e-15);
  EXPECT_NEAR(p[1], L * std::sin(f) + L * std::sin(s), 1e-15);
  EXPECT_NEAR(J(0, 0), L * (-std::sin(f) - std::sin(s)), 1e-15);
  EXPECT_NEAR(J(0, 1), -L * std::sin(s), 1e-15);
  EXPECT_NEAR(J(1, 0), L * (std::cos(f) + std::cos(s)), 1e-15);
  EXPECT_NEAR(J(1, 1), L * std::cos(s), 1e-15);
  EXPECT_NEAR(J.determinant(), L * L * std::sin(q[1]), 1e-15);  // det J = L² sin ψ
}

TEST(OperationalCoordinates, JacobianAndDriftMatchFiniteDifferences) {
  Random rng(31);
  for (int n = 2; n <= 6; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, false));
    std::vector<Coordinate> c = {Coordinate::TipY(), Coordinate::TipAngle(), Coordinate::TipX()};
    for (int j = 0; static_cast<int>(c.size()) < n; ++j) c.push_back(Coordinate::Joint(n - 1 - j));
    c.resize(n);
    const OperationalCoordinates oc(model, c);
    const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0);
    Vector p, jd;
    Matrix J;
    oc.Evaluate(q, qd, &p, &J, &jd);
    const double eps = 1e-6;
    for (int i = 0; i < n; ++i) {
      Vector qp = q, qm = q, pp, pm;
      qp[i] += eps;
      qm[i] -= eps;
      oc.Evaluate(qp, qd, &pp, nullptr, nullptr);
      oc.Evaluate(qm, qd, &pm, nullptr, nullptr);
      EXPECT_LT(((pp - pm) / (2 * eps) - J.col(i)).cwiseAbs().maxCoeff(), 1e-8);
    }
    // J̇ q̇ = d/dt (J(q(t))) q̇ along q(t) = q + t q̇.
    Matrix Jp, Jm;
    oc.Evaluate(q + eps * qd, qd, nullptr, &Jp, nullptr);
    oc.Evaluate(q - eps * qd, qd, nullptr, &Jm, nullptr);
    const Vector fd = (Jp - Jm) / (2 * eps) * qd;
    EXPECT_LT((fd - jd).cwiseAbs().maxCoeff(), 1e-7);
  }
}

// Joint names are user input: bounded, digits only, no leading zero (a name of 80 digits once
// made std::stoi throw out of a config reader).
TEST(OperationalCoordinates, PositionsAloneAreThoseOfTheFullEvaluation) {
  // A recording asks for p alone: the same bits as with J and J̇q̇ beside it.
  Random rng(43);
  for (int n = 2; n <= 6; ++n) {
    const Model model = Model::FromDescription(testing::RandomChain(rng, n, false));
    for (const OperationalCoordinates& coords :
         {OperationalCoordinates::Cartesian(model), OperationalCoordinates::JointAngles(model)}) {
      const Vector q = testing::RandomVector(rng, n, 3.0), qd = testing::RandomVector(rng, n, 2.0);
      Vector p_alone, p_full, drift;
      Matrix J;
      coords.Evaluate(q, qd, &p_alone, nullptr, nullptr);
      coords.Evaluate(q, qd, &p_full, &J, &drift);
      ASSERT_EQ(p_alone.size(), n);
      for (int k = 0; k < n; ++k) EXPECT_EQ(p_alone[k], p_full[k]) << "n " << n << " k " << k;
    }
  }
}

TEST(JointNumber, AcceptsQkOnly) {
  EXPECT_EQ(JointNumber("q1"), 1);
  EXPECT_EQ(JointNumber("q12"), 12);
  EXPECT_EQ(JointNumber("q999"), 999);
  for (const char* bad : {"q", "q0", "q01", "q1000", "q1a", "x", "Q1", "q-1", "q 1", "q\xff"})
    EXPECT_EQ(JointNumber(bad), -1) << bad;
  EXPECT_EQ(JointNumber("q" + std::string(80, '8')), -1);
  EXPECT_THROW(Coordinate::Parse("q" + std::string(80, '8'), "controlled[0]"), InvalidInput);
}

TEST(OperationalCoordinates, RejectsBadLists) {
  const Model model = Model::FromDescription(PaperArm());
  EXPECT_THROW(OperationalCoordinates(model, {Coordinate::TipX()}), InvalidInput);
  EXPECT_THROW(OperationalCoordinates(model, {Coordinate::TipX(), Coordinate::TipX()}),
               InvalidInput);
  EXPECT_THROW(OperationalCoordinates(model, {Coordinate::TipX(), Coordinate::Joint(5)}),
               InvalidInput);
  EXPECT_THROW(Coordinate::Parse("z", "controlled[0]"), InvalidInput);
  EXPECT_EQ(Coordinate::Parse("q2", "f").joint, 1);
}

}  // namespace
}  // namespace passivearm
