// A control step, the dynamics, the recursive eq. 14, the regressor and a plant interval (with
// its restart, continued or cold, on every integrator path; with stick/slip events and a
// compliant gear) allocate nothing on the heap.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "passivearm/control/brake_engaged_controller.hpp"
#include "passivearm/control/joint_space_controller.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/recursive_operational.hpp"
#include "passivearm/model/regressor.hpp"
#include "passivearm/sim/plant.hpp"

namespace passivearm {
namespace {

std::shared_ptr<const Reference> StepReference(int r) {
  std::vector<std::shared_ptr<const ScalarProfile>> p;
  for (int k = 0; k < r; ++k) p.push_back(std::make_shared<StepProfile>(0.0, 0.05, 0.0));
  return std::make_shared<Reference>(p);
}

TEST(NoAllocation, OperationalStepPaperArm) {
  const Model model = Model::FromDescription(PaperArm());
  OperationalController law(model, OperationalCoordinates::Cartesian(model), {}, StepReference(1));
  Vector q(2), qd(2);
  q << -0.6, 1.5;
  qd << 0.1, 0.2;
  law.Step(0.0, q, qd, 0);
  const std::size_t before = testing::AllocationCount();
  for (int k = 1; k <= 100; ++k) law.Step(0.002 * k, q, qd, 0);
  EXPECT_EQ(testing::AllocationCount() - before, 0u);
  // The counter is live: a vector allocates.
  std::vector<int> v(3);
  EXPECT_GT(testing::AllocationCount() - before, 0u);
}

class NoAllocationBothAlgorithms : public ::testing::TestWithParam<OperationalAlgorithm> {};

TEST_P(NoAllocationBothAlgorithms, OperationalStepSevenJointsThreePassive) {
  const Model model =
      Model::FromDescription(UniformChain({true, false, true, false, true, false, true}));
  OperationalController::Options o;
  o.controlled = {"x", "y", "q1", "q3"};
  o.algorithm = GetParam();
  OperationalController law(model, OperationalCoordinates::Cartesian(model), o, StepReference(4));
  Vector q(7), qd(7);
  // A state well away from the dynamic singularity (normalised coupling measure 0.067 against
  // the threshold 1e-3), so every step runs the whole eq. 14 path, not the early refusal.
  q << 0.8, 0.1, 1.0, 1.2, 1.4, 1.5, 0.1;
  qd.setConstant(0.1);
  ASSERT_EQ(law.Step(0.0, q, qd, 0).status, ControlStatus::kOk);
  const std::size_t before = testing::AllocationCount();
  int ok = 0;
  for (int k = 1; k <= 20; ++k) ok += law.Step(0.002 * k, q, qd, 0).status == ControlStatus::kOk;
  EXPECT_EQ(testing::AllocationCount() - before, 0u);
  EXPECT_EQ(ok, 20);
  EXPECT_GT(law.Step(0.05, q, qd, 0).singularity.coupling_measure, 0.01);
}
INSTANTIATE_TEST_SUITE_P(DenseAndRecursive, NoAllocationBothAlgorithms,
                         ::testing::Values(OperationalAlgorithm::kDense,
                                           OperationalAlgorithm::kRecursive));

TEST(NoAllocation, JointSpaceBrakeEngagedDynamicsRegressor) {
  const Model model = Model::FromDescription(PaperArm(0.5));
  JointSpaceController js(model, {}, StepReference(1));
  BrakeEngagedController be(model, OperationalCoordinates::JointAngles(model), {},
                            StepReference(1));
  Vector q(2), qd(2), qdd(2), out;
  q << -0.6, 1.5;
  qd << 0.1, 0.2;
  qdd << 1.0, -1.0;
  RegressorMatrix Y;
  Matrix M;
  js.Step(0.0, q, qd, 0);
  be.Step(0.0, q, qd, 0);
  const std::size_t before = testing::AllocationCount();
  js.Step(0.002, q, qd, 0);
  be.Step(0.002, q, qd, 0);
  InertiaMatrix(model, q, M);
  InverseDynamics(model, q, qd, qdd, out);
  ForwardDynamics(model, q, qd, qdd, 0b10, out);
  Regressor(model, q, qd, qdd, Y);
  const Model other = model.WithTheta(model.theta());
  EXPECT_EQ(testing::AllocationCount() - before, 0u);
  EXPECT_EQ(other.dof(), 2);
}

TEST(NoAllocation, PlantIntervalWithRestartOnEveryPath) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2), u(2);
  q << -0.6, 1.5;
  for (IntegratorMethod m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kCvodeBdf,
                             IntegratorMethod::kArkodeErk, IntegratorMethod::kRk4}) {
    for (RestartMode r : {RestartMode::kContinued, RestartMode::kCold, RestartMode::kCarried}) {
      PlantOptions o;
      o.integrator.method = m;
      o.integrator.restart = r;
      Plant plant(model, o, 0.0, q, Vector::Zero(2), 0);
      for (int k = 0; k < 3; ++k) {  // the first intervals set the solver up
        u << 0.1 * k, 0.0;
        plant.SetTorque(u);
        ASSERT_TRUE(plant.Advance(0.002 * (k + 1))) << plant.error();
      }
      const std::size_t before = testing::AllocationCount();
      for (int k = 3; k < 50; ++k) {
        u << 0.1 * k, 0.0;
        plant.SetTorque(u);  // a new torque: a restart every interval
        ASSERT_TRUE(plant.Advance(0.002 * (k + 1)));
      }
      EXPECT_EQ(testing::AllocationCount() - before, 0u) << ToString(m) << " " << ToString(r);
    }
  }
}

