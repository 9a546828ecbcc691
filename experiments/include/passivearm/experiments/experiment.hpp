// An experiment built from its config: the plant's and the controller's models, sensors,
// actuator, the laws for each brake phase, the reference, and the digital loop that joins them.
// Building is where the config meets core: core's InvalidInput is re-thrown as ConfigError
// with the config key and line.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/adaptive/adaptive_controller.hpp"
#include "passivearm/control/controller.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/supervisor.hpp"
#include "passivearm/experiments/config.hpp"
#include "passivearm/experiments/metrics.hpp"
#include "passivearm/experiments/source_map.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/sim/digital_loop.hpp"

namespace passivearm::experiments {

// The chain of a robot section with the plant's perturbations applied.
ChainDescription PlantChain(const ExperimentConfig& config, const SourceMap& source);

// Joint angles of the initial state (from q, or from tip + elbow for a 2-link arm).
Vector InitialJointAngles(const ExperimentConfig& config, const Model& model,
                          const SourceMap& source);

class Experiment {
 public:
  Experiment(const ExperimentConfig& config, const SourceMap& source);

  // Runs the loop into `recording`.
  LoopResult Run(Recording& recording, const std::function<void(double)>& progress = {});

  // The config's control side alone, for a loop closed elsewhere (a user's simulator or robot):
  // the brake schedule with the released and braked laws, reset. The experiment must outlive
  // it, and Run and a supervisor share the laws (use one at a time).
  std::unique_ptr<Supervisor> MakeSupervisor();
  // The plant, in its initial state until Run or a caller advances it.
  Plant& plant() { return *plant_; }

  const ExperimentConfig& config() const { return config_; }
  const Model& plant_model() const { return plant_model_; }
  const Model& controller_model() const { return controller_model_; }
  const OperationalCoordinates& coordinates() const { return *coordinates_; }
  const IndexList& controlled() const { return controlled_; }
  const IndexList& compensating() const { return compensating_; }

  // Goal joint angles of a point-to-point experiment (empty otherwise).
  const Vector& goal() const { return goal_; }

  // With controller.adaptation: the adaptive wrapper of the released law (else null), and the
  // plant's true values of the adapted entries after the last event (empty without it).
  const adaptive::AdaptiveController* adaptive() const { return adaptive_; }
  const AdaptationTruth& adaptation() const { return adaptation_; }

 private:
  void BuildLaws(const ExperimentConfig& c, const SourceMap& source, const Vector& q0,
                 const Vector& p0, const std::function<void(FeedbackOptions&)>& feedback,
                 JointMask passive, BrakeSchedule& schedule);
  void WrapAdaptive(const ExperimentConfig& c, const SourceMap& source,
                    const ChainDescription& controller_chain);
  void BuildPlant(const ExperimentConfig& c, const SourceMap& source, const Vector& q0,
                  const Vector& qd0, const BrakeSchedule& schedule);

  ExperimentConfig config_;
  Vector goal_;
  Model plant_model_, controller_model_;
  std::unique_ptr<OperationalCoordinates> coordinates_;
  IndexList controlled_, compensating_;
  std::shared_ptr<const Reference> reference_, braked_reference_;
  std::unique_ptr<Controller> released_, braked_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Sensors> sensors_;
  std::unique_ptr<Actuator> actuator_;
  std::unique_ptr<DigitalLoop> loop_;
  BrakeSchedule brakes_;
  adaptive::AdaptiveController* adaptive_ = nullptr;  // owned by released_
  AdaptationTruth adaptation_;
  int series_estimate_ = -1, series_trace_ = -1, series_excitation_ = -1;  // in the Recording
};

// The run's metrics, with the config's metrics section and the adaptation truth.
Metrics MetricsOf(const Experiment& experiment, const Recording& recording);

}  // namespace passivearm::experiments
