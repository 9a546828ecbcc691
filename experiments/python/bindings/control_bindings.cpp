// The control layer for Python: the tracking laws (operational, joint-space, brake-engaged) on
// their own, their options as keyword arguments (the config keys of FeedbackOptions and the
// law's own), stepped with an explicit desired trajectory, so that a user brings her reference,
// simulator or robot.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <set>

#include "bindings.hpp"
#include "passivearm/control/brake_engaged_controller.hpp"
#include "passivearm/control/joint_space_controller.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/control/point_to_point.hpp"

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

// A tracking law with its own model and the buffers its bounded vectors need.
struct PyLaw {
  Model model;
  std::unique_ptr<TrackingController> law;
  int r = 0;
  std::vector<int> controlled, compensating;
  Vector q, qd, y, yd, ydd;
};

Vector SizedVector(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* name,
                   const char* what) {
  Require(v.size() == n, name, std::to_string(n) + " values (" + what + ")",
          std::to_string(v.size()));
  return Vector(v);
}

OperationalCoordinates CoordinatesNamed(const Model& model, const std::string& name) {
  Require(name == "cartesian" || name == "joint_angles", "coordinates", "cartesian or joint_angles",
          name);
  return name == "cartesian" ? OperationalCoordinates::Cartesian(model)
                             : OperationalCoordinates::JointAngles(model);
}

std::vector<int> Indices(const IndexList& k) { return std::vector<int>(k.begin(), k.end()); }

// The point-to-point plan (paper §2.2) with its model and measurement buffers.
struct PointToPointLaw {
  Model model;
  std::unique_ptr<PointToPointController> law;
  Vector q, qd;
};

std::vector<int> JointsIn(JointMask mask, int n) {
  std::vector<int> out;
  for (int j = 0; j < n; ++j) {
    if ((mask >> j) & 1u) out.push_back(j);
  }
  return out;
}

// One Python class per law needs one C++ type per law.
struct OperationalLaw : PyLaw {};
struct JointSpaceLaw : PyLaw {};
struct BrakeEngagedLaw : PyLaw {};

// compute(), reset(), controlled, compensating: the same for every tracking law.
template <typename Law>
void DefineTracking(py::class_<Law>& c) {
  c.def_property_readonly("controlled", [](const Law& l) { return l.controlled; })
      .def_property_readonly("compensating", [](const Law& l) { return l.compensating; })
      .def(
          "compute",
          [](Law& l, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& qd,
             const Eigen::Ref<const Eigen::VectorXd>& y_d,
             const Eigen::Ref<const Eigen::VectorXd>& yd_d,
             const Eigen::Ref<const Eigen::VectorXd>& ydd_d, double dt) -> const ControlOutput& {
            const int n = l.model.dof();
            l.q = SizedVector(q, n, "q", "one per joint");
            l.qd = SizedVector(qd, n, "qd", "one per joint");
            l.y = SizedVector(y_d, l.r, "y_d", "one per controlled coordinate");
            l.yd = SizedVector(yd_d, l.r, "yd_d", "one per controlled coordinate");
            l.ydd = SizedVector(ydd_d, l.r, "ydd_d", "one per controlled coordinate");
            Require(dt >= 0.0, "dt", "a step >= 0 s", std::to_string(dt));
            return l.law->Compute(l.q, l.qd, l.y, l.yd, l.ydd, dt);
          },
          py::arg("q"), py::arg("qd"), py::arg("y_d"), py::arg("yd_d"), py::arg("ydd_d"),
          py::arg("dt"), py::return_value_policy::reference_internal,
          "One step towards y_d, yd_d, ydd_d (one per controlled coordinate); dt advances the "
          "integral. The ControlStep is the law's own, overwritten by the next call.")
      .def("reset", [](Law& l) { l.law->Reset(); });
}

}  // namespace

