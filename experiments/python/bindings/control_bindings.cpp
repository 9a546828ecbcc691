// The control layer for Python: the operational law of eq. 13-15 on its own, its options as
// keyword arguments (the config keys of FeedbackOptions and the law's own), stepped with an
// explicit desired trajectory, so that a user brings her reference, simulator or robot.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <set>

#include "bindings.hpp"
#include "passivearm/control/operational_controller.hpp"

namespace py = pybind11;

namespace passivearm::python {

namespace {

// Options from keyword arguments through the options' own Serialize (the config's key names);
// a key that no field takes is an error naming the keys there are.
class KwargsArchive {
 public:
  explicit KwargsArchive(const py::dict& kwargs) : kwargs_(kwargs) {}
  template <typename T>
  void Visit(const char* name, T* field) {
    known_.insert(name);
    if (kwargs_.contains(name)) {
      try {
        *field = kwargs_[name].template cast<T>();
      } catch (const py::cast_error&) {
        throw InvalidInput(name, std::string("expected a value of the option's type, got ") +
                                     py::str(kwargs_[name]).cast<std::string>());
      }
    }
  }
  void Take(const char* name) { known_.insert(name); }
  void RefuseUnknown() const {
    std::string names;
    for (const auto& k : known_) names += (names.empty() ? "" : ", ") + k;
    for (const auto& item : kwargs_) {
      const std::string key = py::str(item.first);
      if (!known_.count(key)) ThrowExpected(key, "one of the options (" + names + ")", key);
    }
  }

 private:
  const py::dict& kwargs_;
  std::set<std::string> known_;
};

struct PyOperationalController {
  Model model;
  std::unique_ptr<OperationalController> law;
  Vector q, qd, y, yd, ydd;
};

Vector SizedVector(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* name,
                   const char* what) {
  Require(v.size() == n, name, std::to_string(n) + " values (" + what + ")",
          std::to_string(v.size()));
  return Vector(v);
}

}  // namespace

void BindControl(py::module_& m) {
  py::class_<PyOperationalController>(m, "OperationalController", R"doc(
The operational law (eq. 13-15): active-joint torques that make the controlled coordinates
follow y_d through the coupling, with PID feedback. Keyword options are the config's
(docs/config.md): pole, kp, kv, ki, integral_limit, torque_limit, max_joint_acceleration,
divergence_factor, singularity_threshold, kinematic_threshold. coordinates: "cartesian" or
"joint_angles". compute(q, qd, y_d, yd_d, ydd_d, dt) returns the law's ControlStep, overwritten
by the next call.
)doc")
      .def(py::init([](const Model& model, const std::vector<std::string>& controlled,
                       const std::string& coordinates, const py::kwargs& kwargs) {
             Require(coordinates == "cartesian" || coordinates == "joint_angles", "coordinates",
                     "cartesian or joint_angles", coordinates);
             const OperationalCoordinates coords = coordinates == "cartesian"
                                                       ? OperationalCoordinates::Cartesian(model)
                                                       : OperationalCoordinates::JointAngles(model);
             OperationalController::Options o;
             o.controlled = controlled;
             KwargsArchive a(kwargs);
             o.Serialize(&a);
             a.Visit("singularity_threshold", &o.singularity_threshold);
             a.Visit("kinematic_threshold", &o.kinematic_threshold);
             a.RefuseUnknown();
             o.Validate(model, coords);
             auto c = std::make_unique<PyOperationalController>();
             c->model = model;
             c->law = std::make_unique<OperationalController>(c->model, coords, o, nullptr);
             return c;
           }),
           py::arg("model"), py::arg("controlled") = std::vector<std::string>{"y"},
           py::arg("coordinates") = "cartesian")
      .def_property_readonly("controlled",
                             [](const PyOperationalController& c) {
                               const IndexList& k = c.law->controlled();
                               return std::vector<int>(k.begin(), k.end());
                             })
      .def_property_readonly("compensating",
                             [](const PyOperationalController& c) {
                               const IndexList& k = c.law->compensating();
                               return std::vector<int>(k.begin(), k.end());
                             })
      .def(
          "compute",
          [](PyOperationalController& c, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& qd,
             const Eigen::Ref<const Eigen::VectorXd>& y_d,
             const Eigen::Ref<const Eigen::VectorXd>& yd_d,
             const Eigen::Ref<const Eigen::VectorXd>& ydd_d, double dt) -> const ControlOutput& {
            const int n = c.model.dof(), r = static_cast<int>(c.law->controlled().size());
            c.q = SizedVector(q, n, "q", "one per joint");
            c.qd = SizedVector(qd, n, "qd", "one per joint");
            c.y = SizedVector(y_d, r, "y_d", "one per controlled coordinate");
            c.yd = SizedVector(yd_d, r, "yd_d", "one per controlled coordinate");
            c.ydd = SizedVector(ydd_d, r, "ydd_d", "one per controlled coordinate");
            Require(dt >= 0.0, "dt", "a step >= 0 s", std::to_string(dt));
            return c.law->Compute(c.q, c.qd, c.y, c.yd, c.ydd, dt);
          },
          py::arg("q"), py::arg("qd"), py::arg("y_d"), py::arg("yd_d"), py::arg("ydd_d"),
          py::arg("dt"), py::return_value_policy::reference_internal)
      .def("reset", [](PyOperationalController& c) { c.law->Reset(); });
}

}  // namespace passivearm::python
