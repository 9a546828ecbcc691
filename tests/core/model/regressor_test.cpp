// The regressor against Newton-Euler on random chains, the two parametrisations through their
// map, and the base-parameter reduction against the combinations derived in docs/equations.md.
#include "passivearm/model/regressor.hpp"

#include <gtest/gtest.h>

#include <map>

#include "passivearm/model/base_parameters.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/parameters.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

TEST(Regressor, TimesThetaEqualsInverseDynamicsOnEveryRow) {
  Random rng(21);
  for (int n = 2; n <= 6; ++n) {
    for (int trial = 0; trial < 8; ++trial) {
      const Model model = Model::FromDescription(RandomChain(rng, n, trial % 2 == 1));
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0),
                   qdd = RandomVector(rng, n, 6.0);
      RegressorMatrix Y;
      Regressor(model, q, qd, qdd, Y);
      Vector tau;
      InverseDynamics(model, q, qd, qdd, tau);
      const Vector pred = Y * model.theta();
      EXPECT_LT((pred - tau).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + tau.cwiseAbs().maxCoeff()))
          << "n " << n;
    }
  }
}

TEST(Parameters, RodSetMapsToTheStandardSet) {
  Random rng(22);
  for (int n = 2; n <= 6; ++n) {
    ChainDescription d = RandomChain(rng, n, true);
    for (auto& l : d.links) {  // make every link a uniform rod
      l.com_along.reset();
      l.com_across = 0.0;
      l.inertia_com.reset();
    }
    const Model model = Model::FromDescription(d);
    const Parametrization rod = RodStructuredSet(model);
    const Eigen::VectorXd pi = RodParametersOf(d);
    EXPECT_LT((rod.ToStandard(pi) - Eigen::VectorXd(model.theta())).cwiseAbs().maxCoeff(), 1e-14);
    // Regressor in the rod set: Y T π = τ.
    const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0),
                 qdd = RandomVector(rng, n, 6.0);
    RegressorMatrix Y;
    Regressor(model, q, qd, qdd, Y);
    Vector tau;
    InverseDynamics(model, q, qd, qdd, tau);
    const Eigen::VectorXd pred = Eigen::MatrixXd(Y) * rod.to_standard * pi;
    EXPECT_LT((pred - Eigen::VectorXd(tau)).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(Parameters, RodSetRejectsNonRodLinks) {
  ChainDescription d = PaperArm();
  d.links[0].com_across = 0.01;
  EXPECT_THROW(RodParametersOf(d), InvalidInput);
}

TEST(Parameters, ThetaOfARodChainGivesBackItsRodParameters) {
  // The description's own π (an independent path: per-field copies) from θ alone.
  Random rng(23);
  for (int n = 2; n <= 5; ++n) {
    ChainDescription d = RandomChain(rng, n, true);
    for (auto& l : d.links) {
      l.com_along.reset();
      l.com_across = 0.0;
      l.inertia_com.reset();
    }
    d.tip_mass = 0.4;
    const Model model = Model::FromDescription(d);
    const Eigen::VectorXd pi = ParametersOfTheta(RodStructuredSet(model), model.theta());
    EXPECT_LT((pi - RodParametersOf(d)).cwiseAbs().maxCoeff(), 1e-12) << "n = " << n;
  }
  ChainDescription off = PaperArm();
  off.links[1].inertia_com = 0.02;  // not a uniform rod: no π reaches its θ
  const Model model = Model::FromDescription(off);
  EXPECT_THROW(ParametersOfTheta(RodStructuredSet(model), model.theta()), InvalidInput);
}

TEST(Parameters, SelectFixesTheOthersInTheOffset) {
  const ChainDescription d = PaperArm(0.5);
  const Model model = Model::FromDescription(d);
  const Parametrization rod = RodStructuredSet(model);
  const Eigen::VectorXd pi = RodParametersOf(d);
  const Parametrization sub = SelectParameters(rod, pi, {"m2", "D1"});
  ASSERT_EQ(sub.size(), 2);
  Eigen::VectorXd free(2);
  free << pi[rod.IndexOf("m2")], pi[rod.IndexOf("D1")];
  EXPECT_LT((sub.ToStandard(free) - Eigen::VectorXd(model.theta())).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THROW(SelectParameters(rod, pi, {"m9"}), InvalidInput);
  EXPECT_THROW(SelectParameters(rod, pi, {"m2", "m2"}), InvalidInput);
}

// Combination as name -> coefficient, normalised so that `lead` has coefficient 1.
std::map<std::string, double> Normalised(const BaseCombination& c, const std::string& lead) {
  std::map<std::string, double> out;
  double scale = 0.0;
  for (const auto& [name, coef] : c.terms) {
    if (name == lead) scale = coef;
  }
  for (const auto& [name, coef] : c.terms) out[name] = coef / scale;
  return out;
}

const BaseCombination* Containing(const BaseParameterReport& rep, const std::string& name) {
  for (const auto& c : rep.base) {
    for (const auto& t : c.terms) {
      if (t.first == name) return &c;
    }
  }
  return nullptr;
}

TEST(BaseParameters, RodSetJoinsM1AndJMOnly) {
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization sub = SelectParameters(RodStructuredSet(model), RodParametersOf(PaperArm()),
                                               {"m1", "m2", "D1", "JM1", "mt"});
  const BaseParameterReport rep = ComputeBaseParameters(model, sub);
  EXPECT_EQ(rep.rank, 4);
  const BaseCombination* c = Containing(rep, "m1");
  ASSERT_NE(c, nullptr);
  const auto norm = Normalised(*c, "JM1");
  ASSERT_EQ(norm.size(), 2u) << c->ToString();
  EXPECT_NEAR(norm.at("m1"), 0.3 * 0.3 / 3.0, 1e-12);  // J_M + m1 L^2 / 3
  // m2 and the tip mass are separable; D1 stands alone.
  for (const char* alone : {"m2", "mt", "D1"}) {
    const BaseCombination* a = Containing(rep, alone);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->terms.size(), 1u) << a->ToString();
  }
  EXPECT_NE(rep.ToString().find("JM1 + 0.03 m1"), std::string::npos) << rep.ToString();
}

// The null space is exact to rounding, not to printed digits: the regressor at states the
// reduction never saw, times each null direction, vanishes relative to the regressor's size.
TEST(BaseParameters, NullSpaceIsExactOnGeneralChains) {
  Random rng(23);
  for (int n = 2; n <= 5; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true));
    const BaseParameterReport rep = ComputeBaseParameters(model, StandardSet(n));
    ASSERT_GT(rep.null_space.cols(), 0);
    for (int trial = 0; trial < 5; ++trial) {
      const Vector q = RandomVector(rng, n, M_PI), qd = RandomVector(rng, n, 2.0),
                   qdd = RandomVector(rng, n, 6.0);
      RegressorMatrix Y;
      Regressor(model, q, qd, qdd, Y);
      const Eigen::MatrixXd W = Eigen::MatrixXd(Y) * StandardSet(n).to_standard;
      const Eigen::MatrixXd lost = W * rep.null_space;
      EXPECT_LT(lost.cwiseAbs().maxCoeff(), 1e-13 * W.cwiseAbs().maxCoeff()) << "n " << n;
    }
  }
}

