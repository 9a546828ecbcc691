// The pieces of the Python module (_passivearm), one binder per layer, and what they share.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm::python {

// A numpy vector as a joint vector of size n; ValueError naming `name` otherwise.
Vector JointVector(const Eigen::VectorXd& v, int n, const char* name);
// A numpy vector as a bounded vector of size n ("expected n values (`what`)" otherwise).
Vector SizedVector(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* name,
                   const char* what);
// Joint indices <-> a mask of joints; an index out of 0..n-1 is a ValueError naming `name`.
JointMask MaskOf(const std::vector<int>& joints, int n, const char* name);
std::vector<int> JointsOf(JointMask mask, int n);

// A law bound to Python (the base class `Law`): its model, the law, the reference it steps on
// and the buffers a step's measurement is copied into (bounded vectors, no allocation).
struct BoundLaw {
  Model model;
  std::shared_ptr<Controller> controller;
  ModelBasedLaw* model_based = nullptr;  // controller as a law with a θ, or null
  std::shared_ptr<const Reference> reference;
  bool needs_reference = true;  // false: the law plans its own (point to point, adaptive)
  std::vector<int> controlled, compensating;
  Vector q, qd;
  const ControlOutput& Step(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd,
                            const std::vector<int>& engaged);
};

void BindModel(pybind11::module_& m);        // Model, ChainDescription, OperationalCoordinates
void BindControl(pybind11::module_& m);      // ControlStep, references, the laws
void BindAdaptive(pybind11::module_& m);     // AdaptiveController
void BindExperiments(pybind11::module_& m);  // run, Result, fit, ConfigError

}  // namespace passivearm::python
