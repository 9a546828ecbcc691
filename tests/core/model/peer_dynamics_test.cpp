// The model's kinematics and dynamics against two libraries nobody here wrote: Orocos KDL 1.5
// (Newton-Euler, the joint-space inertia, Coriolis and gravity terms, forward kinematics, the
// tip Jacobian and J̇q̇) and MuJoCo 2.2 (mj_fullM, the bias and passive forces, forward dynamics,
// the site Jacobian and acceleration, the energies), on random planar chains of n = 2..8 links
// with off-axis centres of mass, rotors, viscous friction, in-plane gravity and a tip payload.
// Each peer is compiled in where Debian's package is installed (scripts/setup-debian.sh installs
// both); a test whose peer is absent is reported as skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "passivearm/model/articulated_dynamics.hpp"
#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "peer_chain.hpp"
#include "random_chain.hpp"

#ifdef PASSIVEARM_WITH_KDL
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "kdl_chain.hpp"
#endif
#ifdef PASSIVEARM_WITH_MUJOCO
#include "mujoco_chain.hpp"
#endif

namespace passivearm {
namespace {

using testing::PeerChain;
using testing::RandomVector;

#if defined(PASSIVEARM_WITH_KDL) || defined(PASSIVEARM_WITH_MUJOCO)
// Both libraries work in double precision on the same rigid-body quantities, so they agree
// with the model to rounding: 1e-12 of the largest entry compared (or of 1); measured, at most
// 1.1e-14 (the dense forward dynamics), most quantities 1e-15.
constexpr double kRelative = 1e-12;

double Scale(const Eigen::Ref<const Eigen::MatrixXd>& reference) {
  return std::max(1.0, reference.cwiseAbs().maxCoeff());
}

#define EXPECT_CLOSE(ours, peer, what)                                       \
  EXPECT_LE(((ours) - (peer)).cwiseAbs().maxCoeff(), kRelative* Scale(peer)) \
      << (what) << ", n = " << n << ", trial " << trial << "\nours\n"        \
      << (ours) << "\npeer\n"                                                \
      << (peer)

constexpr int kTrials = 6;  // per n; gravity in every other one

// The tip as a peer reports it: position (x, y, angle in (−π, π]), the Jacobian's rows of x, y
// and the angle, and the acceleration at q̈ = qdd.
struct PeerTip {
  Eigen::Vector3d position, acceleration;
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;
};

// Ours against the peer's: the first rows of the Cartesian set (n = 2: x and y only), the tip
// angle unwrapped (ours is the sum of the joint angles).
void ExpectTipAgrees(const Model& model, const Vector& q, const Vector& qd, const Vector& qdd,
                     const PeerTip& peer, int n, int trial) {
  const OperationalCoordinates coordinates = OperationalCoordinates::Cartesian(model);
  const int rows = n == 2 ? 2 : 3;
  Vector p, jdot_qd;
  Matrix J;
  coordinates.Evaluate(q, qd, &p, &J, &jdot_qd);
  Eigen::VectorXd p_peer = peer.position.head(rows);
  if (rows == 3) {
    EXPECT_NEAR(p[2], q.sum(), 1e-12);
    p_peer[2] = p[2] + std::remainder(peer.position[2] - p[2], 2.0 * M_PI);
  }
  const Eigen::VectorXd p_ours = p.head(rows), acc_peer = peer.acceleration.head(rows);
  const Eigen::VectorXd acc_ours = J.topRows(rows) * qdd + jdot_qd.head(rows);
  const Eigen::MatrixXd J_ours = J.topRows(rows), J_peer = peer.jacobian.topRows(rows);
  EXPECT_CLOSE(p_ours, p_peer, "tip position");
  EXPECT_CLOSE(J_ours, J_peer, "tip Jacobian");
  EXPECT_CLOSE(acc_ours, acc_peer, "tip acceleration J q̈ + J̇q̇");
}
#endif

#ifdef PASSIVEARM_WITH_KDL

KDL::JntArray Kdl(const Vector& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

Vector Rotors(const ChainDescription& d) {
  Vector r(static_cast<int>(d.joints.size()));
  for (int i = 0; i < r.size(); ++i) r[i] = d.joints[i].rotor_inertia;
  return r;
}
Vector Viscous(const ChainDescription& d) {
  Vector v(static_cast<int>(d.joints.size()));
  for (int i = 0; i < v.size(); ++i) v[i] = d.joints[i].viscous;
  return v;
}

TEST(PeerKdl, InverseDynamicsInertiaCoriolisAndGravity) {
  Random rng(20261224);
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < kTrials; ++trial) {
      const ChainDescription d = PeerChain(rng, n, trial % 2 == 1);
      const Model model = Model::FromDescription(d);
      const KDL::Chain chain = testing::KdlChainOf(d);
      const KDL::Vector gravity(d.gravity.x(), d.gravity.y(), 0.0);
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 3.0),
                   qdd = RandomVector(rng, n, 10.0);

      KDL::ChainIdSolver_RNE rne(chain, gravity);
      KDL::JntArray tau_kdl(n);
      KDL::Wrenches external(chain.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(rne.CartToJnt(Kdl(q), Kdl(qd), Kdl(qdd), external, tau_kdl), 0);
      Vector tau;
      InverseDynamics(model, q, qd, qdd, tau);
      const Vector tau_peer =
          tau_kdl.data + Rotors(d).cwiseProduct(qdd) + Viscous(d).cwiseProduct(qd);
      EXPECT_CLOSE(tau, tau_peer, "Newton-Euler");

      KDL::ChainDynParam terms(chain, gravity);
      KDL::JntSpaceInertiaMatrix M_kdl(n);
      KDL::JntArray coriolis(n), gravity_torques(n);
      ASSERT_GE(terms.JntToMass(Kdl(q), M_kdl), 0);
      ASSERT_GE(terms.JntToCoriolis(Kdl(q), Kdl(qd), coriolis), 0);
      ASSERT_GE(terms.JntToGravity(Kdl(q), gravity_torques), 0);
      Matrix M;
      Vector h, g;
      InertiaMatrix(model, q, M);
      CoriolisCentrifugal(model, q, qd, h);
      GravityTorques(model, q, g);
      const Matrix M_peer = M_kdl.data + Matrix(Rotors(d).asDiagonal());
      const Vector h_peer = coriolis.data, g_peer = gravity_torques.data;
      EXPECT_CLOSE(M, M_peer, "inertia matrix");
      EXPECT_CLOSE(h, h_peer, "Coriolis and centrifugal");
      EXPECT_CLOSE(g, g_peer, "gravity");
    }
  }
}

TEST(PeerKdl, TipPositionJacobianAndDrift) {
  Random rng(1991);
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < kTrials; ++trial) {
      const ChainDescription d = PeerChain(rng, n, false);
      const Model model = Model::FromDescription(d);
      const KDL::Chain chain = testing::KdlChainOf(d);
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 3.0);

