// Logs for identification from the simulator's recording or from a result file.
#pragma once

#include <string>

#include "passivearm/experiments/result_file.hpp"
#include "passivearm/identification/log.hpp"
#include "passivearm/sim/recording.hpp"

namespace passivearm::experiments {

// What an arm records: time, measured angles, commanded torque, brakes.
identification::IdentificationLog ToIdentificationLog(const Recording& recording,
                                                      const std::string& name);
identification::IdentificationLog ToIdentificationLog(const LogData& log, const std::string& name);

}  // namespace passivearm::experiments
