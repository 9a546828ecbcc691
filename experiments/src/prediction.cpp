#include "passivearm/experiments/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "passivearm/experiments/experiment.hpp"

namespace passivearm::experiments {

Prediction PredictRun(const ExperimentConfig& config) {
  Prediction pred;
  if (config.controller.type == "point_to_point" || config.controller.type == "excitation")
    return pred;
  ExperimentConfig c = config;
  // The world as the controller believes it is.
  c.robot = config.controller.model ? *config.controller.model : config.robot;
  c.controller.model.reset();
  c.plant = PlantConfig{};
  c.plant.options.integrator.method = IntegratorMethod::kRk4;
  c.plant.options.integrator.fixed_step = 0.001;
  c.sensors = SensorOptions{};
  c.actuator = ActuatorConfig{};
  c.events.clear();
  c.controller.guard.policy = SingularityGuard::Policy::kStop;
  c.controller.predict = false;
  const SourceMap source("(prediction)");
  Experiment e(c, source);
  Recording rec;
  const LoopResult r = e.Run(rec);
  char buf[256];
  const double warn_level =
      std::max(config.controller.guard.act_threshold, 10 * config.controller.singularity_threshold);
  for (int k = 0; k < rec.size; ++k) {
    const double m = rec.singularity[k];
    if (std::isfinite(m) && m < pred.min_measure) {
      pred.min_measure = m;
      pred.min_measure_time = rec.time[k];
    }
  }
  if (pred.min_measure < warn_level) {
    std::snprintf(buf, sizeof(buf),
                  "predicted: the normalised singularity measure falls to %.3g at t = %.3f s "
                  "(acts below %.3g, refuses below %.3g; policy %s)",
                  pred.min_measure, pred.min_measure_time, warn_level,
                  config.controller.singularity_threshold, NameOf(config.controller.guard.policy));
    pred.warnings.push_back(buf);
  }
  if (!r.ok()) pred.warnings.push_back("predicted: " + r.message);
  std::vector<double> limits = config.actuator.options.torque_limit;
  if (limits.empty()) limits = config.controller.feedback.torque_limit;
  if (!limits.empty()) {
    for (int k = 0; k < rec.size; ++k) {
      bool over = false;
      for (int i = 0; i < static_cast<int>(rec.tau.cols()); ++i) {
        const double lim =
            limits.size() == 1 ? limits[0] : limits[std::min<size_t>(i, limits.size() - 1)];
        if (std::abs(rec.tau(k, i)) > lim) over = true;
      }
      if (over) {
        std::snprintf(buf, sizeof(buf), "predicted: a torque limit is exceeded first at t = %.3f s",
                      rec.time[k]);
        pred.warnings.push_back(buf);
        break;
      }
    }
  }
  return pred;
}

}  // namespace passivearm::experiments