TEST(NoAllocation, RecursiveTorquesSevenJoints) {
  const Model model =
      Model::FromDescription(UniformChain({true, false, true, false, true, false, true}));
  const OperationalCoordinates coords = OperationalCoordinates::Cartesian(model);
  IndexList controlled(4);
  controlled << 0, 1, 2, 3;  // x, y, theta, q1
  RecursiveOperationalData data(model, coords, controlled);
  Vector q(7), qd(7), a(4);
  q << 0.8, 0.1, 1.0, 1.2, 1.4, 1.5, 0.1;
  qd.setConstant(0.1);
  a.setConstant(0.2);
  ASSERT_EQ(SolveOperationalTorques(model, q, qd, a, 0, &data), RecursiveStatus::kOk);
  const std::size_t before = testing::AllocationCount();
  for (int k = 0; k < 20; ++k) SolveOperationalTorques(model, q, qd, a, 0, &data);
  EXPECT_EQ(testing::AllocationCount() - before, 0u);
}

TEST(NoAllocation, PlantWithStickSlipEventsAndACompliantGear) {
  ChainDescription d = PaperArm();
  d.joints[1].coulomb = 0.05;
  StictionDescription st{0.08, 0.01, 1e4, 0.0};
  st.model = StictionModel::kSwitching;
  d.joints[1].stiction = st;
  const Model model = Model::FromDescription(d);
  PlantOptions o;
  o.drive.gear_stiffness = {2000.0};
  o.drive.gear_damping = {2.0};
  Vector q(2), u(2);
  q << -0.6, 1.5;
  Plant plant(model, o, 0.0, q, Vector::Zero(2), 0);
  for (int k = 0; k < 3; ++k) {
    u << 0.5, 0.0;
    plant.SetTorque(u);
    ASSERT_TRUE(plant.Advance(0.002 * (k + 1))) << plant.error();
  }
  const std::size_t before = testing::AllocationCount();
  for (int k = 3; k < 400; ++k) {
    u << (k / 40 % 2 ? 2.0 : -2.0), 0.0;  // back and forth: joint 2 sticks and slips
    plant.SetTorque(u);
    ASSERT_TRUE(plant.Advance(0.002 * (k + 1))) << plant.error();
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0u);
  EXPECT_GT(plant.friction_events(), 2);
}

}  // namespace
}  // namespace passivearm
