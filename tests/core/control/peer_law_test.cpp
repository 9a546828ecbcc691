// Eq. 14 end to end against a law built from a peer library's terms: the torques the
// OperationalController commands (dense and recursive) against the stacked system
// [J_y; E_ψ; M_P] q̈ = [a − (J̇q̇)_y; a_ψ; −b_P], τ_A = (M q̈ + b)_A, assembled from Orocos KDL's
// inertia, Coriolis, gravity, Jacobian and J̇q̇ (tests/support/kdl_law.hpp), at the command a
// the law's own PID produced. The peer solves another form of the same equations (no J⁻¹, no
// M₂H₁), so a wrong sign, a missing bias term or a mixed-up coordinate shows as a torque
// difference. Random chains of n = 2..6 with gravity, rotors, viscous friction and a payload,
// controlling x, y and active joints' angles, then also the tip's angle θ. Built only where
// liborocos-kdl-dev is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "peer_chain.hpp"
#include "random_chain.hpp"

#ifdef PASSIVEARM_WITH_KDL
#include "kdl_law.hpp"
#endif

namespace passivearm {
namespace {

#ifdef PASSIVEARM_WITH_KDL

using testing::KdlLaw;
using testing::PeerChain;
using testing::RandomVector;

// The coordinates x, y and the angles of joints 3..n (a square set whose J is invertible where
// the first two links are not stretched out), and the r controlled ones: x and y first, then
// the active joints' angles from joint 3 on; empty when there are too few of those.
struct ControlledSet {
  std::vector<Coordinate> coordinates;
  std::vector<std::string> names;
  std::vector<int> peer;  // -1 x, -2 y, j joint j (tests/support/peer_law.hpp)
};

ControlledSet ChooseControlled(const Model& model) {
  ControlledSet s;
  const int n = model.dof(), r = model.num_active();
  s.coordinates = {Coordinate::TipX(), Coordinate::TipY()};
  for (int j = 2; j < n; ++j) s.coordinates.push_back(Coordinate::Joint(j));
  for (int k = 0; k < std::min(r, 2); ++k) {
    s.names.push_back(k == 0 ? "x" : "y");
    s.peer.push_back(k == 0 ? -1 : -2);
  }
  for (int j = 2; j < n && static_cast<int>(s.names.size()) < r; ++j) {
    if (!model.is_active(j)) continue;
    s.names.push_back(Coordinate::Joint(j).Name());
    s.peer.push_back(j);
  }
  if (static_cast<int>(s.names.size()) < r) s.names.clear();
  return s;
}

// The Cartesian set of n >= 3 joints (x, y, θ, then q1, q2, ...) and r controlled: θ first, then
// x and y, then the active joints' angles in the set; empty when there are too few.
ControlledSet ChooseControlledWithAngle(const Model& model) {
  ControlledSet s;
  const int n = model.dof(), r = model.num_active();
  if (n < 3) return s;
  s.coordinates = {Coordinate::TipX(), Coordinate::TipY(), Coordinate::TipAngle()};
  for (int j = 0; static_cast<int>(s.coordinates.size()) < n; ++j)
    s.coordinates.push_back(Coordinate::Joint(j));
  const std::pair<const char*, int> tip[] = {{"theta", -3}, {"x", -1}, {"y", -2}};
  for (const auto& [name, peer] : tip) {
    if (static_cast<int>(s.names.size()) == r) break;
    s.names.push_back(name);
    s.peer.push_back(peer);
  }
  for (int j = 0; j + 3 < n && static_cast<int>(s.names.size()) < r; ++j) {
    if (!model.is_active(j)) continue;
    s.names.push_back(Coordinate::Joint(j).Name());
    s.peer.push_back(j);
  }
  if (static_cast<int>(s.names.size()) < r) s.names.clear();
  return s;
}

// Allowed: 1e-11 of the largest torque, which a sign or a term gone wrong exceeds by orders.
constexpr double kRelative = 1e-11;

// The law's torques, dense and recursive, against KdlLaw's on random chains of n = 2..6 with
// the controlled set `choose` gives; returns the number of comparisons (a refused step, near a
// singularity, is not one).
template <typename Choose>
int CompareWithKdl(Random& rng, Choose&& choose) {
  int compared = 0;
  for (int n = 2; n <= 6; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      const ChainDescription d = PeerChain(rng, n, trial % 2 == 0);
      const Model model = Model::FromDescription(d);
      const ControlledSet set = choose(model);
      if (set.names.empty()) continue;
      const OperationalCoordinates coordinates(model, set.coordinates);
      const int r = model.num_active();
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 1.5);
      const Vector y = RandomVector(rng, r, 0.3), yd = RandomVector(rng, r, 0.5),
                   ydd = RandomVector(rng, r, 2.0);
      KdlLaw peer(d, set.peer);
      peer.SetState(q.data(), qd.data());
      for (OperationalAlgorithm algorithm :
           {OperationalAlgorithm::kDense, OperationalAlgorithm::kRecursive}) {
        OperationalController::Options o;
        o.controlled = set.names;
        o.algorithm = algorithm;
        o.max_joint_acceleration = std::numeric_limits<double>::infinity();
        OperationalController law(model, coordinates, o, nullptr);
        const ControlOutput& out = law.Compute(q, qd, y, yd, ydd, 0.002);
        if (out.status != ControlStatus::kOk) continue;  // near a singularity: refused
        double tau[kMaxJoints];
        peer.Law(out.command.data(), tau);
        double largest = 0.0, difference = 0.0;
        for (int k = 0; k < r; ++k) {
          const double ours = out.tau[model.active_joints()[k]];
          largest = std::max(largest, std::abs(ours));
          difference = std::max(difference, std::abs(ours - tau[k]));
        }
        EXPECT_LE(difference, kRelative * std::max(1.0, largest))
            << "n = " << n << ", trial " << trial << ", "
            << (algorithm == OperationalAlgorithm::kDense ? "dense" : "recursive");
        ++compared;
      }
    }
  }
  return compared;
}

// Measured over these 197 comparisons: at most 4.3e-14 of the largest torque (dense), 4.6e-14
// (recursive).
TEST(PeerKdl, OperationalLawTorquesEqualTheStackedSystemOfKdlTerms) {
  Random rng(1407);
  EXPECT_GT(CompareWithKdl(rng, ChooseControlled), 150);
}

// The same with the tip's angle θ controlled (first, then x and y): its row of ones in the
// peer's system, the recursion's angle coordinate and the dense law's θ row of J. Measured over
// these 157 comparisons: at most 3.0e-14 (dense), 5.6e-15 (recursive); the peer's θ row without
// joint 1 fails all of them.
TEST(PeerKdl, OperationalLawTorquesWithTheTipAngleControlled) {
  Random rng(2203);
  EXPECT_GT(CompareWithKdl(rng, ChooseControlledWithAngle), 60);
}

#else
TEST(PeerKdl, OperationalLawTorquesEqualTheStackedSystemOfKdlTerms) {
  GTEST_SKIP() << "Orocos KDL (liborocos-kdl-dev) not found at configure time";
}
TEST(PeerKdl, OperationalLawTorquesWithTheTipAngleControlled) {
  GTEST_SKIP() << "Orocos KDL (liborocos-kdl-dev) not found at configure time";
}
#endif  // PASSIVEARM_WITH_KDL

}  // namespace
}  // namespace passivearm
