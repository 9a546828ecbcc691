// The plant against MuJoCo 2.2 integrating the same chain with the same method: both take
// classical RK4 steps of 1 ms under a torque held over each 10 ms sample, so where the two
// right-hand sides agree to rounding (tests/core/model/peer_dynamics_test.cpp) the trajectories
// agree to rounding too, and any difference in the plant's state layout, torque handling,
// friction or brake is seen. A braked joint is a welded body in MuJoCo (no hinge). Built only
// where Debian's libmujoco-dev is (scripts/setup-debian.sh); elsewhere reported as skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/sim/plant.hpp"
#include "peer_chain.hpp"
#include "random_chain.hpp"

#ifdef PASSIVEARM_WITH_MUJOCO
#include "mujoco_chain.hpp"
#endif

namespace passivearm {
namespace {

#ifdef PASSIVEARM_WITH_MUJOCO

using testing::ChainXml;
using testing::MujocoChain;
using testing::PeerChain;
using testing::RandomVector;

// Largest joint-angle and joint-rate differences over 1 s of a random chain of n links under
// gravity, with the joints in `held` braked (passive ones) from the start.
struct Gap {
  double angle = 0.0, rate = 0.0;
};

Gap RunBoth(int n, JointMask held, std::uint64_t seed) {
  Random rng(seed);
  ChainDescription d = PeerChain(rng, n, true);
  // With a brake, that joint alone is passive (r >= n - r for any n >= 2).
  for (int i = 0; held != 0 && i < n; ++i) d.joints[i].active = !((held >> i) & 1u);
  const Model model = Model::FromDescription(d);
  Vector q0 = RandomVector(rng, n, M_PI), qd0 = RandomVector(rng, n, 2.0);
  for (int i = 0; i < n; ++i) {
    if ((held >> i) & 1u) qd0[i] = 0.0;
  }
  PlantOptions options;
  options.integrator.method = IntegratorMethod::kRk4;
  options.integrator.fixed_step = 1e-3;
  Plant plant(model, options, 0.0, q0, qd0, held);

  MujocoChain peer(ChainXml(d, held, q0));
  mjModel* m = peer.model();
  m->opt.integrator = mjINT_RK4;
  m->opt.timestep = 1e-3;
  mjData* data = peer.data();
  int free_count = 0;
  int free_joint[kMaxJoints];
  for (int i = 0; i < n; ++i) {
    if (!((held >> i) & 1u)) free_joint[free_count++] = i;
  }
  EXPECT_EQ(m->nv, free_count);
  for (int k = 0; k < free_count; ++k) {
    data->qpos[k] = q0[free_joint[k]];
    data->qvel[k] = qd0[free_joint[k]];
  }

  Gap gap;
  for (int sample = 1; sample <= 100; ++sample) {
    Vector u = RandomVector(rng, n, 4.0);
    for (int i = 0; i < n; ++i) {
      if (!model.is_active(i)) u[i] = 0.0;
    }
    plant.SetTorque(u);
    EXPECT_TRUE(plant.Advance(0.01 * sample)) << plant.error();
    for (int k = 0; k < free_count; ++k) data->qfrc_applied[k] = u[free_joint[k]];
    for (int step = 0; step < 10; ++step) mj_step(m, data);
    for (int k = 0; k < free_count; ++k) {
      gap.angle = std::max(gap.angle, std::abs(plant.q()[free_joint[k]] - data->qpos[k]));
      gap.rate = std::max(gap.rate, std::abs(plant.qd()[free_joint[k]] - data->qvel[k]));
    }
    for (int i = 0; i < n; ++i) {
      if ((held >> i) & 1u) {
        EXPECT_EQ(plant.q()[i], q0[i]);
        EXPECT_EQ(plant.qd()[i], 0.0);
      }
    }
  }
  return gap;
}

// Rounding, amplified by 1 s of a chaotic chain: measured at most 5.1e-15 rad and 3.2e-14
// rad/s over these cases; a wrong sign or a missing term anywhere is many orders beyond.
constexpr double kAngle = 1e-11, kRate = 1e-10;

TEST(PeerMujoco, PlantRk4FollowsMujocoRk4) {
  for (int n = 2; n <= 5; ++n) {
    const Gap gap = RunBoth(n, 0, 100 + n);
    EXPECT_LE(gap.angle, kAngle) << "n = " << n;
    EXPECT_LE(gap.rate, kRate) << "n = " << n;
  }
}

TEST(PeerMujoco, PlantRk4WithABrakeFollowsMujocoWithAWeld) {
  for (int n = 3; n <= 5; ++n) {
    const Gap gap = RunBoth(n, JointMask{1} << 1, 200 + n);  // joint 2 braked
    EXPECT_LE(gap.angle, kAngle) << "n = " << n;
    EXPECT_LE(gap.rate, kRate) << "n = " << n;
  }
}

#else
TEST(PeerMujoco, PlantRk4FollowsMujocoRk4) {
  GTEST_SKIP() << "MuJoCo (libmujoco-dev) not found at configure time";
}
TEST(PeerMujoco, PlantRk4WithABrakeFollowsMujocoWithAWeld) {
  GTEST_SKIP() << "MuJoCo (libmujoco-dev) not found at configure time";
}
#endif  // PASSIVEARM_WITH_MUJOCO

}  // namespace
}  // namespace passivearm
