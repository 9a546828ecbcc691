#include "passivearm/control/brake_schedule.hpp"

#include <cmath>
#include <string>

#include "passivearm/model/error.hpp"

namespace passivearm {

BrakeSchedule::BrakeSchedule(std::vector<BrakePhase> phases, JointMask passive)
    : phases_(std::move(phases)) {
  for (size_t k = 0; k < phases_.size(); ++k) {
    const std::string field = "brakes[" + std::to_string(k) + "]";
    Require(std::isfinite(phases_[k].start) && phases_[k].start >= 0.0, field + ".start",
            "a time >= 0 s", phases_[k].start);
    if (k > 0) {
      Require(phases_[k].start > phases_[k - 1].start, field + ".start",
              "a time after the previous phase's " + NumberText(phases_[k - 1].start),
              phases_[k].start);
    }
    Require((phases_[k].engaged & ~passive) == 0, field + ".engaged", "passive joints only",
            "an active joint");
  }
}

JointMask BrakeSchedule::EngagedAt(double t) const {
  JointMask m = 0;
  for (const BrakePhase& p : phases_) {
    // Half a nanosecond of slack so that a phase at k * T starts at sample k.
    if (p.start <= t + 5e-10) m = p.engaged;
  }
  return m;
}

}  // namespace passivearm
