// _passivearm: the C++ library for Python (the package `passivearm` wraps it).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "passivearm/experiments/runner.hpp"

PYBIND11_MODULE(_passivearm, m) {
  m.doc() = "passivearm: manipulators with passive joints (Arai & Tachi 1991 and beyond)";
  m.attr("__version__") = passivearm::experiments::Version();
  passivearm::python::BindModel(m);
  passivearm::python::BindControl(m);
  passivearm::python::BindAdaptive(m);
  passivearm::python::BindExperiments(m);
}