      KDL::Frame tip;
      ASSERT_GE(KDL::ChainFkSolverPos_recursive(chain).JntToCart(Kdl(q), tip), 0);
      KDL::Jacobian jacobian(n);
      ASSERT_GE(KDL::ChainJntToJacSolver(chain).JntToJac(Kdl(q), jacobian), 0);
      KDL::Twist drift;  // hybrid: base frame, reference point the tip
      KDL::ChainJntToJacDotSolver jdot(chain);
      ASSERT_GE(jdot.JntToJacDot(KDL::JntArrayVel(Kdl(q), Kdl(qd)), drift), 0);

      PeerTip peer{{tip.p.x(), tip.p.y(), 0.0},
                   {drift.vel(0), drift.vel(1), drift.rot(2)},
                   Eigen::Matrix<double, 3, Eigen::Dynamic>(3, n)};
      double roll, pitch;
      tip.M.GetRPY(roll, pitch, peer.position[2]);
      peer.jacobian << jacobian.data.row(0), jacobian.data.row(1), jacobian.data.row(5);
      ExpectTipAgrees(model, q, qd, Vector::Zero(n), peer, n, trial);  // at q̈ = 0: J̇q̇
    }
  }
}

#else
TEST(PeerKdl, InverseDynamicsInertiaCoriolisAndGravity) {
  GTEST_SKIP() << "Orocos KDL (liborocos-kdl-dev) not found at configure time";
}
TEST(PeerKdl, TipPositionJacobianAndDrift) {
  GTEST_SKIP() << "Orocos KDL (liborocos-kdl-dev) not found at configure time";
}
#endif  // PASSIVEARM_WITH_KDL

#ifdef PASSIVEARM_WITH_MUJOCO

using testing::ChainXml;
using testing::MujocoChain;