void BindControl(py::module_& m) {
  py::class_<OperationalLaw> operational(m, "OperationalController", R"doc(
The operational law (eq. 13-15): active-joint torques that make the controlled coordinates
follow y_d through the coupling, with PID feedback. Keyword options are the config's
(docs/config.md): pole, kp, kv, ki, integral_limit, torque_limit, max_joint_acceleration,
divergence_factor, singularity_threshold, kinematic_threshold. coordinates: "cartesian" or
"joint_angles".
)doc");
  operational.def(py::init([](const Model& model, const std::vector<std::string>& controlled,
                              const std::string& coordinates, const py::kwargs& kwargs) {
                    const OperationalCoordinates coords = CoordinatesNamed(model, coordinates);
                    OperationalController::Options o;
                    o.controlled = controlled;
                    KwargsArchive a(kwargs);
                    o.Serialize(&a);
                    a.Visit("singularity_threshold", &o.singularity_threshold);
                    a.Visit("kinematic_threshold", &o.kinematic_threshold);
                    a.RefuseUnknown();
                    o.Validate(model, coords);
                    auto l = std::make_unique<OperationalLaw>();
                    l->model = model;
                    auto law =
                        std::make_unique<OperationalController>(l->model, coords, o, nullptr);
                    l->controlled = Indices(law->controlled());
                    l->compensating = Indices(law->compensating());
                    l->r = static_cast<int>(l->controlled.size());
                    l->law = std::move(law);
                    return l;
                  }),
                  py::arg("model"), py::arg("controlled") = std::vector<std::string>{"y"},
                  py::arg("coordinates") = "cartesian");
  DefineTracking(operational);

  py::class_<JointSpaceLaw> joint_space(m, "JointSpaceController", R"doc(
The joint-space law (eq. 5-7): the joints psi (default: the free passive joints, plus active
ones to make r) follow psi_d through the coupling. Options: psi (joint names), locked (passive
joints held by their brakes), singularity_threshold and the feedback keys of
OperationalController.
)doc");
  joint_space.def(py::init([](const Model& model, const std::vector<std::string>& psi,
                              const std::vector<int>& locked, const py::kwargs& kwargs) {
                    JointSpaceController::Options o;
                    o.psi = psi;
                    for (int j : locked) {
                      Require(j >= 0 && j < model.dof(), "locked",
                              "joint indices in 0.." + std::to_string(model.dof() - 1),
                              std::to_string(j));
                      o.locked |= JointMask{1} << j;
                    }
                    KwargsArchive a(kwargs);
                    o.Serialize(&a);
                    a.Visit("singularity_threshold", &o.singularity_threshold);
                    a.RefuseUnknown();
                    o.Validate(model);
                    auto l = std::make_unique<JointSpaceLaw>();
                    l->model = model;
                    auto law = std::make_unique<JointSpaceController>(l->model, o, nullptr);
                    l->controlled = Indices(law->psi());
                    l->r = static_cast<int>(l->controlled.size());
                    l->law = std::move(law);
                    return l;
                  }),
                  py::arg("model"), py::arg("psi") = std::vector<std::string>{},
                  py::arg("locked") = std::vector<int>{});
  DefineTracking(joint_space);

  py::class_<BrakeEngagedLaw> braked(m, "BrakeEngagedController", R"doc(
Computed torque on the arm with every passive joint braked: the controlled coordinates (default
the active joint angles) follow y_d by the active joints alone. Options: kinematic_threshold and
the feedback keys of OperationalController.
)doc");
  braked.def(py::init([](const Model& model, const std::vector<std::string>& controlled,
                         const std::string& coordinates, const py::kwargs& kwargs) {
               const OperationalCoordinates coords = CoordinatesNamed(model, coordinates);
               BrakeEngagedController::Options o;
               o.controlled = controlled;
               KwargsArchive a(kwargs);
               o.Serialize(&a);
               a.Visit("kinematic_threshold", &o.kinematic_threshold);
               a.RefuseUnknown();
               o.Validate(model, coords);
               auto l = std::make_unique<BrakeEngagedLaw>();
               l->model = model;
               const std::vector<std::string> names = o.ResolvedControlled(model);
               const std::vector<std::string> all = coords.Names();
               for (const std::string& name : names) {
                 l->controlled.push_back(
                     static_cast<int>(std::find(all.begin(), all.end(), name) - all.begin()));
               }
               l->r = static_cast<int>(names.size());
               l->law = std::make_unique<BrakeEngagedController>(l->model, coords, o, nullptr);
               return l;
             }),
             py::arg("model"), py::arg("controlled") = std::vector<std::string>{},
             py::arg("coordinates") = "joint_angles");
  DefineTracking(braked);

  py::class_<PointToPointLaw>(m, "PointToPointController", R"doc(
Point-to-point control with brakes (paper §2.2, Fig. 2): (i) brakes on, the active joints
accelerate; (ii) brakes off, the passive joints go to their goal through the coupling; (iii)
brakes on, the active joints go to theirs. q0: the start, goal: the joint angles to reach.
Options as the config's controller section: accelerate_time, start_velocity, passive_time,
active_time, sequential, settle_fraction, singularity_threshold and the feedback keys. Each
sample: engage brakes_at(t), then step(t, q, qd, engaged).
)doc")
      .def(py::init([](const Model& model, const Eigen::VectorXd& q0, const py::kwargs& kwargs) {
             PointToPointController::Options o;
             KwargsArchive a(kwargs);
             o.Serialize(&a);
             a.Visit("goal", &o.goal);
             a.Visit("accelerate_time", &o.accelerate_time);
             a.Visit("start_velocity", &o.start_velocity);
             a.Visit("passive_time", &o.passive_time);
             a.Visit("active_time", &o.active_time);
             a.Visit("sequential", &o.sequential);
             a.Visit("settle_fraction", &o.settle_fraction);
             a.Visit("singularity_threshold", &o.singularity_threshold);
             a.RefuseUnknown();
             o.Validate(model);
             auto l = std::make_unique<PointToPointLaw>();
             l->model = model;
             l->law = std::make_unique<PointToPointController>(l->model, o,
                                                               JointVector(q0, model.dof(), "q0"));
             return l;
           }),
           py::arg("model"), py::arg("q0"))
      .def_property_readonly("end_time", [](const PointToPointLaw& l) { return l.law->end_time(); })
      .def(
          "brakes_at",
          [](const PointToPointLaw& l, double t) {
            return JointsIn(l.law->brake_schedule().EngagedAt(t), l.model.dof());
          },
          py::arg("t"))
      .def(
          "period_at", [](const PointToPointLaw& l, double t) { return l.law->PeriodAt(t); },
          py::arg("t"))
      .def(
          "desired_at",
          [](const PointToPointLaw& l, double t) {
            Vector q;
            l.law->DesiredAt(t, q);
            return Eigen::VectorXd(q);
          },
          py::arg("t"))
      .def(
          "step",
          [](PointToPointLaw& l, double t, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& qd,
             const std::vector<int>& engaged) -> const ControlOutput& {
            const int n = l.model.dof();
            l.q = SizedVector(q, n, "q", "one per joint");
            l.qd = SizedVector(qd, n, "qd", "one per joint");
            JointMask mask = 0;
            for (int j : engaged) {
              Require(j >= 0 && j < n, "engaged", "joint indices in 0.." + std::to_string(n - 1),
                      std::to_string(j));
              mask |= JointMask{1} << j;
            }
            return l.law->Step(t, l.q, l.qd, mask);
          },
          py::arg("t"), py::arg("q"), py::arg("qd"), py::arg("engaged"),
          py::return_value_policy::reference_internal)
      .def("reset", [](PointToPointLaw& l) { l.law->Reset(); });
}

}  // namespace passivearm::python
