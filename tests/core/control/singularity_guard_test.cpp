// The singularity guard: switch away near the y-singular curve and back once y is controllable.
#include "passivearm/control/singularity_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

std::shared_ptr<const Reference> YReference() {
  return std::make_shared<Reference>(std::vector<std::shared_ptr<const ScalarProfile>>{
      std::make_shared<StepProfile>(0.1, 0.1, 0.0)});
}

// On the y-controlled singular curve of the paper's arm (tests/core/singularity_map_test.cpp).
Vector SingularState(double psi) {
  Vector q(2);
  q << std::atan((3 * std::cos(psi) * std::cos(psi) - 2) / (3 * std::cos(psi) * std::sin(psi))),
      psi;
  return q;
}

TEST(SingularityGuard, SwitchesToXAndBackToY) {
  const Model model = Model::FromDescription(PaperArm());
  const auto coords = OperationalCoordinates::Cartesian(model);
  OperationalController::Options law;
  law.controlled = {"y"};
  SingularityGuard::Options o;
  o.policy = SingularityGuard::Policy::kSwitch;
  o.replan_time = 0.1;
  SingularityGuard guard(model, coords, law, YReference(), o);
  const Vector qd = Vector::Zero(2);
  Vector good(2);
  good << -0.84, 1.68;  // the Fig. 5 start, far from both singular sets
  EXPECT_EQ(guard.Step(0.0, good, qd, 0).coordinate[0], 1);  // y
  // Near the y-singular curve: the guard hands over to x, bumplessly, and never emits NaN.
  const Vector bad = SingularState(1.2);
  const ControlOutput& at = guard.Step(0.002, bad, qd, 0);
  EXPECT_EQ(at.status, ControlStatus::kOk);
  EXPECT_EQ(at.coordinate[0], 0);  // x
  Vector p;
  coords.Evaluate(bad, qd, &p, nullptr, nullptr);
  EXPECT_NEAR(at.reference[0], p[0], 1e-12);
  EXPECT_TRUE(at.tau.allFinite());
  EXPECT_EQ(guard.switches(), 1);
  // Still near: stays on x. Back in a good state after replan_time: returns to y, on a path that
  // starts where y is and rejoins the original reference.
  EXPECT_EQ(guard.Step(0.004, bad, qd, 0).coordinate[0], 0);
  const ControlOutput& back = guard.Step(0.2, good, qd, 0);
  EXPECT_EQ(back.coordinate[0], 1);
  EXPECT_EQ(guard.switches(), 2);
  coords.Evaluate(good, qd, &p, nullptr, nullptr);
  EXPECT_NEAR(back.reference[0], p[1], 1e-12);
  const ControlOutput& later = guard.Step(0.5, good, qd, 0);
  EXPECT_NEAR(later.reference[0], 0.1, 1e-12);  // the original reference again
}

TEST(SingularityGuard, BrakePolicyRequestsTheBrakesAndHolds) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController::Options law;
  law.controlled = {"y"};
  SingularityGuard::Options o;
  o.policy = SingularityGuard::Policy::kBrake;
  SingularityGuard guard(model, OperationalCoordinates::Cartesian(model), law, YReference(), o);
  const Vector q = SingularState(1.0);
  Vector qd(2);
  qd << 0.2, 0.0;
  const ControlOutput& out = guard.Step(0.0, q, qd, 0);
  EXPECT_TRUE(out.request_brakes);
  EXPECT_TRUE(guard.holding());
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_EQ(out.tau[1], 0.0);
}

// The policy also acts where the measure is fine but the primary law refuses: here it diverges
// (a joint acceleration above its bound); under "stop" the refusal is the run's status.
TEST(SingularityGuard, PolicyActsWhenThePrimaryLawDiverges) {
  const Model model = Model::FromDescription(PaperArm());
  const auto coords = OperationalCoordinates::Cartesian(model);
  OperationalController::Options law;
  law.controlled = {"y"};
  law.max_joint_acceleration = 1.0;  // rad/s²: the 0.1 m step asks for far more
  Vector good(2);
  good << -0.84, 1.68;  // the Fig. 5 start, far from both singular sets
  const Vector qd = Vector::Zero(2);
  SingularityGuard::Options o;
  o.policy = SingularityGuard::Policy::kBrake;
  SingularityGuard brake(model, coords, law, YReference(), o);
  const ControlOutput& held = brake.Step(0.0, good, qd, 0);
  EXPECT_EQ(held.status, ControlStatus::kOk);
  EXPECT_TRUE(held.request_brakes);
  EXPECT_TRUE(brake.holding());
  o.policy = SingularityGuard::Policy::kStop;
  SingularityGuard stop(model, coords, law, YReference(), o);
  const ControlOutput& refused = stop.Step(0.0, good, qd, 0);
  EXPECT_EQ(refused.status, ControlStatus::kDynamicSingularity);
  EXPECT_FALSE(refused.request_brakes);
  EXPECT_EQ(refused.tau.cwiseAbs().maxCoeff(), 0.0);
}

TEST(SingularityGuard, OptionsNameTheBadField) {
  SingularityGuard::Options o;
  o.return_threshold = 0.01;  // below act_threshold
  try {
    o.Validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "return_threshold");
  }
}

TEST(SingularityGuard, TheRecursiveAlgorithmOnlyWithTheStopPolicy) {
  // The guard switches on the dense coupling measure; the recursion's is a different number.
  const Model model = Model::FromDescription(PaperArm());
  const auto coords = OperationalCoordinates::Cartesian(model);
  OperationalController::Options law;
  law.algorithm = OperationalAlgorithm::kRecursive;
  SingularityGuard::Options o;
  o.policy = SingularityGuard::Policy::kSwitch;
  try {
    SingularityGuard guard(model, coords, law, YReference(), o);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "algorithm");
    EXPECT_NE(std::string(e.what()).find("got recursive"), std::string::npos) << e.what();
  }
  o.policy = SingularityGuard::Policy::kStop;
  EXPECT_NO_THROW(SingularityGuard(model, coords, law, YReference(), o));
}

}  // namespace
}  // namespace passivearm
