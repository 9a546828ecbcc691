// The recursive eq. 14 against the dense one: on random chains (n = 2..8, gravity, friction,
// rotor inertia, a tip mass) with every kind of coordinate set, at random non-singular states,
// the torques equal those of the n x n system [J_y; M_P] q̈ = [a − (J̇q̇)_y; −b_P],
// τ_A = (M q̈ + b)_A, solved here with Eigen's full-pivoting LU; with the brakes on,
// J_yA q̈_A = a − (J̇q̇)_y on the active columns.
#include "passivearm/model/recursive_operational.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "passivearm/model/dynamics.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

// A random square coordinate set: some of the tip's x, y, angle, completed by joint angles.
std::vector<Coordinate> RandomCoordinates(Random& rng, int n, int kind) {
  std::vector<Coordinate> c;
  if (kind == 0) {
    const OperationalCoordinates cart = OperationalCoordinates::Cartesian(
        Model::FromDescription(UniformChain(std::vector<bool>(n, true))));
    for (int k = 0; k < n; ++k) c.push_back(cart.coordinate(k));
    return c;
  }
  if (kind == 1) {
    for (int j = 0; j < n; ++j) c.push_back(Coordinate::Joint(j));
    return c;
  }
  // A mix: each tip coordinate with probability 1/2 (at most n), then random joints.
  for (const Coordinate& t : {Coordinate::TipX(), Coordinate::TipY(), Coordinate::TipAngle()})
    if (static_cast<int>(c.size()) < n && rng.Uniform() < 0.5) c.push_back(t);
  std::vector<int> joints(n);
  for (int j = 0; j < n; ++j) joints[j] = j;
  for (int j = n - 1; j > 0; --j)
    std::swap(joints[j], joints[static_cast<int>(rng.Uniform() * (j + 1))]);
  for (int k = 0; static_cast<int>(c.size()) < n; ++k) c.push_back(Coordinate::Joint(joints[k]));
  return c;
}

struct Case {
  Model model;
  OperationalCoordinates coordinates;
  IndexList controlled;
};

