#include "passivearm/controller.hpp"

namespace passivearm {

const char* ToString(ControlStatus status) {
  switch (status) {
    case ControlStatus::kOk:
      return "ok";
    case ControlStatus::kDynamicSingularity:
      return "dynamic singularity";
    case ControlStatus::kKinematicSingularity:
      return "kinematic singularity";
    case ControlStatus::kInvalidMeasurement:
      return "invalid measurement";
  }
  return "unknown";
}

}  // namespace passivearm
