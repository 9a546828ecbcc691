#include "passivearm/experiments/log_conversion.hpp"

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

identification::IdentificationLog ToIdentificationLog(const LogData& d, const std::string& name) {
  identification::IdentificationLog log;
  log.name = name;
  log.time = d.time;
  log.q = d.measured_q;
  log.tau = d.tau;
  log.brake = d.brake;
  return log;
}

}  // namespace passivearm::experiments
