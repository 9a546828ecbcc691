// The two-joint closed form against two references nobody wrote for it: the dense dynamics
// (composite-rigid-body M, Newton-Euler b, an LU of the free rows) on random chains with
// gravity, every held and rotor-off pattern; and the energy balance, d(T + V)/dt = q̇ᵀτ, which
// checks M, h and g together without either.
#include "passivearm/model/two_link_dynamics.hpp"

#include <gtest/gtest.h>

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

TEST(TwoLinkDynamics, ASingularFreeInertiaIsRefused) {
  ChainDescription d = UniformChain({true, true});
  Model model = Model::FromDescription(d);
  ParamVector theta = model.theta();
  for (int i = 0; i < 2; ++i) {
    theta[StandardIndex(i, StandardParam::kInertia)] = 0.0;
    theta[StandardIndex(i, StandardParam::kMass)] = 0.0;
    theta[StandardIndex(i, StandardParam::kMomentX)] = 0.0;
    theta[StandardIndex(i, StandardParam::kRotor)] = 0.0;
  }
  model = model.WithTheta(theta);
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
