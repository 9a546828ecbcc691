// The plant: energy balance with friction and brakes, momentum kept by an instantaneous lock,
// locked joints held, and the finite-torque brake.
#include "passivearm/sim/plant.hpp"

#include <gtest/gtest.h>

#include "passivearm/model/error.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

PlantOptions EnergyOptions() {
  PlantOptions o;
  o.track_energy = true;
  o.integrator.rtol = 1e-11;
  o.integrator.atol = 1e-13;
  return o;
}

TEST(Plant, EnergyBalanceWithFrictionGravityAndBrakes) {
  Random rng(61);
  for (int n = 2; n <= 4; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true, 1));
    const JointMask passive = JointMask{1} << model.passive_joints()[0];
    Plant plant(model, EnergyOptions(), 0.0, RandomVector(rng, n, 1.0), RandomVector(rng, n, 0.5),
                0);
    const double e0 = plant.KineticEnergy() + plant.PotentialEnergy();
    for (int k = 0; k < 400; ++k) {
      plant.SetTorque(RandomVector(rng, n, 2.0));
      if (k == 150) plant.SetBrakes(passive);  // lock on a moving joint
      if (k == 250) plant.SetBrakes(0);
      ASSERT_TRUE(plant.Advance((k + 1) * 0.002)) << plant.error();
    }
    const double e1 = plant.KineticEnergy() + plant.PotentialEnergy();
    const double balance = plant.work_in() - plant.work_loss() - plant.lock_loss();
    EXPECT_NEAR(e1 - e0, balance, 1e-7 * (1.0 + std::abs(plant.work_in()))) << "n " << n;
    EXPECT_GT(plant.work_loss(), 0.0);
    EXPECT_GE(plant.lock_loss(), 0.0);
  }
}

TEST(Plant, InstantLockKeepsTheMomentumOfTheFreeRows) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2), qd(2);
  q << 0.3, 1.1;
  qd << 0.7, -1.5;
  Plant plant(model, PlantOptions{}, 0.0, q, qd, 0);
  Matrix M;
  InertiaMatrix(model, q, M);
  const double momentum_before = M.row(0).dot(qd);
  plant.SetBrakes(0b10);
  EXPECT_EQ(plant.qd()[1], 0.0);
  EXPECT_NEAR(M.row(0).dot(plant.qd()), momentum_before, 1e-14);
  const double lost = 0.5 * qd.dot(M * qd) - plant.KineticEnergy();
  EXPECT_NEAR(plant.lock_loss(), lost, 1e-14);
  EXPECT_GT(lost, 0.0);
}

TEST(Plant, LockedJointStaysPutWhileTheOtherMoves) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2);
  q << 0.3, 1.1;
  Plant plant(model, PlantOptions{}, 0.0, q, Vector::Zero(2), 0b10);
  Vector u(2);
  u << 2.0, 0.0;
  plant.SetTorque(u);
  for (int k = 1; k <= 100; ++k) ASSERT_TRUE(plant.Advance(0.002 * k));
  EXPECT_EQ(plant.q()[1], 1.1);
  EXPECT_EQ(plant.qd()[1], 0.0);
  EXPECT_GT(plant.qd()[0], 0.1);
}

TEST(Plant, FiniteBrakeSlowsThenLocks) {
  const Model model = Model::FromDescription(PaperArm());
  PlantOptions o = EnergyOptions();
  o.engage = BrakeEngageMode::kFiniteTorque;
  o.brake_torque = 0.5;
  Vector q(2), qd(2);
  q << 0.0, 1.0;
  qd << 0.0, 2.0;
  Plant plant(model, o, 0.0, q, qd, 0);
  plant.SetBrakes(0b10);
  EXPECT_EQ(plant.locked(), 0u);  // still slipping
  int k = 0;
  while (plant.locked() == 0 && k < 2000) ASSERT_TRUE(plant.Advance(0.002 * ++k));
  EXPECT_EQ(plant.locked(), 0b10u);
  EXPECT_GT(k, 5);  // it took time: a finite torque
  EXPECT_EQ(plant.qd()[1], 0.0);
}

TEST(Plant, RejectsBadInitialState) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2), qd(2);
  q << 0.0, 1.0;
  qd << 0.0, 1.0;
  EXPECT_THROW(Plant(model, PlantOptions{}, 0.0, q, qd, 0b10), InvalidInput);  // braked but moving
  EXPECT_THROW(Plant(model, PlantOptions{}, 0.0, q, qd, 0b01), InvalidInput);  // brake on active
  PlantOptions bad;
  bad.integrator.rtol = -1.0;
  EXPECT_THROW(Plant(model, bad, 0.0, q, Vector::Zero(2), 0), InvalidInput);
}

}  // namespace
}  // namespace passivearm
