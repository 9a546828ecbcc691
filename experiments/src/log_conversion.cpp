#include "passivearm/experiments/log_conversion.hpp"

#include "passivearm/model/error.hpp"

namespace passivearm::experiments {

identification::IdentificationLog ToIdentificationLog(const Recording& rec,
                                                      const std::string& name) {
  identification::IdentificationLog log;
  log.name = name;
  log.time = rec.time;
  log.q = rec.measured_q;
  log.tau = rec.tau;
  log.brake = rec.brake.cast<std::uint8_t>();
  return log;
}

identification::IdentificationLog ToIdentificationLog(const LogData& d, const std::string& name,
                                                      TorqueSource source) {
  identification::IdentificationLog log;
  log.name = name;
  log.time = d.time;
  log.q = d.measured_q;
  const bool measured =
      source == TorqueSource::kMeasured || (source == TorqueSource::kAuto && d.measured_tau);
  if (measured && !d.measured_tau) {
    throw InvalidInput("--torque", name +
                                       ": expected /measured/tau for the measured torque, got "
                                       "none (use --torque commanded)");
  }
  log.tau = measured ? *d.measured_tau : d.tau;
  log.timing =
      measured ? identification::TorqueTiming::kSampled : identification::TorqueTiming::kHeld;
  log.brake = d.brake;
  log.segment = d.segment;
  return log;
}

}  // namespace passivearm::experiments
