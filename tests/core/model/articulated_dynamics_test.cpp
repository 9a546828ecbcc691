// The articulated-body forward dynamics against the dense one (composite-rigid-body M,
// Newton-Euler b, an LU of the free rows): random chains n = 2..8 with gravity, friction, rotor
// inertia and a tip mass, random held joints and rotors taken off, random states.
#include "passivearm/model/articulated_dynamics.hpp"

#include <gtest/gtest.h>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/parameters.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

// Dense reference: q̈ and the holds' torques for net torques `tau` (friction already off).
void DenseForward(const Model& model, const Vector& q, const Vector& qd, const Vector& tau,
                  JointMask held, JointMask rotor_off, Vector& qdd, Vector& holding) {
  const int n = model.dof();
  Matrix M;
  Vector b, f;
  LinkStates links;
  InertiaAndBias(model, q, qd, links, M, b);
  FrictionTorques(model, qd, f);
  b -= f;  // rigid-body terms only: the net torque has friction in it
  for (int i = 0; i < n; ++i) {
    if ((rotor_off >> i) & 1) M(i, i) -= model.theta()[StandardIndex(i, StandardParam::kRotor)];
  }
  ASSERT_TRUE(SolveFreeAccelerations(M, b, tau, held, qdd));
  const Vector residual = M * qdd + b - tau;
  holding.setZero(n);
  for (int i = 0; i < n; ++i) {
    if ((held >> i) & 1) holding[i] = residual[i];
  }
}

TEST(ArticulatedDynamics, EqualsTheDenseForwardDynamicsWithHeldJointsAndRotorsOff) {
  Random rng(17);
  int compared = 0;
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < 40; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, trial % 2 == 0));
      const JointMask all = (JointMask{1} << n) - 1;
      const JointMask held = trial % 4 < 2 ? 0 : static_cast<JointMask>(rng.NextU64()) & all;
      const JointMask rotor_off = trial % 3 == 0 ? static_cast<JointMask>(rng.NextU64()) & all : 0;
      const Vector q = RandomVector(rng, n, 3.0), tau = RandomVector(rng, n, 5.0);
      Vector qd = RandomVector(rng, n, 4.0);
      for (int i = 0; i < n; ++i) {
        if ((held >> i) & 1) qd[i] = 0.0;
      }
      Vector qdd_dense, holding_dense;
      DenseForward(model, q, qd, tau, held, rotor_off, qdd_dense, holding_dense);
      ArticulatedData data;
      ASSERT_TRUE(ArticulatedForwardDynamics(model, q, qd, tau, held, rotor_off, &data));
      const double scale = 1.0 + qdd_dense.norm(), hscale = 1.0 + holding_dense.norm();
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(data.qdd[i], qdd_dense[i], 1e-11 * scale) << "n " << n << " joint " << i;
        EXPECT_NEAR(data.holding[i], holding_dense[i], 1e-11 * hscale)
            << "n " << n << " joint " << i;
        if ((held >> i) & 1) {
          EXPECT_EQ(data.qdd[i], 0.0);
        }
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 7 * 40);
}

TEST(ArticulatedDynamics, WithoutGravityTheFirstAngleDoesNotMatter) {
  // The recursion skips q_1's sine and cosine without gravity: rotating the whole arm about the
  // base changes nothing, which the dense dynamics (absolute angles) confirms.
  Random rng(5);
  const Model model = Model::FromDescription(RandomChain(rng, 4, false));
  Vector q = RandomVector(rng, 4, 2.0);
  const Vector qd = RandomVector(rng, 4, 3.0), tau = RandomVector(rng, 4, 2.0);
  Vector qdd_dense, holding;
  DenseForward(model, q, qd, tau, 0, 0, qdd_dense, holding);
  q[0] += 1.234;
  Vector qdd_turned;
  DenseForward(model, q, qd, tau, 0, 0, qdd_turned, holding);
  ArticulatedData data;
  ASSERT_TRUE(ArticulatedForwardDynamics(model, q, qd, tau, 0, 0, &data));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(qdd_turned[i], qdd_dense[i], 1e-12 * (1.0 + qdd_dense.norm()));
    EXPECT_NEAR(data.qdd[i], qdd_dense[i], 1e-12 * (1.0 + qdd_dense.norm()));
  }
}

TEST(ArticulatedDynamics, AllHeldGivesTheStaticHoldingTorques) {
  // Every joint held at rest: q̈ = 0 and each hold carries g(q) − τ.
  Random rng(9);
  const Model model = Model::FromDescription(RandomChain(rng, 5, true));
  const Vector q = RandomVector(rng, 5, 3.0), qd = Vector::Zero(5), tau = RandomVector(rng, 5, 1.0);
  Vector g;
  GravityTorques(model, q, g);
  ArticulatedData data;
  ASSERT_TRUE(ArticulatedForwardDynamics(model, q, qd, tau, 0x1f, 0, &data));
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(data.qdd[i], 0.0);
    EXPECT_NEAR(data.holding[i], g[i] - tau[i], 1e-12 * (1.0 + g.norm()));
  }
}

TEST(ArticulatedDynamics, ANonPositiveArticulatedInertiaIsRefused) {
  // Three joints: two-joint chains take the closed form (two_link_dynamics_test.cpp).
  const Model model = testing::MasslessChain(3);
  ArticulatedData data;
  const Vector zero = Vector::Zero(3);
  EXPECT_FALSE(ArticulatedForwardDynamics(model, zero, zero, Vector::Ones(3), 0, 0, &data));
  EXPECT_EQ(data.qdd.norm(), 0.0);
}

}  // namespace
}  // namespace passivearm
