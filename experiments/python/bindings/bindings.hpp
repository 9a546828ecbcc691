// The pieces of the Python module (_passivearm), one binder per layer.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include "passivearm/model/types.hpp"

namespace passivearm::python {

// A numpy vector as a joint vector of size n; ValueError naming `name` otherwise.
Vector JointVector(const Eigen::VectorXd& v, int n, const char* name);

void BindModel(pybind11::module_& m);        // Model, OperationalCoordinates
void BindControl(pybind11::module_& m);      // OperationalController
void BindExperiments(pybind11::module_& m);  // run, Result, fit, ConfigError

}  // namespace passivearm::python
