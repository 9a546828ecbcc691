#include "passivearm/control/supervisor.hpp"

#include "passivearm/model/error.hpp"

namespace passivearm {

Supervisor::Supervisor(const Model& structure, BrakeSchedule brakes, Controller* released,
                       Controller* braked)
    : schedule_(std::move(brakes)), released_(released), braked_(braked) {
  PASSIVEARM_CHECK(released_ != nullptr);
  for (int k = 0; k < structure.num_passive(); ++k)
    passive_ |= JointMask{1} << structure.passive_joints()[k];
}

JointMask Supervisor::BrakesAt(double t) const {
  return requested_ ? passive_ : schedule_.EngagedAt(t);
}

const ControlOutput& Supervisor::Step(double t, const Vector& q, const Vector& qd,
                                      JointMask engaged) {
  braked_law_ =
      passive_ != 0 && (engaged & passive_) == passive_ && braked_ != nullptr && !requested_;
  // After a latched request the law that asked keeps running with every brake on.
  Controller* law = requested_ ? current_ : (braked_law_ ? braked_ : released_);
  if (law != current_) {
    // Bumpless hand-over: the new law continues from the old one's last output.
    if (last_ != nullptr) {
      law->TakeOver(*last_);
    } else {
      law->Reset();
    }
    current_ = law;
  }
  const ControlOutput& out = law->Step(t, q, qd, engaged);
  last_ = &out;
  brakes_ = engaged;
  just_requested_ = out.request_brakes && !requested_ && passive_ != 0;
  if (just_requested_) {
    // Engage now, before the torque acts: the law computed it for the locked arm.
    requested_ = true;
    brakes_ = passive_;
  }
  return out;
}

void Supervisor::Reset() {
  current_ = nullptr;
  last_ = nullptr;
  brakes_ = 0;
  requested_ = just_requested_ = braked_law_ = false;
}

}  // namespace passivearm
