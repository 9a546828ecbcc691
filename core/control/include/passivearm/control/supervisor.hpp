// The supervisor of a sample loop: which brakes are engaged, which law runs, and the hand-over
// between laws. The same on a real arm as in the simulator (sim::DigitalLoop calls it).
//
// At every sample, in this order:
//   1. brakes = BrakesAt(t): the brake schedule, or every passive brake once a law asked for
//      them (a singularity policy); command them before the sensors are read.
//   2. out = Step(t, q, q̇, brakes): while every passive joint is braked the brake-engaged law
//      runs, otherwise the released law. At a switch the new law starts from the old law's
//      integral (bumpless hand-over). A law's request for the brakes is latched: brakes()
//      then holds every passive brake, to be commanded before the torque is applied.
//   3. apply out.tau (and brakes()).
#pragma once

#include "passivearm/control/brake_schedule.hpp"
#include "passivearm/control/controller.hpp"
#include "passivearm/model/model.hpp"

namespace passivearm {

class Supervisor {
 public:
  // `released` runs while any passive joint is free; `braked` (may be null: the released law
  // then runs throughout) while all are braked. The laws must outlive the supervisor.
  Supervisor(const Model& structure, BrakeSchedule brakes, Controller* released,
             Controller* braked);

  // The brakes to engage at t, before the sensors are read.
  JointMask BrakesAt(double t) const;
  // One sample with the brakes now engaged (`engaged`, normally BrakesAt(t)). Allocation-free,
  // hand-overs included.
  const ControlOutput& Step(double t, const Vector& q, const Vector& qd, JointMask engaged);

  // The brakes to command after the last Step: BrakesAt's, or every passive brake from the
  // step whose law requested them on.
  JointMask brakes() const { return brakes_; }
  // The last Step ran the brake-engaged law.
  bool braked_law_active() const { return braked_law_; }
  // The step that latched a law's brake request (brakes_requested() turned true at it).
  bool brakes_just_requested() const { return just_requested_; }
  bool brakes_requested() const { return requested_; }
  JointMask passive() const { return passive_; }
  // Back to the state before the first step (no law active, no request latched).
  void Reset();

 private:
  BrakeSchedule schedule_;
  Controller* released_;
  Controller* braked_;
  Controller* current_ = nullptr;
  const ControlOutput* last_ = nullptr;  // current_'s output of the last step
  JointMask passive_ = 0, brakes_ = 0;
  bool requested_ = false, just_requested_ = false, braked_law_ = false;
};

}  // namespace passivearm
