// The two-joint closed form against three references: the dense dynamics (composite-rigid-body
// M, Newton-Euler b, an LU of the free rows) on random chains with gravity, every held and
// rotor-off pattern; eq. 17 written out for the paper's arm; and the energy balance,
// d(T + V)/dt = q̇ᵀτ, which checks M, h and g together without either.
#include "passivearm/model/two_link_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "paper_arm_closed_form.hpp"
#include "passivearm/model/articulated_dynamics.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/parameters.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

TEST(TwoLinkDynamics, EqualsTheDenseDynamicsForEveryHeldAndRotorPattern) {
  Random rng(29);
  int compared = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Model model = Model::FromDescription(RandomChain(rng, 2, trial % 5 != 0));
    const Vector q = RandomVector(rng, 2, 3.0), tau = RandomVector(rng, 2, 5.0);
    for (JointMask held = 0; held < 4; ++held) {
      for (JointMask rotor_off = 0; rotor_off < 4; ++rotor_off) {
        Vector qd = RandomVector(rng, 2, 4.0);
        for (int i = 0; i < 2; ++i) {
          if ((held >> i) & 1) qd[i] = 0.0;
        }
        Matrix M;
        Vector b, f;
        LinkStates links;
        InertiaAndBias(model, q, qd, links, M, b);
        FrictionTorques(model, qd, f);
        b -= f;  // rigid-body terms only
        for (int i = 0; i < 2; ++i) {
          if ((rotor_off >> i) & 1)
            M(i, i) -= model.theta()[StandardIndex(i, StandardParam::kRotor)];
        }
        Vector expected;
        ASSERT_TRUE(SolveFreeAccelerations(M, b, tau, held, expected));
        const Vector residual = M * expected + b - tau;
        double qdd[2], holding[2];
        ASSERT_TRUE(TwoLinkForwardDynamics(model, q.data(), qd.data(), tau.data(), held, rotor_off,
                                           qdd, holding));
        const double scale = 1.0 + expected.norm(), hscale = 1.0 + residual.norm();
        for (int i = 0; i < 2; ++i) {
          const bool is_held = (held >> i) & 1;
          EXPECT_NEAR(qdd[i], expected[i], 1e-12 * scale) << "trial " << trial << " held " << held;
          EXPECT_NEAR(holding[i], is_held ? residual[i] : 0.0, 1e-12 * hscale)
              << "trial " << trial << " held " << held;
          if (is_held) {
            EXPECT_EQ(qdd[i], 0.0);
          }
        }
        // ArticulatedForwardDynamics takes this path for every two-joint chain.
        ArticulatedData data;
        ASSERT_TRUE(ArticulatedForwardDynamics(model, q, qd, tau, held, rotor_off, &data));
        EXPECT_EQ(data.qdd[0], qdd[0]);
        EXPECT_EQ(data.qdd[1], qdd[1]);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 50 * 16);
}

TEST(TwoLinkDynamics, FollowsTheParametersOfAModelMadeWithTheta) {
  // The closed form reads sums of θ that the model forms with θ (Model::TwoLinkSums): a model
  // made by WithTheta from another's must give its own θ's dynamics, not the first one's.
  Random rng(31);
  for (int trial = 0; trial < 10; ++trial) {
    const Model first = Model::FromDescription(RandomChain(rng, 2, trial % 2 == 0));
    const Model other = Model::FromDescription(RandomChain(rng, 2, trial % 2 == 0));
    const Model model = first.WithTheta(Eigen::VectorXd(other.theta()));
    const Vector q = RandomVector(rng, 2, 3.0), qd = RandomVector(rng, 2, 4.0);
    const Vector tau = RandomVector(rng, 2, 5.0);
    Matrix M;
    Vector b, f, expected;
    LinkStates links;
    InertiaAndBias(model, q, qd, links, M, b);
    FrictionTorques(model, qd, f);
    b -= f;
    ASSERT_TRUE(SolveFreeAccelerations(M, b, tau, 0, expected));
    double qdd[2], holding[2];
    ASSERT_TRUE(TwoLinkForwardDynamics(model, q.data(), qd.data(), tau.data(), 0, 0, qdd, holding));
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(qdd[i], expected[i], 1e-12 * (1.0 + expected.norm())) << "trial " << trial;
  }
  // Only two-joint models form them.
  EXPECT_EQ(Model::FromDescription(RandomChain(rng, 3, true)).two_link_sums().m22[0], 0.0);
}

TEST(TwoLinkDynamics, PowerOfTheTorquesIsTheRateOfEnergy) {
  // Along q̇ and the computed q̈, d(T + V)/dt (central differences of the dense energies, rotor
  // included) equals q̇ᵀτ for the rigid-body torques τ.
  Random rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const Model model = Model::FromDescription(RandomChain(rng, 2, true));
    const Vector q = RandomVector(rng, 2, 3.0), qd = RandomVector(rng, 2, 3.0);
    const Vector tau = RandomVector(rng, 2, 4.0);
    double qdd[2], holding[2];
    ASSERT_TRUE(TwoLinkForwardDynamics(model, q.data(), qd.data(), tau.data(), 0, 0, qdd, holding));
    const Vector acc = Eigen::Map<const Vector>(qdd, 2);
    const double h = 1e-5;
    const auto energy = [&](double t) {
      const Vector qt = q + t * qd + 0.5 * t * t * acc, qdt = qd + t * acc;
      return KineticEnergy(model, qt, qdt) + PotentialEnergy(model, qt);
    };
    const double rate = (energy(h) - energy(-h)) / (2.0 * h);
    EXPECT_NEAR(rate, qd.dot(tau), 1e-6 * (1.0 + std::abs(qd.dot(tau)))) << "trial " << trial;
  }
}

