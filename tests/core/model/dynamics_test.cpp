// Dynamics against independent oracles: the paper's closed forms (eq. 17 and the tip-mass
// expressions of docs/equations.md), symmetry and definiteness, the power identity, energy balance,
// closed-form gravity torques, and forward dynamics with brakes as the inverse of Newton-Euler.
#include "passivearm/model/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "paper_arm_closed_form.hpp"
#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/model.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::PaperClosedForm;
using testing::RandomChain;
using testing::RandomVector;

TEST(Dynamics, PaperArmMatchesEquation17) {
  for (double mt : {0.0, 0.5}) {
    const Model model = Model::FromDescription(PaperArm(mt));
    Random rng(7);
    for (int trial = 0; trial < 50; ++trial) {
      const Vector q = RandomVector(rng, 2, M_PI), qd = RandomVector(rng, 2, 3.0);
      Matrix M, Mref;
      Vector b, bref;
      InertiaMatrix(model, q, M);
      BiasForces(model, q, qd, b);
      PaperClosedForm(qd[0], q[1], qd[1], mt, Mref, bref);
      EXPECT_LT((M - Mref).cwiseAbs().maxCoeff(), 1e-12) << "mt " << mt;
      EXPECT_LT((b - bref).cwiseAbs().maxCoeff(), 1e-12) << "mt " << mt;
    }
  }
}

TEST(Dynamics, TipMassIsNotAHeavierLink) {
  // docs/equations.md: 0.5 kg at the tip differs from m2 + 0.5 kg.
  ChainDescription heavier = PaperArm();
  heavier.links[1].mass += 0.5;
  const Model a = Model::FromDescription(PaperArm(0.5)), b = Model::FromDescription(heavier);
  Vector q(2);
  q << 0.3, 1.1;
  Matrix Ma, Mb;
  InertiaMatrix(a, q, Ma);
  InertiaMatrix(b, q, Mb);
  EXPECT_GT(std::abs(Ma(1, 1) - Mb(1, 1)), 1e-3);
}

TEST(Dynamics, InertiaIsSymmetricPositiveDefinite) {
  Random rng(11);
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < 10; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, trial % 2));
      Matrix M;
      InertiaMatrix(model, RandomVector(rng, n, M_PI), M);
      EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "n " << n;
    }
  }
}

// The O(n) kinetic energy against ½ q̇ᵀ M q̇ with the composite-inertia M (a different
// algorithm: world-frame composite bodies, not link-frame velocities), rotors included.
TEST(Dynamics, KineticEnergyIsHalfQdMQd) {
  Random rng(16);
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < 10; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, trial % 2));
      const Vector q = RandomVector(rng, n, 4.0 * M_PI), qd = RandomVector(rng, n, 3.0);
      Matrix M;
      InertiaMatrix(model, q, M);
      const double dense = 0.5 * qd.dot(M * qd);
      EXPECT_NEAR(KineticEnergy(model, q, qd), dense, 1e-13 * dense) << "n " << n;
    }
  }
}

TEST(Dynamics, InverseDynamicsIsMqddPlusB) {
  Random rng(12);
  for (int n = 2; n <= 6; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true));
    const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0),
                 qdd = RandomVector(rng, n, 5.0);
    Matrix M;
    Vector b, tau;
    InertiaMatrix(model, q, M);
    BiasForces(model, q, qd, b);
    InverseDynamics(model, q, qd, qdd, tau);
    EXPECT_LT((tau - (M * qdd + b)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Dynamics, PowerIdentityHolds) {
  // q̇ᵀ (Ṁ q̇ - 2 h) = 0 with Ṁ = dM/dt along q̇ by central differences.
  Random rng(13);
  for (int n = 2; n <= 6; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, false));
    const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0);
    const double eps = 1e-6;
    Matrix Mp, Mm;
    InertiaMatrix(model, q + eps * qd, Mp);
    InertiaMatrix(model, q - eps * qd, Mm);
    const Matrix Mdot = (Mp - Mm) / (2 * eps);
    Vector h;
    CoriolisCentrifugal(model, q, qd, h);
    const double power = qd.dot(Mdot * qd - 2.0 * h);
    EXPECT_NEAR(power, 0.0, 1e-7 * (1.0 + std::abs(qd.dot(Mdot * qd)))) << "n " << n;
  }
}

TEST(Dynamics, EnergyRateEqualsTorquePowerMinusFriction) {
  // d(T + V)/dt = q̇ᵀ (u - friction) along the forward dynamics.
  Random rng(14);
  for (int n = 2; n <= 6; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true));
    const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0),
                 u = RandomVector(rng, n, 3.0);
    Vector qdd, f;
    ForwardDynamics(model, q, qd, u, 0, qdd);
    FrictionTorques(model, qd, f);
    auto energy = [&](const Vector& qq, const Vector& vv) {
      return KineticEnergy(model, qq, vv) + PotentialEnergy(model, qq);
    };
    const double eps = 1e-6;
    const double rate =
        (energy(q + eps * qd, qd + eps * qdd) - energy(q - eps * qd, qd - eps * qdd)) / (2 * eps);
    EXPECT_NEAR(rate, qd.dot(u - f), 1e-6 * (1.0 + std::abs(qd.dot(u)))) << "n " << n;
  }
}

TEST(Dynamics, GravityMatchesClosedFormForTwoRods) {
  ChainDescription d = PaperArm();
  d.gravity = Vector2(0.0, -9.81);
  const Model model = Model::FromDescription(d);
  Vector q(2);
  q << 0.4, -0.9;
  Vector g;
  GravityTorques(model, q, g);
  const double L = 0.3, m1 = 2.0, m2 = 1.0, gr = 9.81;
  const double g2 = m2 * gr * L / 2 * std::cos(q[0] + q[1]);
  const double g1 = (m1 * L / 2 + m2 * L) * gr * std::cos(q[0]) + g2;
  EXPECT_NEAR(g[0], g1, 1e-12);
  EXPECT_NEAR(g[1], g2, 1e-12);
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamicsWithBrakes) {
  Random rng(15);
  for (int n = 2; n <= 6; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true, n / 2));
    JointMask locked = 0;
    for (int k = 0; k < model.num_passive(); ++k)
      locked |= JointMask{1} << model.passive_joints()[k];
    const Vector q = RandomVector(rng, n, M_PI);
    Vector qd = RandomVector(rng, n, 2.0);
    for (int k = 0; k < model.num_passive(); ++k) qd[model.passive_joints()[k]] = 0.0;
    const Vector u = RandomVector(rng, n, 3.0);
    Vector qdd, brake, tau;
    ForwardDynamics(model, q, qd, u, locked, qdd, &brake);
    InverseDynamics(model, q, qd, qdd, tau);
    for (int i = 0; i < n; ++i) {
      if (locked & (JointMask{1} << i)) {
        EXPECT_EQ(qdd[i], 0.0);
        EXPECT_NEAR(tau[i], u[i] + brake[i], 1e-10);  // the brake supplies the difference
      } else {
        EXPECT_NEAR(tau[i], u[i], 1e-10);
        EXPECT_EQ(brake[i], 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace passivearm
