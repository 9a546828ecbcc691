// The KDL peer of bench_controller and of tests/core/control/peer_law_test.cpp, built only
// where Debian's liborocos-kdl-dev is installed (PASSIVEARM_WITH_KDL): eq. 14 as an Orocos KDL 1.5
// user writes it for a planar chain — the joint-space inertia, Coriolis and gravity terms from
// ChainDynParam (the rotor J_M and the viscous D q̇ added by hand, the joints' own inertia and
// damping fields left at 0), the tip Jacobian from ChainJntToJacSolver, the drift J̇q̇ from
// ChainJntToJacDotSolver, then the stacked system of peer_law.hpp. Solvers and arrays are made
// once; a call allocates nothing of its own.
#pragma once

#include <kdl/chaindynparam.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <vector>

#include "kdl_chain.hpp"
#include "passivearm/model/chain_description.hpp"
#include "peer_law.hpp"

namespace passivearm::testing {

class KdlLaw {
 public:
  // `controlled`: -1 for x, -2 for y, -3 for θ, j >= 0 for joint j's angle, one per active
  // joint (peer_law.hpp).
  KdlLaw(const ChainDescription& d, const std::vector<int>& controlled)
      : n_(static_cast<int>(d.links.size())),
        chain_(KdlChainOf(d)),
        dynamics_(chain_, KDL::Vector(d.gravity.x(), d.gravity.y(), 0.0)),
        jacobian_solver_(chain_),
        drift_solver_(chain_),
        controlled_(controlled),
        q_(n_),
        qd_(n_),
        coriolis_(n_),
        gravity_(n_),
        M_kdl_(n_),
        jacobian_(n_) {
    for (const JointDescription& j : d.joints) {
      active_.push_back(j.active);
      rotor_.push_back(j.rotor_inertia);
      viscous_.push_back(j.viscous);
    }
  }

  // KDL's solvers keep a reference to chain_: no copies.
  KdlLaw(const KdlLaw&) = delete;
  KdlLaw& operator=(const KdlLaw&) = delete;

  void SetState(const double* q, const double* qd) {
    for (int i = 0; i < n_; ++i) q_(i) = q[i], qd_(i) = qd[i];
  }

  // The active joints' torques (in joint order) for the commanded accelerations `a`.
  void Law(const double* a, double* tau) {
    const int n = n_;
    dynamics_.JntToMass(q_, M_kdl_);
    dynamics_.JntToCoriolis(q_, qd_, coriolis_);
    dynamics_.JntToGravity(q_, gravity_);
    jacobian_solver_.JntToJac(q_, jacobian_);
    KDL::Twist drift;
    drift_solver_.JntToJacDot(KDL::JntArrayVel(q_, qd_), drift);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) M_[i * n + j] = M_kdl_(i, j) + (i == j ? rotor_[i] : 0.0);
      b_[i] = coriolis_(i) + gravity_(i) + viscous_[i] * qd_(i);
      jac_xy_[i] = jacobian_(0, i);
      jac_xy_[n + i] = jacobian_(1, i);
    }
    const double drift_xy[2] = {drift.vel.x(), drift.vel.y()};
    StackedLawTorques(n, active_, controlled_, M_, b_, jac_xy_, drift_xy, a, tau);
  }

 private:
  int n_;
  KDL::Chain chain_;
  KDL::ChainDynParam dynamics_;
  KDL::ChainJntToJacSolver jacobian_solver_;
  KDL::ChainJntToJacDotSolver drift_solver_;
  std::vector<bool> active_;
  std::vector<int> controlled_;
  std::vector<double> rotor_, viscous_;
  KDL::JntArray q_, qd_, coriolis_, gravity_;
  KDL::JntSpaceInertiaMatrix M_kdl_;
  KDL::Jacobian jacobian_;
  double M_[64] = {}, b_[8] = {}, jac_xy_[16] = {};
};

}  // namespace passivearm::testing
