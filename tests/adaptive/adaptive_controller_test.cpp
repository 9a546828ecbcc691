// AdaptiveController on its own: a fixed-model run through the same path, an open-loop law
// (no model) whose estimate is still learnt from the true arm, and the hand-over to its law.
// The arm is integrated here (RK4 on core's forward dynamics), so nothing above adaptive is
// needed.
#include "passivearm/adaptive/adaptive_controller.hpp"

#include <gtest/gtest.h>

#include "passivearm/adaptive/recursive_least_squares.hpp"
#include "passivearm/control/excitation.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/dynamics.hpp"

namespace passivearm::adaptive {
namespace {

const std::vector<std::string> kAdapted = {"m2", "JM1", "D1"};

struct PaperSet {
  Model truth = Model::FromDescription(PaperArm());
  Parametrization rod = RodStructuredSet(truth);
  Eigen::VectorXd values = RodParametersOf(PaperArm());
  Parametrization set = SelectParameters(rod, values, kAdapted);
  Eigen::VectorXd True() const {
    Eigen::VectorXd v(set.size());
    for (int k = 0; k < set.size(); ++k) v[k] = values[rod.IndexOf(set.names[k])];
    return v;
  }
  std::unique_ptr<AdaptiveController> Wrap(std::unique_ptr<Controller> law,
                                           const Eigen::VectorXd& start, bool adapt) const {
    auto est = std::make_unique<RecursiveLeastSquares>(
        start, DefaultBounds(set, start, rod.names, values), RecursiveLeastSquares::Options{});
    AdaptiveController::Options o;
    o.adapt = adapt;
    return std::make_unique<AdaptiveController>(truth, set, start, std::move(law), std::move(est),
                                                FilteredRegression::Options{}, o);
  }
};

// One 2 ms sample of the true arm under a held torque: four RK4 steps.
void Advance(const Model& model, const Vector& tau, Vector& q, Vector& qd) {
  const double h = 0.0005;
  for (int s = 0; s < 4; ++s) {
    Vector a1, a2, a3, a4;
    ForwardDynamics(model, q, qd, tau, 0, a1);
    ForwardDynamics(model, q + 0.5 * h * qd, qd + 0.5 * h * a1, tau, 0, a2);
    ForwardDynamics(model, q + 0.5 * h * (qd + 0.5 * h * a1), qd + 0.5 * h * a2, tau, 0, a3);
    ForwardDynamics(model, q + h * (qd + 0.5 * h * a2), qd + h * a3, tau, 0, a4);
    q += h * (qd + h / 6 * (a1 + a2 + a3));
    qd += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
}

TEST(AdaptiveController, SwitchedOffItIsTheWrappedLawBitForBit) {
  const PaperSet s;
  auto reference = std::make_shared<Reference>(std::vector<std::shared_ptr<const ScalarProfile>>{
      std::make_shared<SinusoidProfile>(0.0, 0.05, 0.5, 0.0)});
  const OperationalCoordinates coords = OperationalCoordinates::Cartesian(s.truth);
  OperationalController bare(s.truth, coords, OperationalController::Options{}, reference);
  auto wrapped = s.Wrap(std::make_unique<OperationalController>(
                            s.truth, coords, OperationalController::Options{}, reference),
                        s.True(), /*adapt=*/false);
  Vector q(2), qd = Vector::Zero(2);
  q << -0.5, 1.4;
  for (int k = 0; k < 500; ++k) {
    const double t = 0.002 * k;
    const Vector tau = bare.Step(t, q, qd, 0).tau;
    const ControlOutput& out = wrapped->Step(t, q, qd, 0);
    ASSERT_TRUE(out.tau.cwiseEqual(tau).all()) << k;
    Advance(s.truth, tau, q, qd);
  }
}

TEST(AdaptiveController, AnOpenLoopLawRunsUnchangedWhileTheEstimateIsLearnt) {
  const PaperSet s;
  Eigen::VectorXd start = s.True();
  start *= 1.3;  // every adapted entry 30% off
  ExcitationController::Options eo;
  eo.amplitude = {0.6};
  ExcitationController bare(s.truth, eo);
  auto adaptive = s.Wrap(std::make_unique<ExcitationController>(s.truth, eo), start, true);
  Vector q = Vector::Zero(2), qd = Vector::Zero(2);
  q[1] = 1.0;
  for (int k = 0; k < 5000; ++k) {  // 10 s
    const double t = 0.002 * k;
    const ControlOutput& out = adaptive->Step(t, q, qd, 0);
    ASSERT_TRUE(out.tau.cwiseEqual(bare.Step(t, q, qd, 0).tau).all()) << k;
    Advance(s.truth, out.tau, q, qd);
  }
  const Eigen::VectorXd error =
      (adaptive->estimate().head(3) - s.True()).cwiseQuotient(s.True()).cwiseAbs();
  EXPECT_LT(error.maxCoeff(), 0.02) << error.transpose();
  EXPECT_TRUE(adaptive->theta().allFinite());
}

TEST(AdaptiveController, TakeOverHandsTheIntegralToItsLaw) {
  const PaperSet s;
  const OperationalCoordinates coords = OperationalCoordinates::Cartesian(s.truth);
  auto law = std::make_unique<OperationalController>(s.truth, coords,
                                                     OperationalController::Options{}, nullptr);
  const OperationalController* inner = law.get();
  auto adaptive = s.Wrap(std::move(law), s.True(), true);
  ControlOutput previous;
  previous.Resize(2, 1);
  previous.integral[0] = 0.003;
  adaptive->TakeOver(previous);
  EXPECT_EQ(inner->pid().integral()[0], 0.003);
  adaptive->Reset();
  EXPECT_EQ(inner->pid().integral()[0], 0.0);
}

}  // namespace
}  // namespace passivearm::adaptive
