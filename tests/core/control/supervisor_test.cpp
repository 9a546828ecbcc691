// The Supervisor: the brake schedule, the law of each brake phase, the bumpless hand-over of
// the integral, and a law's brake request latched until Reset.
#include "passivearm/control/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passivearm {
namespace {

// A law whose integral grows by its `rate` every step; asks for the brakes from `request_at`.
class CountingLaw final : public Controller {
 public:
  CountingLaw(double rate, double request_at = INFINITY) : rate_(rate), request_at_(request_at) {
    out_.Resize(2, 1);
  }
  const ControlOutput& Step(double t, const Vector&, const Vector&, JointMask engaged) override {
    seen = engaged;
    out_.integral[0] += rate_;
    out_.tau[0] = out_.integral[0];
    out_.request_brakes = t >= request_at_;
    ++steps;
    return out_;
  }
  void Reset() override {
    out_.integral.setZero();
    ++resets;
  }
  void TakeOver(const ControlOutput& previous) override {
    Reset();
    out_.integral = previous.integral;
  }
  double integral() const { return out_.integral[0]; }
  int steps = 0, resets = 0;
  JointMask seen = 0;

 private:
  double rate_, request_at_;
  ControlOutput out_;
};

const Vector kZero = Vector::Zero(2);

TEST(Supervisor, EachBrakePhaseRunsItsLawAndTheIntegralCarriesOver) {
  const Model model = Model::FromDescription(PaperArm());  // joint 2 passive
  CountingLaw released(1.0), braked(10.0);
  // Braked until 0.1 s, released until 0.2 s, braked again.
  Supervisor s(model, BrakeSchedule({{0.0, 0b10}, {0.1, 0}, {0.2, 0b10}}, 0b10), &released,
               &braked);
  EXPECT_EQ(s.passive(), 0b10u);
  double t = 0.0;
  for (int k = 0; k < 5; ++k, t += 0.02) {
    ASSERT_EQ(s.BrakesAt(t), 0b10u);
    s.Step(t, kZero, kZero, s.BrakesAt(t));
    EXPECT_TRUE(s.braked_law_active());
  }
  EXPECT_EQ(braked.steps, 5);
  EXPECT_EQ(braked.integral(), 50.0);
  // The released law starts from the braked law's integral: no bump.
  const ControlOutput& first = s.Step(0.1, kZero, kZero, s.BrakesAt(0.1));
  EXPECT_FALSE(s.braked_law_active());
  EXPECT_EQ(s.BrakesAt(0.1), 0u);
  EXPECT_EQ(first.tau[0], 51.0);
  EXPECT_EQ(released.resets, 1);
  EXPECT_EQ(released.seen, 0u);
  s.Step(0.12, kZero, kZero, s.BrakesAt(0.12));
  // And back: the braked law continues the released law's 52.
  EXPECT_EQ(s.Step(0.2, kZero, kZero, s.BrakesAt(0.2)).tau[0], 62.0);
  EXPECT_EQ(braked.seen, 0b10u);
  EXPECT_EQ(s.brakes(), 0b10u);
}

TEST(Supervisor, WithoutABrakedLawTheReleasedLawRunsThroughout) {
  const Model model = Model::FromDescription(PaperArm());
  CountingLaw released(1.0);
  Supervisor s(model, BrakeSchedule({{0.0, 0b10}, {0.1, 0}}, 0b10), &released, nullptr);
  s.Step(0.0, kZero, kZero, s.BrakesAt(0.0));
  s.Step(0.1, kZero, kZero, s.BrakesAt(0.1));
  EXPECT_EQ(released.steps, 2);
  EXPECT_EQ(released.resets, 1);  // once, at the start: no switch
  EXPECT_FALSE(s.braked_law_active());
}

TEST(Supervisor, ABrakeRequestIsLatchedUntilReset) {
  const Model model = Model::FromDescription(PaperArm());
  CountingLaw released(1.0, /*request_at=*/0.04), braked(10.0);
  Supervisor s(model, BrakeSchedule(), &released, &braked);
  for (double t : {0.0, 0.02}) {
    s.Step(t, kZero, kZero, s.BrakesAt(t));
    EXPECT_EQ(s.brakes(), 0u);
  }
  s.Step(0.04, kZero, kZero, s.BrakesAt(0.04));
  EXPECT_TRUE(s.brakes_just_requested());
  EXPECT_EQ(s.brakes(), 0b10u);  // to be engaged before this step's torque acts
  // From now on every brake is on and the law that asked keeps running (not the braked law).
  for (double t : {0.06, 0.08}) {
    EXPECT_EQ(s.BrakesAt(t), 0b10u);
    s.Step(t, kZero, kZero, s.BrakesAt(t));
    EXPECT_FALSE(s.brakes_just_requested());
    EXPECT_FALSE(s.braked_law_active());
  }
  EXPECT_EQ(released.steps, 5);
  EXPECT_EQ(braked.steps, 0);
  s.Reset();
  EXPECT_EQ(s.BrakesAt(0.1), 0u);
  EXPECT_FALSE(s.brakes_requested());
}

}  // namespace
}  // namespace passivearm