TEST(PeerMujoco, InertiaBiasForwardDynamicsAndEnergies) {
  Random rng(2022);
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < kTrials; ++trial) {
      const ChainDescription d = PeerChain(rng, n, trial % 2 == 1);
      const Model model = Model::FromDescription(d);
      MujocoChain peer(ChainXml(d));
      peer.model()->opt.enableflags |= mjENBL_ENERGY;
      ASSERT_EQ(peer.model()->nv, n);
      mjData* data = peer.data();
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 3.0),
                   tau = RandomVector(rng, n, 5.0);
      for (int i = 0; i < n; ++i) {
        data->qpos[i] = q[i];
        data->qvel[i] = qd[i];
        data->qfrc_applied[i] = tau[i];
      }
      mj_forward(peer.model(), data);

      Eigen::MatrixXd M_peer(n, n);
      mj_fullM(peer.model(), M_peer.data(), data->qM);  // symmetric: storage order is moot
      Eigen::VectorXd b_peer(n), qdd_peer(n);
      for (int i = 0; i < n; ++i) {
        b_peer[i] = data->qfrc_bias[i] - data->qfrc_passive[i];  // passive: −D q̇
        qdd_peer[i] = data->qacc[i];
      }
      Matrix M;
      Vector b, qdd_dense;
      InertiaMatrix(model, q, M);
      BiasForces(model, q, qd, b);
      ForwardDynamics(model, q, qd, tau, 0, qdd_dense);
      Vector net(n);
      for (int i = 0; i < n; ++i) net[i] = tau[i] - d.joints[i].viscous * qd[i];
      ArticulatedData articulated;
      ASSERT_TRUE(ArticulatedForwardDynamics(model, q, qd, net, 0, 0, &articulated));
      const Eigen::MatrixXd M_ours = M;
      const Eigen::VectorXd b_ours = b, dense_ours = qdd_dense, articulated_ours = articulated.qdd;
      EXPECT_CLOSE(M_ours, M_peer, "inertia matrix");
      EXPECT_CLOSE(b_ours, b_peer, "bias forces");
      EXPECT_CLOSE(dense_ours, qdd_peer, "forward dynamics (dense)");
      EXPECT_CLOSE(articulated_ours, qdd_peer, "forward dynamics (articulated body)");

      Eigen::VectorXd energy_ours(2), energy_peer(2);
      energy_ours << PotentialEnergy(model, q), KineticEnergy(model, q, qd);
      energy_peer << data->energy[0], data->energy[1];
      EXPECT_CLOSE(energy_ours, energy_peer, "potential and kinetic energy");
    }
  }
}

TEST(PeerMujoco, TipJacobianAndAcceleration) {
  Random rng(1992);
  for (int n = 2; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < kTrials; ++trial) {
      const ChainDescription d = PeerChain(rng, n, false);
      const Model model = Model::FromDescription(d);
      MujocoChain peer(ChainXml(d));
      mjData* data = peer.data();
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 3.0),
                   qdd = RandomVector(rng, n, 10.0);
      for (int i = 0; i < n; ++i) data->qpos[i] = q[i], data->qvel[i] = qd[i];
      mj_forward(peer.model(), data);
      Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, n), jacr(3, n);
      mj_jacSite(peer.model(), data, jacp.data(), jacr.data(), peer.tip());
      // The tip's acceleration at the chosen q̈ (MuJoCo's is the point's classical one).
      for (int i = 0; i < n; ++i) data->qacc[i] = qdd[i];
      mj_rnePostConstraint(peer.model(), data);
      double acc[6];  // (angular, linear), world frame
      mj_objectAcceleration(peer.model(), data, mjOBJ_SITE, peer.tip(), acc, 0);

      const double* x = data->site_xpos + 3 * peer.tip();
      const double* R = data->site_xmat + 9 * peer.tip();  // row-major rotation
      PeerTip tip{{x[0], x[1], std::atan2(R[3], R[0])},
                  {acc[3], acc[4], acc[2]},
                  Eigen::Matrix<double, 3, Eigen::Dynamic>(3, n)};
      tip.jacobian << jacp.row(0), jacp.row(1), jacr.row(2);
      ExpectTipAgrees(model, q, qd, qdd, tip, n, trial);
    }
  }
}

#else
TEST(PeerMujoco, InertiaBiasForwardDynamicsAndEnergies) {
  GTEST_SKIP() << "MuJoCo (libmujoco-dev) not found at configure time";
}
TEST(PeerMujoco, TipJacobianAndAcceleration) {
  GTEST_SKIP() << "MuJoCo (libmujoco-dev) not found at configure time";
}
#endif  // PASSIVEARM_WITH_MUJOCO

}  // namespace
}  // namespace passivearm
