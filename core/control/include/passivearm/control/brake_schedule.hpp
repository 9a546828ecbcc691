// Which passive joints have their brakes engaged, as phases in time. Switches take effect at
// the first sample at or after a phase's start.
#pragma once

#include <vector>

#include "passivearm/model/dynamics.hpp"

namespace passivearm {

struct BrakePhase {
  double start = 0.0;     // s
  JointMask engaged = 0;  // bit i: joint i's brake is on
};

class BrakeSchedule {
 public:
  BrakeSchedule() = default;  // brakes released throughout
  // Phases with increasing start times; joints outside `passive` may not be engaged.
  // Throws InvalidInput naming "brakes[k]".
  BrakeSchedule(std::vector<BrakePhase> phases, JointMask passive);
  JointMask EngagedAt(double t) const;
  const std::vector<BrakePhase>& phases() const { return phases_; }

 private:
  std::vector<BrakePhase> phases_;
};

}  // namespace passivearm
