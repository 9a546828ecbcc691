// The control layer for Python: references (profiles), the laws (operational, joint-space,
// brake-engaged, point-to-point, singularity guard), their options as keyword arguments (the
// config keys of FeedbackOptions and the law's own), stepped with step(t, q, qd, engaged) on
// the reference they were built with, or by compute() with an explicit desired trajectory, so
// that a user brings her simulator or robot.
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
#include "passivearm/control/singularity_guard.hpp"

namespace py = pybind11;

namespace passivearm::python {

const ControlOutput& BoundLaw::Step(double t, const Eigen::Ref<const Eigen::VectorXd>& q_in,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd_in,
                                    const std::vector<int>& engaged) {
  const int n = model.dof();
  q = SizedVector(q_in, n, "q", "one per joint");
  qd = SizedVector(qd_in, n, "qd", "one per joint");
  return controller->Step(t, q, qd, MaskOf(engaged, n, "engaged"));
}

Vector SizedVector(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* name,
                   const char* what) {
  Require(v.size() == n, name, std::to_string(n) + " values (" + what + ")",
          std::to_string(v.size()));
  return Vector(v);
}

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
  // The policy by its config name (stop, switch, brake).
  void Visit(const char* name, SingularityGuard::Policy* field) {
    std::string text;
    Visit(name, &text);
    if (kwargs_.contains(name)) *field = ParseSingularityPolicy(text, name);
  }
  // The algorithm by its config name (dense, recursive).
  void Visit(const char* name, OperationalAlgorithm* field) {
    std::string text;
    Visit(name, &text);
    if (kwargs_.contains(name)) *field = ParseName<OperationalAlgorithm>(text, name);
  }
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

// `o` from the keywords: the keys its own Serialize names, then those `more` visits on the same
// archive; any other keyword is refused, naming the keys there are.
template <typename Options, typename More>
void ReadKeywords(const py::dict& kwargs, Options& o, More&& more) {
  KwargsArchive a(kwargs);
  o.Serialize(&a);
  more(a);
  a.RefuseUnknown();
}

// A tracking law: compute() with an explicit y_d, or step() on its reference.
struct TrackingLaw : BoundLaw {
  TrackingController* tracking = nullptr;
  int r = 0;
  Vector y, yd, ydd;
  // Takes the law (whose constructor checked the reference's size); `ref` may be null.
  void Own(std::unique_ptr<TrackingController> law, std::shared_ptr<const Reference> ref) {
    reference = std::move(ref);
    tracking = law.get();
    model_based = law.get();
    controller = std::move(law);
  }
};

OperationalCoordinates CoordinatesNamed(const Model& model, const std::string& name) {
  Require(name == "cartesian" || name == "joint_angles", "coordinates", "cartesian or joint_angles",
          name);
  return name == "cartesian" ? OperationalCoordinates::Cartesian(model)
                             : OperationalCoordinates::JointAngles(model);
}

std::vector<int> Indices(const IndexList& k) { return std::vector<int>(k.begin(), k.end()); }

// One Python class per law needs one C++ type per law.
struct OperationalLaw : TrackingLaw {};
struct JointSpaceLaw : TrackingLaw {};
struct BrakeEngagedLaw : TrackingLaw {};
struct PointToPointLaw : BoundLaw {
  PointToPointController* plan = nullptr;
};
struct GuardLaw : BoundLaw {
  SingularityGuard* guard = nullptr;
};

// compute(), controlled, compensating: the same for every tracking law.
template <typename Law>
void DefineTracking(py::class_<Law, BoundLaw>& c) {
  c.def(
      "compute",
      [](Law& l, const Eigen::Ref<const Eigen::VectorXd>& q,
         const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& y_d,
         const Eigen::Ref<const Eigen::VectorXd>& yd_d,
         const Eigen::Ref<const Eigen::VectorXd>& ydd_d, double dt) -> const ControlOutput& {
        const int n = l.model.dof();
        l.q = SizedVector(q, n, "q", "one per joint");
        l.qd = SizedVector(qd, n, "qd", "one per joint");
        l.y = SizedVector(y_d, l.r, "y_d", "one per controlled coordinate");
        l.yd = SizedVector(yd_d, l.r, "yd_d", "one per controlled coordinate");
        l.ydd = SizedVector(ydd_d, l.r, "ydd_d", "one per controlled coordinate");
        Require(dt >= 0.0, "dt", "a step >= 0 s", dt);
        return l.tracking->Compute(l.q, l.qd, l.y, l.yd, l.ydd, dt);
      },
      py::arg("q"), py::arg("qd"), py::arg("y_d"), py::arg("yd_d"), py::arg("ydd_d"), py::arg("dt"),
      py::return_value_policy::reference_internal,
      "One step towards y_d, yd_d, ydd_d (one per controlled coordinate); dt advances the "
      "integral. The ControlStep is the law's own, overwritten by the next call.");
}

void BindReference(py::module_& m) {
  py::class_<ScalarProfile, std::shared_ptr<ScalarProfile>>(
      m, "Profile", "One coordinate's desired position, velocity and acceleration over time.")
      .def(
          "evaluate",
          [](const ScalarProfile& p, double t) {
            const ReferenceSample s = p.Evaluate(t);
            return py::make_tuple(s.position, s.velocity, s.acceleration);
          },
          py::arg("t"), "(position, velocity, acceleration) at t.");
  py::class_<StepProfile, ScalarProfile, std::shared_ptr<StepProfile>>(
      m, "StepProfile", "`initial` before t_step, `final` from t_step on.")
      .def(py::init<double, double, double>(), py::arg("initial"), py::arg("final"),
           py::arg("t_step"));
  py::class_<PiecewiseLinearProfile, ScalarProfile, std::shared_ptr<PiecewiseLinearProfile>>(
      m, "PiecewiseLinearProfile",
      "Linear through (times[k], values[k]), times strictly increasing; constant outside.")
      .def(py::init<std::vector<double>, std::vector<double>>(), py::arg("times"),
           py::arg("values"));
  py::class_<TrapezoidalProfile, ScalarProfile, std::shared_ptr<TrapezoidalProfile>>(
      m, "TrapezoidalProfile",
      "start to goal from t_start: constant acceleration to max_velocity, cruise, braking.")
      .def(py::init<double, double, double, double, double>(), py::arg("start"), py::arg("goal"),
           py::arg("t_start"), py::arg("max_velocity"), py::arg("max_acceleration"))
      .def_property_readonly("end_time", &TrapezoidalProfile::end_time);
  py::class_<PolynomialProfile, ScalarProfile, std::shared_ptr<PolynomialProfile>>(
      m, "PolynomialProfile",
      "Quintic from start to goal over [t_start, t_end], at rest at both ends.")
      .def(py::init<double, double, double, double>(), py::arg("start"), py::arg("goal"),
           py::arg("t_start"), py::arg("t_end"));
  py::class_<SinusoidProfile, ScalarProfile, std::shared_ptr<SinusoidProfile>>(
      m, "SinusoidProfile",
      "start + amplitude (1 - cos 2 pi frequency (t - t_start)) / 2 after t_start (from rest).")
      .def(py::init<double, double, double, double>(), py::arg("start"), py::arg("amplitude"),
           py::arg("frequency"), py::arg("t_start") = 0.0);
  py::class_<Reference, std::shared_ptr<Reference>>(
      m, "Reference", "One profile per controlled coordinate, in the law's order.")
      .def(py::init([](const std::vector<std::shared_ptr<ScalarProfile>>& profiles) {
             Require(!profiles.empty(), "profiles", "at least one profile", "none");
             return std::make_shared<Reference>(std::vector<std::shared_ptr<const ScalarProfile>>(
                 profiles.begin(), profiles.end()));
           }),
           py::arg("profiles"))
      .def_property_readonly("size", &Reference::size)
      .def(
          "evaluate",
          [](const Reference& ref, double t) {
            Vector p, v, a;
            ref.Evaluate(t, p, v, a);
            return py::make_tuple(Eigen::VectorXd(p), Eigen::VectorXd(v), Eigen::VectorXd(a));
          },
          py::arg("t"), "(positions, velocities, accelerations) at t, numpy arrays.");
}

}  // namespace