TEST(BaseParameters, StandardSetOfThePaperArm) {
  const Model model = Model::FromDescription(PaperArm());
  const BaseParameterReport rep = ComputeBaseParameters(model, StandardSet(2));
  const double L2 = 0.09;
  // m1, mx1, my1 have no effect on a horizontal arm.
  for (const char* none : {"m1", "mx1", "my1"}) {
    EXPECT_NE(std::find(rep.no_effect.begin(), rep.no_effect.end(), none), rep.no_effect.end())
        << none;
  }
  // J_M + I1o + m2 L^2 (the tip mass is folded into m2 in the standard set).
  const BaseCombination* c1 = Containing(rep, "JM1");
  ASSERT_NE(c1, nullptr);
  auto n1 = Normalised(*c1, "JM1");
  EXPECT_EQ(n1.size(), 3u) << c1->ToString();
  EXPECT_NEAR(n1["I1"], 1.0, 1e-9);
  EXPECT_NEAR(n1["m2"], L2, 1e-9);
  // I2o, m2 c2 and D1 alone, as in docs/equations.md; the standard set also carries the first
  // moment across link 2, a rotor at joint 2 (which enters M22 only, unlike I2) and the
  // friction of both joints, each identifiable on its own.
  for (const char* alone : {"I2", "mx2", "D1", "my2", "JM2", "D2", "C1", "C2"}) {
    const BaseCombination* a = Containing(rep, alone);
    ASSERT_NE(a, nullptr) << alone;
    EXPECT_EQ(a->terms.size(), 1u) << a->ToString();
  }
  EXPECT_EQ(rep.rank, 9);
  EXPECT_EQ(rep.null_space.cols(), 14 - 9);
  // Every null-space direction leaves the stacked regressor unchanged.
  RegressorMatrix Y;
  Vector q(2), qd(2), qdd(2);
  q << 0.3, 1.2;
  qd << -0.7, 0.4;
  qdd << 2.0, -1.0;
  Regressor(model, q, qd, qdd, Y);
  EXPECT_LT((Eigen::MatrixXd(Y) * rep.null_space).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace passivearm
