// The adaptive layer for Python: AdaptiveController wraps a bound law (operational, joint-space,
// brake-engaged or singularity guard) in online adaptation. Its keyword options are the config's
// controller.adaptation section, read by the config's own reader (same checks and messages, a
// ConfigError naming the key).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "passivearm/experiments/adaptive_law.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/sim/digital_loop.hpp"

namespace py = pybind11;

namespace passivearm::python {

namespace {

// The wrapped law stays the Python object's too (its switches, its integral are readable), so the
// wrapper holds it shared; AdaptiveController sets θ through this adaptor.
class SharedLaw final : public Controller, public ModelBasedLaw {
 public:
  SharedLaw(std::shared_ptr<Controller> law, ModelBasedLaw* model_based)
      : law_(std::move(law)), model_based_(model_based) {}
  const ControlOutput& Step(double t, const Vector& q, const Vector& qd,
                            JointMask engaged) override {
    return law_->Step(t, q, qd, engaged);
  }
  void Reset() override { law_->Reset(); }
  void TakeOver(const ControlOutput& previous) override { law_->TakeOver(previous); }
  void SetParameters(const ParamVector& theta) override { model_based_->SetParameters(theta); }

 private:
  std::shared_ptr<Controller> law_;
  ModelBasedLaw* model_based_;
};

struct AdaptiveLaw : BoundLaw {
  adaptive::AdaptiveController* adaptive = nullptr;
  py::object inner;  // the wrapped Python law, kept alive
};

}  // namespace

void BindAdaptive(py::module_& m) {
  py::class_<AdaptiveLaw, BoundLaw>(m, "AdaptiveController", R"doc(
Online adaptation of a law's model (docs/adaptive.md): each step the estimator updates the
adapted parameters from the filtered momentum equations and the law runs with the new theta.
law: an OperationalController, JointSpaceController, BrakeEngagedController (each with a
reference) or SingularityGuard, shared (step the wrapper, not the law). parameters: the adapted
entries of `set` ("rod": m1.., JM1.., D1.., C1.., mt; "standard": 7 per joint). Options are the
config's controller.adaptation keys: estimator (rls, gradient, off), filter_bandwidth, settle,
forgetting, initial_covariance, max_trace, min_trace, gain, normalization,
excitation_threshold, passive_rows, lower, upper (dicts by name); sample_time is the gradient
law's step. description: the law's model as a ChainDescription, whose rod values are then
exact (as a config's); without it they are solved from theta (equal up to rounding).
)doc")
      .def(py::init([](py::object law, const std::vector<std::string>& parameters,
                       const std::string& set, double sample_time,
                       const std::optional<ChainDescription>& description,
                       const py::kwargs& kwargs) {
             BoundLaw& inner = law.cast<BoundLaw&>();
             Require(inner.model_based != nullptr, "law",
                     "a law computed from a model (operational, joint-space, brake-engaged, guard)",
                     py::str(law.get_type().attr("__name__")).cast<std::string>());
             Require(inner.reference != nullptr, "law", "a law built with a reference",
                     "one without (compute() only)");
             Require(sample_time > 0.0, "sample_time", "a sample time > 0 s", sample_time);
             py::dict section(kwargs);
             section["set"] = set;
             section["parameters"] = parameters;
             const std::string text = py::module_::import("yaml")
                                          .attr("safe_dump")(section, py::arg("sort_keys") = false)
                                          .cast<std::string>();
             const experiments::AdaptationConfig a =
                 experiments::LoadAdaptationText(text, "(adaptation options)");
             const Model& model = inner.model;
             if (description) {
               const Model described = Model::FromDescription(*description);
               Require(described.dof() == model.dof() && described.lengths() == model.lengths() &&
                           (described.theta() - model.theta()).cwiseAbs().maxCoeff() <= 1e-12,
                       "description", "the law's model", "another arm");
             }
             Eigen::VectorXd values = model.theta();
             if (a.set == "rod") {
               values = description ? RodParametersOf(*description)
                                    : ParametersOfTheta(RodStructuredSet(model), model.theta());
             }
             const experiments::AdaptedSet adapted = experiments::SelectAdapted(a, model, values);
             auto l = std::make_unique<AdaptiveLaw>();
             l->model = model;
             l->controlled = inner.controlled;
             l->compensating = inner.compensating;
             l->needs_reference = false;
             l->inner = law;
             auto wrapper = experiments::MakeAdaptiveController(
                 a, model, adapted,
                 std::make_unique<SharedLaw>(inner.controller, inner.model_based), sample_time);
             l->adaptive = wrapper.get();
             l->controller = std::move(wrapper);
             return l;
           }),
           py::arg("law"), py::arg("parameters"), py::arg("set") = "rod",
           py::arg("sample_time") = LoopOptions{}.sample_time,
           py::arg("description") = std::nullopt)
      .def_property_readonly("names", [](const AdaptiveLaw& l) { return l.adaptive->names(); })
      .def_property_readonly(
          "estimate", [](const AdaptiveLaw& l) { return Eigen::VectorXd(l.adaptive->estimate()); },
          "The adapted parameters now, in the order of names.")
      .def_property_readonly(
          "theta", [](const AdaptiveLaw& l) { return Eigen::VectorXd(l.adaptive->theta()); },
          "The standard parameters the law uses now.")
      .def_property_readonly("covariance_trace",
                             [](const AdaptiveLaw& l) { return l.adaptive->covariance_trace(); })
      .def_property_readonly("excitation",
                             [](const AdaptiveLaw& l) { return l.adaptive->excitation(); })
      .def_property_readonly("law", [](const AdaptiveLaw& l) { return l.inner; });
}

}  // namespace passivearm::python
