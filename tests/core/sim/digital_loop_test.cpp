// The digital loop: sample times, the brake schedule and which law runs, the one-sample delay,
// a refused step or a brake request from the law, with laws whose torque is known in advance.
#include "passivearm/sim/digital_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "passivearm/control/excitation.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm {
namespace {

// A law that outputs a constant torque on joint 0 and, from `refuse_at` on, refuses (or, with
// `request`, asks for the brakes instead).
class ScriptedLaw final : public Controller {
 public:
  ScriptedLaw(int n, double torque, double refuse_at, bool request)
      : torque_(torque), refuse_at_(refuse_at), request_(request) {
    out_.Resize(n, 1);
  }
  const ControlOutput& Step(double t, const Vector&, const Vector&, JointMask) override {
    out_.tau.setZero();
    out_.status = ControlStatus::kOk;
    out_.request_brakes = false;
    if (t >= refuse_at_ && !request_) {
      out_.status = ControlStatus::kDynamicSingularity;
      return out_;
    }
    out_.request_brakes = t >= refuse_at_;
    out_.tau[0] = torque_;
    ++steps;
    return out_;
  }
  void Reset() override {}
  int steps = 0;

 private:
  double torque_, refuse_at_;
  bool request_;
  ControlOutput out_;
};

struct Rig {
  Model model = Model::FromDescription(PaperArm());
  Plant plant{model, PlantOptions{}, 0.0, Vector::Constant(2, 0.3), Vector::Zero(2), 0};
  Sensors sensors{2, SensorOptions{}, 0.002};
  Actuator actuator{2, ActuatorOptions{}};
  OperationalCoordinates coordinates = OperationalCoordinates::Cartesian(model);
  LoopParts Parts(Controller* released, Controller* braked) {
    LoopParts p;
    p.plant = &plant;
    p.sensors = &sensors;
    p.actuator = &actuator;
    p.released = released;
    p.braked = braked;
    p.coordinates = &coordinates;
    p.num_controlled = 1;
    return p;
  }
};

TEST(DigitalLoop, SamplesBrakePhasesAndTheLawOfEachPhase) {
  Rig rig;
  ScriptedLaw released(2, 0.5, INFINITY, false), braked(2, -0.25, INFINITY, false);
  LoopParts parts = rig.Parts(&released, &braked);
  parts.brakes = BrakeSchedule({{0.0, 0b10}, {0.1, 0}}, 0b10);  // joint 2 braked until 0.1 s
  LoopOptions o;
  o.duration = 0.3;
  Recording rec;
  const LoopResult result = DigitalLoop(o, std::move(parts)).Run(rec);
  EXPECT_EQ(result.status, RunStatus::kOk);
  ASSERT_EQ(result.samples, 151);
  ASSERT_EQ(rec.size, 151);
  for (int k = 0; k < 151; ++k) {
    EXPECT_NEAR(rec.time[k], 0.002 * k, 1e-15);
    const bool on = rec.time[k] < 0.1 - 1e-9;
    EXPECT_EQ(rec.brake(k, 1), on ? 1 : 0) << k;
    EXPECT_EQ(rec.brake(k, 0), 0);
    EXPECT_EQ(rec.tau(k, 0), on ? -0.25 : 0.5) << k;
    EXPECT_EQ(rec.tau_applied(k, 0), rec.tau(k, 0));  // no delay
  }
  EXPECT_EQ(braked.steps, 50);
  EXPECT_EQ(released.steps, 101);
  // The brake held joint 2 still; the driven joint moved.
  EXPECT_EQ(rec.state_q(49, 1), 0.3);
  EXPECT_NE(rec.state_q(49, 0), 0.3);
}

TEST(DigitalLoop, OneSampleDelayShiftsTheAppliedTorque) {
  Rig rig;
  const Model& model = rig.model;
  ExcitationController law(model, {});
  LoopOptions o;
  o.duration = 0.1;
  o.delay_one_sample = true;
  Recording rec;
  DigitalLoop(o, rig.Parts(&law, nullptr)).Run(rec);
  ASSERT_EQ(rec.size, 51);
  EXPECT_EQ(rec.tau_applied(0, 0), 0.0);
  for (int k = 1; k < rec.size; ++k) EXPECT_EQ(rec.tau_applied(k, 0), rec.tau(k - 1, 0)) << k;
}

TEST(DigitalLoop, ARefusedStepEndsTheRunWithItsStatusAndKeepsTheSamples) {
  Rig rig;
  ScriptedLaw law(2, 0.5, 0.05, false);
  LoopOptions o;
  o.duration = 0.3;
  Recording rec;
  const LoopResult result = DigitalLoop(o, rig.Parts(&law, nullptr)).Run(rec);
  EXPECT_EQ(result.status, RunStatus::kDynamicSingularity);
  EXPECT_STREQ(ToString(result.status), "dynamic singularity");
  EXPECT_NE(result.message.find("t = 0.05"), std::string::npos) << result.message;
  EXPECT_EQ(result.samples, 26);  // samples 0..25, the last one the refusal at 0.05 s
  EXPECT_EQ(rec.size, 26);
  EXPECT_EQ(rec.tau(25, 0), 0.0);
}

TEST(DigitalLoop, ABrakeRequestLocksEveryPassiveJointFromThatSampleOn) {
  Rig rig;
  ScriptedLaw law(2, 0.5, 0.02, true);
  LoopOptions o;
  o.duration = 0.1;
  Recording rec;
  const LoopResult result = DigitalLoop(o, rig.Parts(&law, nullptr)).Run(rec);
  EXPECT_EQ(result.status, RunStatus::kOk);
  EXPECT_NE(result.message.find("every brake engaged"), std::string::npos) << result.message;
  for (int k = 0; k < rec.size; ++k) EXPECT_EQ(rec.brake(k, 1), k >= 10 ? 1 : 0) << k;
}

TEST(DigitalLoop, RejectsBadOptionsByName) {
  LoopOptions o;
  o.sample_time = 0.0;
  try {
    o.Validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "sample_time");
  }
  o = {};
  o.jitter = o.sample_time;
  EXPECT_THROW(o.Validate(), InvalidInput);
}

}  // namespace
}  // namespace passivearm
