// Before a run: simulate the controller's own model along the reference (ideal sensors and
// actuator, the fixed policy) and warn where the normalised singularity measure comes near zero
// or a torque limit would be exceeded.
#pragma once

#include <string>
#include <vector>

#include "passivearm/experiments/config.hpp"

namespace passivearm::experiments {

struct Prediction {
  double min_measure = 1.0;
  double min_measure_time = 0.0;
  std::vector<std::string> warnings;
};

// Only operational and joint-space configs are predicted; others return no warnings.
Prediction PredictRun(const ExperimentConfig& config);

}  // namespace passivearm::experiments
