// The momentum-form regressors against independent oracles: the inertia matrix, finite
// differences of the kinetic energy, and inverse dynamics along a trajectory.
#include "passivearm/model/momentum_regressor.hpp"

#include <gtest/gtest.h>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/model.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

struct Case {
  Model model;
  Vector q, qd, qdd;
};

Case RandomCase(Random& rng, int n, bool gravity) {
  ChainDescription d = testing::RandomChain(rng, n, gravity);
  d.tip_mass = rng.Uniform(0.0, 0.5);
  d.coulomb_smoothing_velocity = 0.3;  // smooth enough for the finite differences below
  Case c{Model::FromDescription(d), Vector(n), Vector(n), Vector(n)};
  for (int i = 0; i < n; ++i) {
    c.q[i] = rng.Uniform(-3, 3);
    c.qd[i] = rng.Uniform(-2, 2);
    c.qdd[i] = rng.Uniform(-5, 5);
  }
  return c;
}

TEST(MomentumRegressor, MomentumIsTheInertiaMatrixTimesVelocity) {
  Random rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Case c = RandomCase(rng, 2 + trial % 6, trial % 2);
    RegressorMatrix Yp, Yw;
    MomentumRegressor(c.model, c.q, c.qd, Yp, Yw);
    Matrix M;
    InertiaMatrix(c.model, c.q, M);
    const Vector p = M * c.qd;
    EXPECT_LT((Yp * c.model.theta() - p).norm(), 1e-12 * (1 + p.norm())) << "trial " << trial;
    // T = ½ q̇ᵀ p.
    EXPECT_NEAR(0.5 * c.qd.dot(Yp * c.model.theta()), KineticEnergy(c.model, c.q, c.qd), 1e-12);
  }
}

TEST(MomentumRegressor, WorkRowsAreMinusTheEnergyGradientPlusGravityAndFriction) {
  Random rng(12);
  for (int trial = 0; trial < 40; ++trial) {
    const Case c = RandomCase(rng, 2 + trial % 6, trial % 2);
    const int n = c.model.dof();
    RegressorMatrix Yp, Yw;
    MomentumRegressor(c.model, c.q, c.qd, Yp, Yw);
    Vector g, f, expected(n);
    GravityTorques(c.model, c.q, g);
    FrictionTorques(c.model, c.qd, f);
    const double h = 1e-6;
    for (int k = 0; k < n; ++k) {
      Vector qp = c.q, qm = c.q;
      qp[k] += h;
      qm[k] -= h;
      const double dT =
          (KineticEnergy(c.model, qp, c.qd) - KineticEnergy(c.model, qm, c.qd)) / (2 * h);
      expected[k] = -dT + g[k] + f[k];
    }
    EXPECT_LT((Yw * c.model.theta() - expected).norm(), 1e-7 * (1 + expected.norm()))
        << "trial " << trial;
  }
}

TEST(MomentumRegressor, MomentumRateAndWorkRowsGiveInverseDynamics) {
  // Along q(t) = q + q̇ t + ½ q̈ t²: d/dt (Y_p θ) + Y_w θ = M q̈ + b = τ.
  Random rng(13);
  for (int trial = 0; trial < 40; ++trial) {
    const Case c = RandomCase(rng, 2 + trial % 6, trial % 2);
    const double h = 1e-5;
    auto momentum = [&](double t) {
      const Vector q = c.q + c.qd * t + 0.5 * c.qdd * t * t;
      const Vector qd = c.qd + c.qdd * t;
      RegressorMatrix Yp, Yw;
      MomentumRegressor(c.model, q, qd, Yp, Yw);
      return Vector(Yp * c.model.theta());
    };
    RegressorMatrix Yp, Yw;
    MomentumRegressor(c.model, c.q, c.qd, Yp, Yw);
    const Vector lhs = (momentum(h) - momentum(-h)) / (2 * h) + Yw * c.model.theta();
    Vector tau;
    InverseDynamics(c.model, c.q, c.qd, c.qdd, tau);
    EXPECT_LT((lhs - tau).norm(), 1e-6 * (1 + tau.norm())) << "trial " << trial;
  }
}

}  // namespace
}  // namespace passivearm