// Dense eq. 14: returns false where the stacked system is too ill-conditioned to compare at
// 1e-12 (a singularity nearby).
bool DenseTorques(const Case& c, const Vector& q, const Vector& qd, const Vector& a, bool braked,
                  Vector& tau) {
  const Model& model = c.model;
  const int n = model.dof(), r = model.num_active();
  Matrix M, J;
  Vector b, p, jdqd;
  LinkStates links;
  InertiaAndBias(model, q, qd, links, M, b);
  c.coordinates.Evaluate(links, q, &p, &J, &jdqd);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < r; ++k) {
    A.row(k) = J.row(c.controlled[k]);
    rhs[k] = a[k] - jdqd[c.controlled[k]];
  }
  for (int k = 0; k < n - r; ++k) {
    const int i = model.passive_joints()[k];
    if (braked) {
      A(r + k, i) = 1.0;  // q̈_P = 0
    } else {
      A.row(r + k) = M.row(i);
      rhs[r + k] = -b[i];
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& sv = svd.singularValues();
  if (!(sv[n - 1] > 1e-4 * sv[0])) return false;
  const Eigen::VectorXd qdd = A.fullPivLu().solve(rhs);
  tau = M * Vector(qdd) + b;
  return true;
}

// With `measure` the recursion takes G by reciprocity from the measure's passes; without, from
// unit torque passes: both against the dense law.
void CompareOnRandomCases(bool braked, bool measure) {
  Random rng(braked ? 2027 : 1991);
  int compared = 0;
  for (int n = 2; n <= 8; ++n) {
    for (int trial = 0; trial < 60; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, true));
      const int r = model.num_active();
      const OperationalCoordinates coords(model, RandomCoordinates(rng, n, trial % 3));
      // r controlled coordinates, chosen at random (with the brakes on, none a passive joint's
      // angle: it is held).
      std::vector<int> pick;
      for (int k = 0; k < n; ++k) {
        const Coordinate& co = coords.coordinate(k);
        if (braked && co.kind == Coordinate::Kind::kJointAngle && !model.is_active(co.joint))
          continue;
        pick.push_back(k);
      }
      if (static_cast<int>(pick.size()) < r) continue;
      for (int j = static_cast<int>(pick.size()) - 1; j > 0; --j)
        std::swap(pick[j], pick[static_cast<int>(rng.Uniform() * (j + 1))]);
      IndexList controlled(r);
      for (int k = 0; k < r; ++k) controlled[k] = pick[k];
      const Case c{model, coords, controlled};
      Vector q = RandomVector(rng, n, 2.5), qd = RandomVector(rng, n, 1.5);
      const Vector a = RandomVector(rng, r, 3.0);
      JointMask held = 0;
      if (braked) {
        for (int k = 0; k < model.num_passive(); ++k) {
          held |= JointMask{1} << model.passive_joints()[k];
          qd[model.passive_joints()[k]] = 0.0;
        }
      }
      Vector dense;
      if (!DenseTorques(c, q, qd, a, braked, dense)) continue;
      RecursiveOperationalData data(model, coords, controlled);
      data.measure = measure;
      ASSERT_EQ(SolveOperationalTorques(model, q, qd, a, held, &data), RecursiveStatus::kOk)
          << "n " << n << " trial " << trial;
      const double scale = std::max(1.0, dense.cwiseAbs().maxCoeff());
      for (int i = 0; i < n; ++i) {
        if (!model.is_active(i) && !braked) {
          EXPECT_EQ(data.tau[i], 0.0);
          EXPECT_NEAR(dense[i], 0.0, 1e-9 * scale);  // the dense solve's own check
          continue;
        }
        // Active joints: the law; braked passive joints: the brake's holding torque.
        EXPECT_NEAR(data.tau[i], dense[i], 1e-12 * scale)
            << "n " << n << " trial " << trial << " joint " << i;
      }
      // The coupling measure against its dense definition: with F the free joints (neither
      // prescribed nor held) and U ⊂ F the unknown-torque ones, each condition's full response
      // row is J_r,F M_FF⁻¹ (a controlled tip coordinate) or M_p,F M_FF⁻¹ (a controlled passive
      // angle p); G is those rows on U, and the measure |det G| / Π ‖row‖.
      if (!measure) {
        EXPECT_TRUE(std::isnan(data.coupling_measure));
      } else {
        Matrix M, J;
        Vector b, p, jdqd;
        LinkStates links;
        InertiaAndBias(model, q, qd, links, M, b);
        coords.Evaluate(links, q, &p, &J, &jdqd);
        // The preparation's y and ẏ (by angle addition and the link-frame velocities) against
        // the coordinates' own p and J q̇.
        const Vector pdot = J * qd;
        for (int k = 0; k < r; ++k) {
          EXPECT_NEAR(data.value[k], p[controlled[k]], 1e-12 * (1.0 + std::abs(p[controlled[k]])));
          EXPECT_NEAR(data.rate[k], pdot[controlled[k]], 1e-12 * (1.0 + pdot.norm()));
        }
        std::vector<int> F, U, rows;
        std::vector<bool> prescribed(n, false);
        for (int k = 0; k < r; ++k) {
          const Coordinate& co = coords.coordinate(controlled[k]);
          if (co.kind == Coordinate::Kind::kJointAngle) prescribed[co.joint] = true;
        }
        for (int i = 0; i < n; ++i) {
          if (held & (JointMask{1} << i)) prescribed[i] = true;
          if (prescribed[i]) continue;
          F.push_back(i);
          if (model.is_active(i)) U.push_back(i);
        }
        Eigen::MatrixXd Mff(F.size(), F.size());
        for (size_t a1 = 0; a1 < F.size(); ++a1)
          for (size_t a2 = 0; a2 < F.size(); ++a2) Mff(a1, a2) = M(F[a1], F[a2]);
        const Eigen::MatrixXd inverse = Mff.inverse();
        std::vector<Eigen::RowVectorXd> full;
        for (int k = 0; k < r; ++k) {
          const Coordinate& co = coords.coordinate(controlled[k]);
          Eigen::RowVectorXd row(F.size());
          if (co.kind != Coordinate::Kind::kJointAngle) {
            for (size_t a1 = 0; a1 < F.size(); ++a1) row[a1] = J(controlled[k], F[a1]);
          } else if (!model.is_active(co.joint)) {
            for (size_t a1 = 0; a1 < F.size(); ++a1) row[a1] = M(co.joint, F[a1]);
          } else {
            continue;
          }
          full.push_back(row * inverse);
        }
        ASSERT_EQ(full.size(), U.size());
        Eigen::MatrixXd G(U.size(), U.size());
        double lengths = 1.0;
        for (size_t k = 0; k < full.size(); ++k) {
          lengths *= full[k].norm();
          for (size_t j = 0; j < U.size(); ++j) {
            const size_t col = std::find(F.begin(), F.end(), U[j]) - F.begin();
            G(k, j) = full[k][col];
          }
        }
        const double expected = U.empty() ? 1.0 : std::abs(G.determinant()) / lengths;
        EXPECT_NEAR(data.coupling_measure, expected, 1e-9 * std::max(1.0, expected))
            << "n " << n << " trial " << trial;
        EXPECT_GE(data.coupling_measure, 0.0);
        EXPECT_LE(data.coupling_measure, 1.0 + 1e-12);
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 250);  // most random states are regular
}

TEST(RecursiveOperational, EqualsTheDenseLawOnRandomChainsAndCoordinateSets) {
  CompareOnRandomCases(false, true);
}

TEST(RecursiveOperational, EqualsTheDenseBrakedLawWithThePassiveJointsHeld) {
  CompareOnRandomCases(true, true);
}

TEST(RecursiveOperational, WithoutTheMeasureEqualsTheDenseLaw) {
  CompareOnRandomCases(false, false);
}

TEST(RecursiveOperational, WithoutTheMeasureEqualsTheDenseBrakedLaw) {
  CompareOnRandomCases(true, false);
}

TEST(RecursiveOperational, TheTwoJointClosedFormEqualsTheRecursion) {
  // Every choice of controlled coordinates from x, y, the tip angle, q1 and q2 that the law
  // takes, on active/passive, passive/active and fully actuated chains, brakes on and off,
  // measure on and off, with and without gravity: the closed form against the recursion
  // (closed_form = false), output by output.
  Random rng(2);
  const std::vector<Coordinate> all = {Coordinate::TipX(), Coordinate::TipY(),
                                       Coordinate::TipAngle(), Coordinate::Joint(0),
                                       Coordinate::Joint(1)};
  int compared = 0;
  for (int trial = 0; trial < 120; ++trial) {
    ChainDescription desc = RandomChain(rng, 2, trial % 2 == 0);
    const int pattern = trial % 3;  // 0: active, passive; 1: passive, active; 2: both active
    desc.joints[0].active = pattern != 1;
    desc.joints[1].active = pattern != 0;
    const Model model = Model::FromDescription(desc);
    const int r = model.num_active();
    // A complete coordinate set that contains the controlled ones: the controlled first.
    std::vector<int> chosen;
    while (static_cast<int>(chosen.size()) < r) {
      const int k = static_cast<int>(rng.Uniform() * all.size());
      if (std::find(chosen.begin(), chosen.end(), k) == chosen.end()) chosen.push_back(k);
    }
    std::vector<Coordinate> set;
    for (int k : chosen) set.push_back(all[k]);
    for (int k = 0; static_cast<int>(set.size()) < 2; ++k) {
      if (std::find(chosen.begin(), chosen.end(), k) == chosen.end()) set.push_back(all[k]);
    }
    const OperationalCoordinates coords(model, set);
    IndexList controlled(r);
    for (int k = 0; k < r; ++k) controlled[k] = k;
    const bool braked = pattern != 2 && trial % 4 >= 2;
    Vector q = RandomVector(rng, 2, 2.5), qd = RandomVector(rng, 2, 1.5);
    const Vector a = RandomVector(rng, r, 3.0);
    JointMask held = 0;
    if (braked) {
      const int p = model.passive_joints()[0];
      held = JointMask{1} << p;
      qd[p] = 0.0;
    }
    for (const bool measure : {true, false}) {
      RecursiveOperationalData closed(model, coords, controlled), general = closed;
      general.closed_form = false;
      closed.measure = general.measure = measure;
      const RecursiveStatus sc = SolveOperationalTorques(model, q, qd, a, held, &closed);
      const RecursiveStatus sg = SolveOperationalTorques(model, q, qd, a, held, &general);
      ASSERT_EQ(sc, sg) << "trial " << trial;
      if (sg != RecursiveStatus::kOk) continue;
      const double scale = 1.0 + general.tau.cwiseAbs().maxCoeff();
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(closed.tau[i], general.tau[i], 1e-12 * scale) << "trial " << trial;
        EXPECT_NEAR(closed.qdd[i], general.qdd[i], 1e-12 * (1.0 + general.qdd.norm()))
            << "trial " << trial;
      }
      for (int k = 0; k < r; ++k) {
        EXPECT_NEAR(closed.value[k], general.value[k], 1e-12 * (1.0 + std::abs(general.value[k])));
        EXPECT_NEAR(closed.rate[k], general.rate[k], 1e-12 * (1.0 + general.rate.norm()));
      }
      EXPECT_NEAR(closed.gain_determinant, general.gain_determinant,
                  1e-12 * (1.0 + std::abs(general.gain_determinant)))
          << "trial " << trial;
      if (measure) {
        EXPECT_NEAR(closed.coupling_measure, general.coupling_measure, 1e-12) << "trial " << trial;
      } else {
        EXPECT_TRUE(std::isnan(closed.coupling_measure));
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(RecursiveOperational, ReportsTheDynamicSingularityOfThePapersArm) {
  // The paper's arm controlling y: M2 H1 = 0 where the passive link's inertial coupling to
  // joint 1 cannot move y (docs/equations.md, eq. 17); the recursion's G is zero there too.
  const Model model = Model::FromDescription(PaperArm());
  const OperationalCoordinates coords = OperationalCoordinates::Cartesian(model);
  IndexList controlled(1);
  controlled[0] = 1;  // y
  RecursiveOperationalData data(model, coords, controlled);
  Vector q(2), qd = Vector::Zero(2), a(1);
  a << 0.1;
  // Scan q1 at fixed ψ for the sign change of G (the 1 x 1 gain).
  q << 0.0, 1.2;
  ASSERT_EQ(SolveOperationalTorques(model, q, qd, a, 0, &data), RecursiveStatus::kOk);
  const double g0 = data.gain(0, 0);
  bool crossed = false;
  for (int k = 1; k <= 360 && !crossed; ++k) {
    q[0] = k * M_PI / 180.0;
    if (SolveOperationalTorques(model, q, qd, a, 0, &data) != RecursiveStatus::kOk) break;
    crossed = data.gain(0, 0) * g0 < 0.0;
  }
  EXPECT_TRUE(crossed);
  // Towards that crossing the measure falls to zero: it is the share |G| / ‖∂ÿ/∂τ‖ of the
  // fully actuated arm's authority over y that joint 1 has.
  {
    double smallest = 1.0;
    for (int k = 0; k <= 3600; ++k) {
      q[0] = k * M_PI / 1800.0;
      if (SolveOperationalTorques(model, q, qd, a, 0, &data) == RecursiveStatus::kOk)
        smallest = std::min(smallest, data.coupling_measure);
    }
    EXPECT_LT(smallest, 2e-3);
  }
  // Structurally singular: an alternating chain of 6 whose last (passive) link's angle is
  // controlled beside x and y — that link's zero joint torque leaves no way to turn it with
  // the tip held: the stacked system's smallest singular value is ~1e-17 of its largest.
  const Model six = Model::FromDescription(UniformChain({true, false, true, false, true, false}));
  IndexList xyt(3);
  xyt << 0, 1, 2;
  RecursiveOperationalData sd(six, OperationalCoordinates::Cartesian(six), xyt);
  Vector q6(6), a3(3);
  q6 << 0.3, -1.1, 0.7, 1.9, -0.4, 0.8;
  a3 << 0.1, 0.1, 0.1;
  EXPECT_EQ(SolveOperationalTorques(six, q6, Vector::Zero(6), a3, 0, &sd),
            RecursiveStatus::kSingular);
  // A braked joint's angle cannot be controlled.
  IndexList angle(1);
  const OperationalCoordinates joints = OperationalCoordinates::JointAngles(model);
  angle[0] = 1;
  RecursiveOperationalData braked(model, joints, angle);
  EXPECT_EQ(SolveOperationalTorques(model, q, qd, a, 0b10, &braked),
            RecursiveStatus::kOverconstrained);
}

}  // namespace
}  // namespace passivearm
