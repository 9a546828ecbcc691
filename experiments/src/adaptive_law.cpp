#include "passivearm/experiments/adaptive_law.hpp"

#include "passivearm/adaptive/gradient_estimator.hpp"
#include "passivearm/adaptive/recursive_least_squares.hpp"

namespace passivearm::experiments {

AdaptedSet SelectAdapted(const AdaptationConfig& a, const Model& model,
                         const Eigen::VectorXd& values) {
  AdaptedSet out;
  out.base = a.set == "rod" ? RodStructuredSet(model) : StandardSet(model.dof());
  out.values = values;
  out.set = SelectParameters(out.base, values, a.parameters);
  out.start.resize(out.set.size());
  for (int k = 0; k < out.set.size(); ++k)
    out.start[k] = values[out.base.IndexOf(out.set.names[k])];
  return out;
}

std::unique_ptr<adaptive::AdaptiveController> MakeAdaptiveController(
    const AdaptationConfig& a, const Model& model, const AdaptedSet& adapted,
    std::unique_ptr<Controller> law, double sample_time) {
  const Parametrization& set = adapted.set;
  adaptive::ParameterBounds bounds =
      adaptive::DefaultBounds(set, adapted.start, adapted.base.names, adapted.values);
  for (int k = 0; k < set.size(); ++k) {
    if (a.lower.count(set.names[k])) bounds.lower[k] = a.lower.at(set.names[k]);
    if (a.upper.count(set.names[k])) bounds.upper[k] = a.upper.at(set.names[k]);
  }
  std::unique_ptr<adaptive::Estimator> estimator;
  if (a.estimator == "gradient") {
    adaptive::GradientEstimator::Options o;
    o.gain = a.gain;
    o.normalization = a.normalization;
    o.excitation_threshold = a.excitation_threshold;
    estimator =
        std::make_unique<adaptive::GradientEstimator>(adapted.start, bounds, o, sample_time);
  } else {
    adaptive::RecursiveLeastSquares::Options o;
    o.forgetting = a.forgetting;
    o.initial_covariance = a.initial_covariance;
    o.max_trace = a.max_trace;
    o.min_trace = a.min_trace;
    o.excitation_threshold = a.excitation_threshold;
    estimator = std::make_unique<adaptive::RecursiveLeastSquares>(adapted.start, bounds, o);
  }
  adaptive::FilteredRegression::Options fo;
  fo.bandwidth = a.filter_bandwidth;
  fo.settle = a.settle;
  adaptive::AdaptiveController::Options ao;
  ao.adapt = a.estimator != "off";
  ao.passive_rows = a.passive_rows;
  return std::make_unique<adaptive::AdaptiveController>(model, set, adapted.start, std::move(law),
                                                        std::move(estimator), fo, ao);
}

}  // namespace passivearm::experiments
