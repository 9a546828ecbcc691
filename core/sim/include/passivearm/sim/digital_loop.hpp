// The digital control loop that joins plant, sensors, controller, actuator and recording.
//
// At every sample t_k = k T (k = 0..N-1, N = round(duration / T) + 1; see `jitter`): timed plant
// events take effect, the brake schedule is applied, the sensors sample the plant, the law for the
// current brake phase computes a torque, the actuator shapes it (after an optional one-sample
// delay: the torque computed at t_k then acts over [t_{k+1}, t_{k+2})), the sample is recorded, and
// the plant is integrated to t_{k+1} with that torque held.
//
// The brakes and the choice of law are the Supervisor's (control/supervisor.hpp), the same one a
// sample loop on a real arm uses: while every passive joint is braked the brake-engaged law
// runs, otherwise the released law; at a switch the new law starts from the old law's integral.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "passivearm/control/brake_schedule.hpp"
#include "passivearm/control/controller.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/sim/actuator.hpp"
#include "passivearm/sim/plant.hpp"
#include "passivearm/sim/recording.hpp"
#include "passivearm/sim/sensors.hpp"

namespace passivearm {

struct LoopOptions {
  double sample_time = 0.002;     // s
  double duration = 3.0;          // s
  bool delay_one_sample = false;  // computation delay of one sample
  // Timing jitter, s: sample k (k >= 1) falls at k T + U(-jitter, jitter), as on a controller
  // that is not exactly periodic (the torque is held to the next actual sample). Below T / 2.
  // Drawn from its own stream, so the noise of a run does not change when jitter is switched on.
  double jitter = 0.0;
  std::uint64_t seed = 1;  // of sensor and actuator noise
  void Validate() const;   // throws InvalidInput naming the field
  int num_samples() const;
};

// A change of the plant's parameters at a given time (e.g. a payload attached).
struct PlantEvent {
  double time = 0.0;
  Model model;
  std::string description;
};

// How a run ended: kOk, or why it stopped early (a refused control step, or the integrator).
enum class RunStatus {
  kOk = 0,
  kDynamicSingularity,
  kKinematicSingularity,
  kInvalidMeasurement,
  kIntegratorFailure,
};

// The names result files and summaries use: "ok", "dynamic singularity", "kinematic
// singularity", "invalid measurement", "integrator failure".
constexpr std::array<NamedValue<RunStatus>, 5> EnumNames(RunStatus) {
  return {{{RunStatus::kOk, "ok"},
           {RunStatus::kDynamicSingularity, "dynamic singularity"},
           {RunStatus::kKinematicSingularity, "kinematic singularity"},
           {RunStatus::kInvalidMeasurement, "invalid measurement"},
           {RunStatus::kIntegratorFailure, "integrator failure"}}};
}
const char* ToString(RunStatus status);
RunStatus RunStatusOf(ControlStatus status);

struct LoopResult {
  RunStatus status = RunStatus::kOk;
  std::string message;  // details of the status, or what a singularity policy did
  int samples = 0;
  bool ok() const { return status == RunStatus::kOk; }
};

struct LoopParts {
  Plant* plant = nullptr;
  Sensors* sensors = nullptr;
  Actuator* actuator = nullptr;
  Controller* released = nullptr;  // the law while any passive joint is free
  Controller* braked = nullptr;    // the law while all passive joints are braked (may be null)
  // The coordinates p that are recorded; the laws' ControlOutput::coordinate index into them.
  const OperationalCoordinates* coordinates = nullptr;
  int num_controlled = 0;  // r, the columns of the reference record
  BrakeSchedule brakes;
  std::vector<PlantEvent> events;  // increasing times
  // Called after sample k is recorded (e.g. to record an adaptive law's estimate); may be empty.
  std::function<void(int, Recording&)> on_sample;
};

class DigitalLoop {
 public:
  DigitalLoop(const LoopOptions& options, LoopParts parts);
  // Runs to the end or to the first refused control step / integrator failure; `progress`
  // (may be empty) is called with the fraction done every 1% of samples.
  LoopResult Run(Recording& recording, const std::function<void(double)>& progress = {});

 private:
  LoopOptions options_;
  LoopParts parts_;
};

}  // namespace passivearm
