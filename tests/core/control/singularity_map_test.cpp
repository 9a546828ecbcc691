// The singularity maps' zero curves against the closed form for the paper's arm.
#include "passivearm/control/singularity_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passivearm {
namespace {

// Paper's arm, no tip mass: det(M2 H1) = 0 where (M21 - M22) cos(φ+ψ) = M22 cos φ for y
// controlled (sin for x), with M21 - M22 = m2L² cos ψ / 2 and M22 = m2L² / 3. Expanding:
//   y: 3c (cos φ c - sin φ s) = 2 cos φ   ->  tan φ = (3c² - 2) / (3 c s)
//   x: 3c (sin φ c + cos φ s) = 2 sin φ   ->  tan φ = 3 c s / (2 - 3c²)
// with c = cos ψ, s = sin ψ.
double ClosedFormTan(double psi, bool y_controlled) {
  const double c = std::cos(psi), s = std::sin(psi);
  return y_controlled ? (3 * c * c - 2) / (3 * c * s) : 3 * c * s / (2 - 3 * c * c);
}

// The paper's arm's map over Cartesian coordinates at rest, on the given grids.
SingularityMap PaperArmMap(const Model& model, int joint_grid, int workspace_grid,
                           SingularityMapOptions* options) {
  options->joint_grid = joint_grid;
  options->workspace_grid = workspace_grid;
  return ComputeSingularityMap(model, OperationalCoordinates::Cartesian(model), Vector::Zero(2),
                               *options);
}

TEST(SingularityMap, ZeroCurvesMatchTheClosedForm) {
  const Model model = Model::FromDescription(PaperArm());
  SingularityMapOptions o;
  const SingularityMap map = PaperArmMap(model, 181, 41, &o);
  ASSERT_EQ(map.choices.size(), 2u);  // {x}, {y}
  int crossings = 0;
  for (const CoordinateChoiceMap& c : map.choices) {
    const bool y = c.name == "y";
    for (int j = 0; j < o.joint_grid; ++j) {
      const double psi = map.axis_b[j];
      if (std::abs(std::sin(psi)) < 0.2 || std::abs(std::cos(psi)) < 0.05) continue;
      for (int i = 0; i + 1 < o.joint_grid; ++i) {
        const double f0 = c.det_joint(i, j) * c.det_j_joint(i, j);
        const double f1 = c.det_joint(i + 1, j) * c.det_j_joint(i + 1, j);
        if (!(f0 * f1 < 0.0)) continue;
        const double phi = map.axis_a[i] + (map.axis_a[i + 1] - map.axis_a[i]) * f0 / (f0 - f1);
        // Same line φ mod π as the closed form.
        const double expected = std::atan(ClosedFormTan(psi, y));
        double d = std::remainder(phi - expected, M_PI);
        EXPECT_LT(std::abs(d), 2e-3) << c.name << " psi " << psi << " phi " << phi;
        // And the general two-link condition vanishes there.
        EXPECT_LT(std::abs(TwoLinkSingularityCondition(model, phi, psi, y)), 1e-4);
        ++crossings;
      }
    }
  }
  EXPECT_GT(crossings, 300);
}

TEST(SingularityMap, TheRecursiveMeasureVanishesOnTheSameCurves) {
  // The recursion's measure (controller.algorithm: recursive) is in [0, 1] everywhere, needs no
  // J (it is defined at ψ = 0, where det J = 0), and along φ at fixed ψ is smallest where the
  // closed form says the coupling is singular.
  const Model model = Model::FromDescription(PaperArm());
  SingularityMapOptions o;
  const SingularityMap map = PaperArmMap(model, 721, 21, &o);
  int checked = 0;
  for (const CoordinateChoiceMap& c : map.choices) {
    const bool y = c.name == "y";
    ASSERT_EQ(c.recursive_measure_joint.rows(), o.joint_grid);
    EXPECT_GE(c.recursive_measure_joint.minCoeff(), 0.0);
    EXPECT_LE(c.recursive_measure_joint.maxCoeff(), 1.0 + 1e-12);
    for (int j = 0; j < o.joint_grid; ++j) {
      const double psi = map.axis_b[j];
      if (std::abs(std::sin(psi)) < 0.2 || std::abs(std::cos(psi)) < 0.05) continue;
      // The grid point nearest a closed-form singular φ has a measure of the grid's spacing.
      const double phi0 = std::atan(ClosedFormTan(psi, y));
      for (const double phi : {phi0, phi0 + M_PI, phi0 - M_PI}) {
        if (phi < -M_PI || phi > M_PI) continue;
        const int i = static_cast<int>(std::lround((phi + M_PI) / (2 * M_PI) * (o.joint_grid - 1)));
        EXPECT_LT(c.recursive_measure_joint(i, j), 0.02) << c.name << " psi " << psi;
        // Away from it (a quarter turn) the coupling is regular.
        const int k = (i + (o.joint_grid - 1) / 4) % (o.joint_grid - 1);
        EXPECT_GT(c.recursive_measure_joint(k, j), c.recursive_measure_joint(i, j));
        ++checked;
      }
    }
    const int stretched = (o.joint_grid - 1) / 2;  // ψ = 0
    EXPECT_TRUE(c.recursive_measure_joint.col(stretched).allFinite());
    EXPECT_TRUE(std::isnan(c.measure_joint(0, stretched)));
  }
  EXPECT_GT(checked, 500);
}

TEST(SingularityMap, TheTwoSetsAlternate) {
  // Along φ at fixed ψ, zeros of the y map and of the x map interleave (paper, Fig. 8).
  const Model model = Model::FromDescription(PaperArm());
  const double psi = 1.2;
  std::vector<std::pair<double, char>> zeros;
  for (int i = 0; i < 20000; ++i) {
    const double a = -M_PI + 2 * M_PI * i / 20000, b = -M_PI + 2 * M_PI * (i + 1) / 20000;
    for (bool y : {true, false}) {
      if (TwoLinkSingularityCondition(model, a, psi, y) *
              TwoLinkSingularityCondition(model, b, psi, y) <
          0) {
        zeros.emplace_back(a, y ? 'y' : 'x');
      }
    }
  }
  ASSERT_GE(zeros.size(), 4u);
  for (size_t k = 1; k < zeros.size(); ++k) EXPECT_NE(zeros[k].second, zeros[k - 1].second);
}

}  // namespace
}  // namespace passivearm
