// Logs for identification from the simulator's recording or from a result file.
#pragma once

#include <string>

#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/identification/log.hpp"
#include "passivearm/sim/recording.hpp"

namespace passivearm::experiments {

// Which logged torque identification uses: kCommanded /control/tau (held by the drive between
// samples), kMeasured /measured/tau (a sampled signal), kAuto the measured one where the log has
// it (what acted), else the commanded one.
enum class TorqueSource { kAuto, kCommanded, kMeasured };

// What an arm records: time, measured angles, commanded torque, brakes.
identification::IdentificationLog ToIdentificationLog(const Recording& recording,
                                                      const std::string& name);
// Throws InvalidInput for kMeasured on a log without /measured/tau.
identification::IdentificationLog ToIdentificationLog(const LogData& log, const std::string& name,
                                                      TorqueSource source = TorqueSource::kAuto);

}  // namespace passivearm::experiments