void BindControl(py::module_& m) {
  py::class_<ControlOutput>(m, "ControlStep", "One step of a law: torque, status and what it used.")
      .def_property_readonly("tau", [](const ControlOutput& o) { return Eigen::VectorXd(o.tau); })
      .def_property_readonly("status", [](const ControlOutput& o) { return ToString(o.status); })
      .def_property_readonly("ok",
                             [](const ControlOutput& o) { return o.status == ControlStatus::kOk; })
      .def_property_readonly("refusal",
                             [](const ControlOutput& o) { return std::string(o.refusal); })
      .def_property_readonly("error",
                             [](const ControlOutput& o) { return Eigen::VectorXd(o.error); })
      .def_property_readonly("command",
                             [](const ControlOutput& o) { return Eigen::VectorXd(o.command); })
      .def_property_readonly("reference",
                             [](const ControlOutput& o) { return Eigen::VectorXd(o.reference); })
      .def_property_readonly("coordinate",
                             [](const ControlOutput& o) {
                               return std::vector<int>(o.coordinate.begin(), o.coordinate.end());
                             })
      .def_property_readonly("coupling_measure",
                             [](const ControlOutput& o) { return o.singularity.coupling_measure; })
      .def_property_readonly("request_brakes",
                             [](const ControlOutput& o) { return o.request_brakes; });

  BindReference(m);

  py::class_<BoundLaw>(m, "Law", R"doc(
What every bound law shares: step(t, q, qd, engaged=[]) on the law's reference (the joints in
`engaged` braked this sample), reset(), the controlled coordinates and the model.
)doc")
      .def(
          "step",
          [](BoundLaw& l, double t, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& qd,
             const std::vector<int>& engaged) -> const ControlOutput& {
            Require(l.controller && (l.reference || !l.needs_reference), "reference",
                    "a Reference given to the constructor (or use compute() with y_d)", "none");
            return l.Step(t, q, qd, engaged);
          },
          py::arg("t"), py::arg("q"), py::arg("qd"), py::arg("engaged") = std::vector<int>{},
          py::return_value_policy::reference_internal,
          "One sample at time t from the measured q, qd: the ControlStep is the law's own, "
          "overwritten by the next step (copy its tau to keep it).")
      .def("reset", [](BoundLaw& l) { l.controller->Reset(); })
      .def_property_readonly("controlled", [](const BoundLaw& l) { return l.controlled; })
      .def_property_readonly("compensating", [](const BoundLaw& l) { return l.compensating; })
      .def_property_readonly("model", [](const BoundLaw& l) { return l.model; });

  py::class_<OperationalLaw, BoundLaw> operational(m, "OperationalController", R"doc(
The operational law (eq. 13-15): active-joint torques that make the controlled coordinates
follow y_d through the coupling, with PID feedback. Keyword options are the config's
(docs/config.md): algorithm ("dense" or "recursive"), pole, kp, kv, ki, integral_limit,
torque_limit, max_joint_acceleration, divergence_factor, singularity_threshold,
kinematic_threshold. coordinates: "cartesian" or
"joint_angles"; reference: a Reference for step() (none: compute() only).
)doc");
  operational.def(
      py::init([](const Model& model, const std::vector<std::string>& controlled,
                  const std::string& coordinates, const std::shared_ptr<Reference>& reference,
                  const py::kwargs& kwargs) {
        const OperationalCoordinates coords = CoordinatesNamed(model, coordinates);
        OperationalController::Options o;
        o.controlled = controlled;
        ReadKeywords(kwargs, o, [&](KwargsArchive& a) {
          a.Visit("algorithm", &o.algorithm);
          a.Visit("singularity_threshold", &o.singularity_threshold);
          a.Visit("kinematic_threshold", &o.kinematic_threshold);
        });
        o.Validate(model, coords);
        auto l = std::make_unique<OperationalLaw>();
        l->model = model;
        auto law = std::make_unique<OperationalController>(model, coords, o, reference);
        l->controlled = Indices(law->controlled());
        l->compensating = Indices(law->compensating());
        l->r = static_cast<int>(l->controlled.size());
        l->Own(std::move(law), reference);
        return l;
      }),
      py::arg("model"), py::arg("controlled") = std::vector<std::string>{"y"},
      py::arg("coordinates") = "cartesian", py::arg("reference") = nullptr);
  DefineTracking(operational);

  py::class_<JointSpaceLaw, BoundLaw> joint_space(m, "JointSpaceController", R"doc(
The joint-space law (eq. 5-7): the joints psi (default: the free passive joints, plus active
ones to make r) follow psi_d through the coupling. Options: psi (joint names), locked (passive
joints held by their brakes), reference, singularity_threshold and the feedback keys of
OperationalController.
)doc");
  joint_space.def(
      py::init([](const Model& model, const std::vector<std::string>& psi,
                  const std::vector<int>& locked, const std::shared_ptr<Reference>& reference,
                  const py::kwargs& kwargs) {
        JointSpaceController::Options o;
        o.psi = psi;
        o.locked = MaskOf(locked, model.dof(), "locked");
        ReadKeywords(kwargs, o, [&](KwargsArchive& a) {
          a.Visit("singularity_threshold", &o.singularity_threshold);
        });
        o.Validate(model);
        auto l = std::make_unique<JointSpaceLaw>();
        l->model = model;
        auto law = std::make_unique<JointSpaceController>(model, o, reference);
        l->controlled = Indices(law->psi());
        l->r = static_cast<int>(l->controlled.size());
        l->Own(std::move(law), reference);
        return l;
      }),
      py::arg("model"), py::arg("psi") = std::vector<std::string>{},
      py::arg("locked") = std::vector<int>{}, py::arg("reference") = nullptr);
  DefineTracking(joint_space);

  py::class_<BrakeEngagedLaw, BoundLaw> braked(m, "BrakeEngagedController", R"doc(
Computed torque on the arm with every passive joint braked: the controlled coordinates (default
the active joint angles) follow y_d by the active joints alone. Options: reference,
kinematic_threshold and the feedback keys of OperationalController.
)doc");
  braked.def(py::init([](const Model& model, const std::vector<std::string>& controlled,
                         const std::string& coordinates,
                         const std::shared_ptr<Reference>& reference, const py::kwargs& kwargs) {
               const OperationalCoordinates coords = CoordinatesNamed(model, coordinates);
               BrakeEngagedController::Options o;
               o.controlled = controlled;
               ReadKeywords(kwargs, o, [&](KwargsArchive& a) {
                 a.Visit("kinematic_threshold", &o.kinematic_threshold);
               });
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
               l->Own(std::make_unique<BrakeEngagedController>(model, coords, o, reference),
                      reference);
               return l;
             }),
             py::arg("model"), py::arg("controlled") = std::vector<std::string>{},
             py::arg("coordinates") = "joint_angles", py::arg("reference") = nullptr);
  DefineTracking(braked);

  py::class_<GuardLaw, BoundLaw>(m, "SingularityGuard", R"doc(
The operational law made to survive dynamic singularities: below act_threshold of the coupling
measure it acts by singularity_policy: "stop" (the law refuses at its own threshold), "switch"
(control the alternate coordinates, bumpless, back once the measure exceeds return_threshold)
or "brake" (request every brake and hold the active joints). Options as the config's
controller section: singularity_policy, alternate, act_threshold, return_threshold,
replan_time, singularity_threshold, kinematic_threshold and the feedback keys. The reference is
required (the guard re-plans from it).
)doc")
      .def(py::init([](const Model& model, const std::shared_ptr<Reference>& reference,
                       const std::vector<std::string>& controlled, const std::string& coordinates,
                       const py::kwargs& kwargs) {
             Require(reference != nullptr, "reference", "a Reference", "none");
             const OperationalCoordinates coords = CoordinatesNamed(model, coordinates);
             OperationalController::Options o;
             o.controlled = controlled;
             SingularityGuard::Options g;
             ReadKeywords(kwargs, o, [&](KwargsArchive& a) {
               g.Serialize(&a);
               a.Visit("singularity_threshold", &o.singularity_threshold);
               a.Visit("kinematic_threshold", &o.kinematic_threshold);
             });
             o.Validate(model, coords);
             g.Validate();
             auto l = std::make_unique<GuardLaw>();
             l->model = model;
             const IndexList k =
                 CoordinateIndices(coords, controlled, model.num_active(), "controlled");
             l->controlled = Indices(k);
             for (int c = 0; c < model.dof(); ++c) {
               if (std::find(l->controlled.begin(), l->controlled.end(), c) == l->controlled.end())
                 l->compensating.push_back(c);
             }
             auto law = std::make_shared<SingularityGuard>(model, coords, o, reference, g);
             l->guard = law.get();
             l->model_based = law.get();
             l->controller = std::move(law);
             l->reference = reference;
             return l;
           }),
           py::arg("model"), py::arg("reference"),
           py::arg("controlled") = std::vector<std::string>{"y"},
           py::arg("coordinates") = "cartesian")
      .def_property_readonly("switches", [](const GuardLaw& l) { return l.guard->switches(); })
      .def_property_readonly("holding", [](const GuardLaw& l) { return l.guard->holding(); });

  py::class_<PointToPointLaw, BoundLaw>(m, "PointToPointController", R"doc(
Point-to-point control with brakes (paper §2.2, Fig. 2): (i) brakes on, the active joints
accelerate; (ii) brakes off, the passive joints go to their goal through the coupling; (iii)
brakes on, the active joints go to theirs. q0: the start, goal: the joint angles to reach.
Options as the config's controller section: accelerate_time, start_velocity, passive_time,
active_time, sequential, settle_fraction, singularity_threshold and the feedback keys. Each
sample: engage brakes_at(t), then step(t, q, qd, engaged).
)doc")
      .def(py::init([](const Model& model, const Eigen::VectorXd& q0, const py::kwargs& kwargs) {
             PointToPointController::Options o;
             ReadKeywords(kwargs, o, [&](KwargsArchive& a) {
               a.Visit("goal", &o.goal);
               a.Visit("accelerate_time", &o.accelerate_time);
               a.Visit("start_velocity", &o.start_velocity);
               a.Visit("passive_time", &o.passive_time);
               a.Visit("active_time", &o.active_time);
               a.Visit("sequential", &o.sequential);
               a.Visit("settle_fraction", &o.settle_fraction);
               a.Visit("singularity_threshold", &o.singularity_threshold);
             });
             o.Validate(model);
             auto l = std::make_unique<PointToPointLaw>();
             l->model = model;
             l->needs_reference = false;
             auto law = std::make_shared<PointToPointController>(
                 model, o, JointVector(q0, model.dof(), "q0"));
             l->plan = law.get();
             l->controller = std::move(law);
             return l;
           }),
           py::arg("model"), py::arg("q0"))
      .def_property_readonly("end_time",
                             [](const PointToPointLaw& l) { return l.plan->end_time(); })
      .def(
          "brakes_at",
          [](const PointToPointLaw& l, double t) {
            return JointsOf(l.plan->brake_schedule().EngagedAt(t), l.model.dof());
          },
          py::arg("t"))
      .def(
          "period_at", [](const PointToPointLaw& l, double t) { return l.plan->PeriodAt(t); },
          py::arg("t"))
      .def(
          "desired_at",
          [](const PointToPointLaw& l, double t) {
            Vector q;
            l.plan->DesiredAt(t, q);
            return Eigen::VectorXd(q);
          },
          py::arg("t"));
}

}  // namespace passivearm::python
