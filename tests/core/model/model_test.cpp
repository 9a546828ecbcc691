// Model validation: every bad field is named.
#include "passivearm/model/model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

std::string FieldOf(const ChainDescription& d) {
  try {
    Model::FromDescription(d);
  } catch (const InvalidInput& e) {
    return e.field();
  }
  return "";
}

TEST(Model, ValidPaperArm) {
  const Model m = Model::FromDescription(PaperArm());
  EXPECT_EQ(m.dof(), 2);
  EXPECT_EQ(m.num_active(), 1);
  EXPECT_EQ(m.num_passive(), 1);
  EXPECT_EQ(m.passive_joints()[0], 1);
  EXPECT_EQ(m.num_params(), 14);
}

TEST(Model, HasGravityWhereEitherComponentIsNonZero) {
  ChainDescription d = PaperArm();  // horizontal
  EXPECT_FALSE(Model::FromDescription(d).has_gravity());
  for (const Vector2& g : {Vector2(0.0, -9.81), Vector2(1e-300, 0.0), Vector2(-0.0, 2.0)}) {
    d.gravity = g;
    const Model m = Model::FromDescription(d);
    EXPECT_TRUE(m.has_gravity()) << g.transpose();
    EXPECT_TRUE(m.WithCoulombSmoothing(0.01).has_gravity());  // a derived model keeps it
  }
  d.gravity = Vector2(-0.0, 0.0);
  EXPECT_FALSE(Model::FromDescription(d).has_gravity());
}

TEST(Model, RejectsInvalidDescriptions) {
  ChainDescription d = PaperArm();
  d.links[1].mass = -1.0;
  EXPECT_EQ(FieldOf(d), "links[1].mass");
  d = PaperArm();
  d.links[0].length = 0.0;
  EXPECT_EQ(FieldOf(d), "links[0].length");
  d = PaperArm();
  d.joints[0].viscous = -2.0;
  EXPECT_EQ(FieldOf(d), "joints[0].viscous");
  d = PaperArm();
  d.joints.pop_back();
  EXPECT_EQ(FieldOf(d), "joints");
  d = UniformChain({true, false, false});  // r = 1 < n - r = 2
  EXPECT_EQ(FieldOf(d), "joints");
  d = UniformChain({true});
  EXPECT_EQ(FieldOf(d), "links");
  d = UniformChain(std::vector<bool>(kMaxJoints + 1, true));
  EXPECT_EQ(FieldOf(d), "links");
  d = PaperArm();
  d.tip_mass = -0.5;
  EXPECT_EQ(FieldOf(d), "tip_mass");
  d = PaperArm();
  d.coulomb_smoothing_velocity = 0.0;
  EXPECT_EQ(FieldOf(d), "coulomb_smoothing_velocity");
  d = PaperArm();
  d.links[0].inertia_com = -1.0;
  EXPECT_EQ(FieldOf(d), "links[0].inertia_com");
}

TEST(Model, RejectsStictionThatCannotHold) {
  auto with = [](double coulomb, StictionDescription st) {
    ChainDescription d = PaperArm();
    d.joints[1].coulomb = coulomb;
    d.joints[1].stiction = st;
    return FieldOf(d);
  };
  EXPECT_EQ(with(0.03, {0.05, 0.01, 1e4, 10.0}), "");
  EXPECT_EQ(with(0.0, {0.05, 0.01, 1e4, 10.0}), "joints[1].coulomb");  // g(q̇) would reach 0
  EXPECT_EQ(with(0.03, {0.02, 0.01, 1e4, 10.0}), "joints[1].stiction.static");
  EXPECT_EQ(with(0.03, {0.05, 0.0, 1e4, 10.0}), "joints[1].stiction.stribeck_velocity");
  EXPECT_EQ(with(0.03, {0.05, 0.01, 0.0, 10.0}), "joints[1].stiction.stiffness");
  EXPECT_EQ(with(0.03, {0.05, 0.01, 1e4, -1.0}), "joints[1].stiction.damping");
  EXPECT_EQ(with(0.03, {NAN, 0.01, 1e4, 1.0}), "joints[1].stiction.static");
  ChainDescription d = PaperArm();
  d.joints[1].coulomb = 0.03;
  d.joints[1].stiction = StictionDescription{0.05, 0.01, 1e4, 10.0};
  const Model m = Model::FromDescription(d);
  EXPECT_EQ(m.stiction_joints(), 0b10u);
  EXPECT_EQ(m.stiction(1).static_torque, 0.05);
}

TEST(Model, MessagesSayExpectedAndGot) {
  ChainDescription d = PaperArm();
  d.links[1].mass = -1.0;
  try {
    Model::FromDescription(d);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "links[1].mass: expected a value >= 0, got -1");
  }
}

TEST(Model, WithCoulombSmoothingChangesOnlyTheSmoothingVelocity) {
  const Model m = Model::FromDescription(PaperArm());
  const Model c = m.WithCoulombSmoothing(0.02);
  EXPECT_EQ(c.coulomb_smoothing_velocity(), 0.02);
  EXPECT_TRUE(c.theta().cwiseEqual(m.theta()).all());
  EXPECT_EQ(m.coulomb_smoothing_velocity(), PaperArm().coulomb_smoothing_velocity);
  for (double bad : {0.0, -1.0, std::nan("")})
    EXPECT_THROW(m.WithCoulombSmoothing(bad), InvalidInput);
}

TEST(Model, WithThetaChecksSize) {
  const Model m = Model::FromDescription(PaperArm());
  EXPECT_THROW(m.WithTheta(Eigen::VectorXd::Zero(3)), InvalidInput);
  Eigen::VectorXd t = m.theta();
  t[0] = 5.0;
  EXPECT_DOUBLE_EQ(m.WithTheta(t).theta()[0], 5.0);
  t[2] = std::nan("");
  EXPECT_THROW(m.WithTheta(t), InvalidInput);
}

}  // namespace
}  // namespace passivearm