TEST(TwoLinkDynamics, ThePapersArmFollowsEquation17) {
  // The paper's arm (with and without a tip mass) against eq. 17 written out for it
  // (tests/support/paper_arm_closed_form.hpp): q̈ = M⁻¹ (τ − b), friction included in b.
  for (const double mt : {0.0, 0.5}) {
    const Model model = Model::FromDescription(PaperArm(mt));
    Random rng(37);
    for (int trial = 0; trial < 30; ++trial) {
      const Vector q = RandomVector(rng, 2, M_PI), qd = RandomVector(rng, 2, 3.0);
      const Vector tau = RandomVector(rng, 2, 2.0);
      Matrix M;
      Vector b;
      testing::PaperClosedForm(qd[0], q[1], qd[1], mt, M, b);
      const Vector expected = M.inverse() * (tau - b);
      Vector f;
      FrictionTorques(model, qd, f);
      const Vector net = tau - f;
      double qdd[2], holding[2];
      ASSERT_TRUE(
          TwoLinkForwardDynamics(model, q.data(), qd.data(), net.data(), 0, 0, qdd, holding));
      for (int i = 0; i < 2; ++i)
        EXPECT_NEAR(qdd[i], expected[i], 1e-12 * (1.0 + expected.norm())) << "mt " << mt;
    }
  }
}

TEST(TwoLinkDynamics, ASingularFreeInertiaIsRefused) {
  const Model model = testing::MasslessChain(2);
  const double zero[2] = {0.0, 0.0}, tau[2] = {1.0, 1.0};
  double qdd[2] = {7.0, 7.0}, holding[2];
  for (JointMask held = 0; held < 3; ++held) {
    EXPECT_FALSE(TwoLinkForwardDynamics(model, zero, zero, tau, held, 0, qdd, holding));
    EXPECT_EQ(qdd[0], 0.0);
    EXPECT_EQ(qdd[1], 0.0);
  }
  // Both held: nothing to solve, the holds carry τ's opposite (no gravity, at rest).
  EXPECT_TRUE(TwoLinkForwardDynamics(model, zero, zero, tau, 3, 0, qdd, holding));
  EXPECT_EQ(holding[0], -1.0);
  EXPECT_EQ(holding[1], -1.0);
}

}  // namespace
}  // namespace passivearm
