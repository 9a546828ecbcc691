// A law wrapped in online adaptation as a config's controller.adaptation section describes it
// (docs/adaptive.md): the estimator (RLS or gradient), its bounds, the filter and the wrapper.
// Experiment builds its adaptive runs with it, and so does the Python AdaptiveController.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "passivearm/adaptive/adaptive_controller.hpp"
#include "passivearm/experiments/config.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm::experiments {

// The adapted parametrisation of `a` for a law's model: the rod or standard set (`a.set`), its
// values there (`values`, a full π of that set) and the entries `a.parameters` free.
struct AdaptedSet {
  Parametrization base;    // the whole rod or standard set
  Eigen::VectorXd values;  // π of base for the law's model
  Parametrization set;     // base with a.parameters free, the rest fixed at `values`
  Eigen::VectorXd start;   // the free entries' values: π0
};

// The rod set needs `values` from the description (RodParametersOf) or θ (ParametersOfTheta);
// throws InvalidInput naming "parameters" for an unknown or repeated entry.
AdaptedSet SelectAdapted(const AdaptationConfig& a, const Model& model,
                         const Eigen::VectorXd& values);

// `law` wrapped: bounds from a.lower / a.upper over the defaults, the estimator a.estimator
// (off: the update is skipped), `sample_time` the gradient law's step.
std::unique_ptr<adaptive::AdaptiveController> MakeAdaptiveController(
    const AdaptationConfig& a, const Model& model, const AdaptedSet& adapted,
    std::unique_ptr<Controller> law, double sample_time);

}  // namespace passivearm::experiments
