// Torque clipping and the per-joint limits the laws use.
#include "passivearm/control/feedback_options.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passivearm {
namespace {

TEST(ClipTorques, ClipsEachEntryToItsOwnLimitAndSaysSo) {
  Vector limits(3), tau(3);
  limits << 1.0, INFINITY, 0.5;
  tau << -2.0, 1e6, 0.25;
  EXPECT_TRUE(ClipTorques(limits, tau));
  EXPECT_EQ(tau[0], -1.0);
  EXPECT_EQ(tau[1], 1e6);
  EXPECT_EQ(tau[2], 0.25);
  EXPECT_FALSE(ClipTorques(limits, tau));  // already inside: untouched
  EXPECT_EQ(tau[0], -1.0);
}

TEST(FeedbackOptions, OneLimitAppliesToEveryActiveJointAndPassiveOnesAreIgnored) {
  const Model model = Model::FromDescription(UniformChain({true, false, true}));
  FeedbackOptions o;
  EXPECT_TRUE(std::isinf(o.TorqueLimits(model).maxCoeff()));
  o.torque_limit = {2.0};
  const Vector one = o.TorqueLimits(model);
  EXPECT_EQ(one[0], 2.0);
  EXPECT_EQ(one[2], 2.0);
}

}  // namespace
}  // namespace passivearm
