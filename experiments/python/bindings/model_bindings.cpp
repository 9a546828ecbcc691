// The model layer for Python: chain descriptions and presets, Model (structure + θ), the
// parametrisations of θ and the base parameters, the dynamics, regressor, operational coordinates
// and the singularity measures, numpy arrays in and out. Sizes are checked here, before anything
// reaches Eigen's bounded vectors (kMaxJoints), so a wrong shape is a ValueError, never an
// assertion.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "passivearm/model/base_parameters.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/named_enum.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/operational_coupling.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/regressor.hpp"

namespace py = pybind11;

namespace passivearm::python {

Vector JointVector(const Eigen::VectorXd& v, int n, const char* name) {
  Require(v.size() == n, name, std::to_string(n) + " values (one per joint)",
          std::to_string(v.size()));
  return Vector(v);
}

JointMask MaskOf(const std::vector<int>& joints, int n, const char* name) {
  JointMask mask = 0;
  for (int j : joints) {
    Require(j >= 0 && j < n, name, "joint indices in 0.." + std::to_string(n - 1),
            std::to_string(j));
    mask |= JointMask{1} << j;
  }
  return mask;
}

std::vector<int> JointsOf(JointMask mask, int n) {
  std::vector<int> out;
  for (int j = 0; j < n; ++j) {
    if ((mask >> j) & 1u) out.push_back(j);
  }
  return out;
}

namespace {

// Cartesian or joint-angle coordinates of a model, kept with their own copy of the model.
struct Coordinates {
  Model model;
  OperationalCoordinates coordinates;
};

}  // namespace

void BindDescriptions(py::module_& m) {
  py::class_<LinkDescription>(m, "LinkDescription", R"doc(
One link: mass (kg), length (m, joint to joint or to the tip), com_along / com_across (m, in
the link frame; None along: halfway), inertia_com (kg m^2 about the centre of mass; None: a
uniform rod).
)doc")
      .def(py::init([](double mass, double length, std::optional<double> com_along,
                       double com_across, std::optional<double> inertia_com) {
             LinkDescription l;
             l.mass = mass;
             l.length = length;
             l.com_along = com_along;
             l.com_across = com_across;
             l.inertia_com = inertia_com;
             return l;
           }),
           py::arg("mass") = LinkDescription{}.mass, py::arg("length") = LinkDescription{}.length,
           py::arg("com_along") = std::nullopt, py::arg("com_across") = 0.0,
           py::arg("inertia_com") = std::nullopt)
      .def_readwrite("mass", &LinkDescription::mass)
      .def_readwrite("length", &LinkDescription::length)
      .def_readwrite("com_along", &LinkDescription::com_along)
      .def_readwrite("com_across", &LinkDescription::com_across)
      .def_readwrite("inertia_com", &LinkDescription::inertia_com);
  py::class_<StictionDescription>(m, "StictionDescription", R"doc(
Friction that sticks on the simulated joint (docs/config.md): static_torque F_s (N m, >= the
joint's coulomb), stribeck_velocity (rad/s), stiffness sigma0 (N m/rad) and damping sigma1
(N m s/rad) of LuGre's bristles, model "lugre" or "switching" (the stick/slip machine, whose
events CVODE locates; stiffness and damping unused).
)doc")
      .def(py::init([](double static_torque, double stribeck_velocity, double stiffness,
                       double damping, const std::string& model) {
             StictionDescription st{static_torque, stribeck_velocity, stiffness, damping};
             st.model = ParseName<StictionModel>(model, "model");
             return st;
           }),
           py::arg("static_torque"), py::arg("stribeck_velocity") = 0.01,
           py::arg("stiffness") = 1e4, py::arg("damping") = 0.0, py::arg("model") = "lugre")
      .def_readwrite("static_torque", &StictionDescription::static_torque)
      .def_readwrite("stribeck_velocity", &StictionDescription::stribeck_velocity)
      .def_readwrite("stiffness", &StictionDescription::stiffness)
      .def_readwrite("damping", &StictionDescription::damping)
      .def_property(
          "model", [](const StictionDescription& st) { return NameOf(st.model); },
          [](StictionDescription& st, const std::string& name) {
            st.model = ParseName<StictionModel>(name, "model");
          });
  py::class_<JointDescription>(m, "JointDescription", R"doc(
One joint: active (False: passive, with a brake and an encoder), rotor_inertia J_M (kg m^2),
viscous D (N m s/rad), coulomb C (N m), stiction (None, or a StictionDescription: the plant's
joint sticks).
)doc")
      .def(py::init([](bool active, double rotor_inertia, double viscous, double coulomb,
                       std::optional<StictionDescription> stiction) {
             return JointDescription{active, rotor_inertia, viscous, coulomb, stiction};
           }),
           py::arg("active") = true, py::arg("rotor_inertia") = 0.0, py::arg("viscous") = 0.0,
           py::arg("coulomb") = 0.0, py::arg("stiction") = std::nullopt)
      .def_readwrite("stiction", &JointDescription::stiction)
      .def_readwrite("active", &JointDescription::active)
      .def_readwrite("rotor_inertia", &JointDescription::rotor_inertia)
      .def_readwrite("viscous", &JointDescription::viscous)
      .def_readwrite("coulomb", &JointDescription::coulomb);
  py::class_<ChainDescription>(m, "ChainDescription", R"doc(
A planar chain as plain data: links and joints (lists; assign a whole list to change one),
tip_mass (kg), gravity (m/s^2, in the base plane), coulomb_smoothing_velocity (rad/s),
coulomb_shape ("tanh" or "atan"). Model(description) validates it.
)doc")
      .def(py::init([](const std::vector<LinkDescription>& links,
                       const std::vector<JointDescription>& joints, double tip_mass,
                       const Eigen::Vector2d& gravity) {
             ChainDescription d;
             d.links = links;
             d.joints = joints;
             d.tip_mass = tip_mass;
             d.gravity = gravity;
             return d;
           }),
           py::arg("links"), py::arg("joints"), py::arg("tip_mass") = 0.0,
           py::arg("gravity") = Eigen::Vector2d::Zero())
      .def_readwrite("links", &ChainDescription::links)
      .def_readwrite("joints", &ChainDescription::joints)
      .def_readwrite("tip_mass", &ChainDescription::tip_mass)
      .def_property(
          "gravity", [](const ChainDescription& d) { return Eigen::Vector2d(d.gravity); },
          [](ChainDescription& d, const Eigen::Vector2d& g) { d.gravity = g; })
      .def_readwrite("coulomb_smoothing_velocity", &ChainDescription::coulomb_smoothing_velocity)
      .def_property(
          "coulomb_shape", [](const ChainDescription& d) { return NameOf(d.coulomb_shape); },
          [](ChainDescription& d, const std::string& name) {
            d.coulomb_shape = ParseName<CoulombShape>(name, "coulomb_shape");
          });
  m.def("paper_arm", &PaperArm, py::arg("tip_mass") = 0.0,
        "The description of Arai & Tachi's arm (Table 1): joint 1 active, 2 passive.");
  m.def("uniform_chain", &UniformChain, py::arg("active"), py::arg("mass") = 1.0,
        py::arg("length") = 0.3,
        "A horizontal chain of uniform rods; active[i] says whether joint i is actuated.");
}

void BindParameters(py::module_& m) {
  py::class_<Parametrization>(m, "Parametrization", R"doc(
A parametrisation of theta: theta = offset + to_standard @ pi. standard(dof) is theta itself
(7 per joint: m, mx, my, I, JM, D, C); rod(model) the paper's physical set of uniform rods
(m1.., JM1.., D1.., C1.., mt).
)doc")
      .def_static("standard", &StandardSet, py::arg("dof"))
      .def_static("rod", &RodStructuredSet, py::arg("model"))
      .def_readonly("name", &Parametrization::name)
      .def_readonly("names", &Parametrization::names)
      .def_readonly("to_standard", &Parametrization::to_standard)
      .def_readonly("offset", &Parametrization::offset)
      .def_property_readonly("size", &Parametrization::size)
      .def(
          "theta",
          [](const Parametrization& p, const Eigen::VectorXd& pi) {
            Require(pi.size() == p.size(), "pi", std::to_string(p.size()) + " entries", pi.size());
            return Eigen::VectorXd(p.ToStandard(pi));
          },
          py::arg("pi"), "theta of pi.")
      .def("of_theta", &ParametersOfTheta, py::arg("theta"),
           "pi of a theta the set expresses (ValueError otherwise).")
      .def("select", &SelectParameters, py::arg("values"), py::arg("free"),
           "The entries `free` free, the others fixed at `values` (a full pi).");

  py::class_<BaseParameterReport>(m, "BaseParameters", R"doc(
Which combinations of a parametrisation's entries the dynamics reveal: rank, combinations
(strings such as "JM1 + 0.03 m1"), terms (name, coefficient pairs), no_effect, dependent,
base_map (beta = base_map @ pi), null_space (rows named by names), condition_number.
)doc")
      .def_readonly("parametrization", &BaseParameterReport::parametrization)
      .def_readonly("rank", &BaseParameterReport::rank)
      .def_readonly("condition_number", &BaseParameterReport::condition_number)
      .def_property_readonly("combinations",
                             [](const BaseParameterReport& r) {
                               std::vector<std::string> out;
                               for (const BaseCombination& c : r.base) out.push_back(c.ToString());
                               return out;
                             })
      .def_property_readonly("terms",
                             [](const BaseParameterReport& r) {
                               std::vector<std::vector<std::pair<std::string, double>>> out;
                               for (const BaseCombination& c : r.base) out.push_back(c.terms);
                               return out;
                             })
      .def_readonly("no_effect", &BaseParameterReport::no_effect)
      .def_readonly("dependent", &BaseParameterReport::dependent)
      .def_readonly("names", &BaseParameterReport::names)
      .def_readonly("null_space", &BaseParameterReport::null_space)
      .def_readonly("base_map", &BaseParameterReport::base_map)
      .def("__str__", &BaseParameterReport::ToString);
  m.def(
      "base_parameters",
      [](const Model& model, const std::optional<Parametrization>& set, int samples,
         std::uint64_t seed) {
        BaseParameterOptions o;
        o.samples = samples;
        o.seed = seed;
        o.Validate();
        return ComputeBaseParameters(model, set ? *set : StandardSet(model.dof()), o);
      },
      py::arg("model"), py::arg("set") = std::nullopt,
      py::arg("samples") = BaseParameterOptions{}.samples,
      py::arg("seed") = BaseParameterOptions{}.seed,
      "The base parameters of `set` (default the standard set) from regressors stacked over "
      "random states.");
}

void BindModel(py::module_& m) {
  BindDescriptions(m);
  BindParameters(m);
  py::class_<Model>(m, "Model", R"doc(
The structure of a planar chain (links, active and passive joints, gravity) and its dynamic
parameters theta (7 per joint: m, m*cx, m*cy, I_zz about the joint, rotor inertia, viscous,
Coulomb). Immutable: with_theta() returns a copy. Angles are relative, rad; torques N m.
)doc")
      .def(py::init(&Model::FromDescription), py::arg("description"),
           py::arg("sequential_release") = false,
           "Validates the description (ValueError naming the field). sequential_release admits "
           "more passive joints than actuators (point to point, brakes released one at a time).")
      .def_static(
          "paper_arm", [](double tip_mass) { return Model::FromDescription(PaperArm(tip_mass)); },
          py::arg("tip_mass") = 0.0, "The arm of Arai & Tachi (1991): joint 1 active, 2 passive.")
      .def_property_readonly("dof", &Model::dof)
      .def_property_readonly("active_joints",
                             [](const Model& self) {
                               return std::vector<int>(self.active_joints().begin(),
                                                       self.active_joints().end());
                             })
      .def_property_readonly("passive_joints",
                             [](const Model& self) {
                               return std::vector<int>(self.passive_joints().begin(),
                                                       self.passive_joints().end());
                             })
      .def_property_readonly("lengths",
                             [](const Model& self) { return Eigen::VectorXd(self.lengths()); })
      .def_property_readonly("theta",
                             [](const Model& self) { return Eigen::VectorXd(self.theta()); })
      .def("with_theta", &Model::WithTheta, py::arg("theta"),
           "A copy with other standard parameters (7 per joint).")
      .def(
          "mass_matrix",
          [](const Model& self, const Eigen::VectorXd& q) {
            Matrix M;
            InertiaMatrix(self, JointVector(q, self.dof(), "q"), M);
            return Eigen::MatrixXd(M);
          },
          py::arg("q"), "M(q), n x n, symmetric positive definite.")
      .def(
          "bias",
          [](const Model& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
            Vector b;
            BiasForces(self, JointVector(q, self.dof(), "q"), JointVector(qd, self.dof(), "qd"), b);
            return Eigen::VectorXd(b);
          },
          py::arg("q"), py::arg("qd"), "b(q, qd): Coriolis, centrifugal, friction and gravity.")
      .def(
          "inverse_dynamics",
          [](const Model& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& qdd) {
            Vector tau;
            InverseDynamics(self, JointVector(q, self.dof(), "q"),
                            JointVector(qd, self.dof(), "qd"), JointVector(qdd, self.dof(), "qdd"),
                            tau);
            return Eigen::VectorXd(tau);
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), "tau = M(q) qdd + b(q, qd).")
      .def(
          "forward_dynamics",
          [](const Model& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& tau, const std::vector<int>& locked) {
            Vector qdd;
            ForwardDynamics(self, JointVector(q, self.dof(), "q"),
                            JointVector(qd, self.dof(), "qd"), JointVector(tau, self.dof(), "tau"),
                            MaskOf(locked, self.dof(), "locked"), qdd);
            return Eigen::VectorXd(qdd);
          },
          py::arg("q"), py::arg("qd"), py::arg("tau"), py::arg("locked") = std::vector<int>{},
          "qdd with the joints in `locked` held by their brakes (pass qd = 0 on them).")
      .def(
          "regressor",
          [](const Model& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& qdd) {
            RegressorMatrix Y;
            Regressor(self, JointVector(q, self.dof(), "q"), JointVector(qd, self.dof(), "qd"),
                      JointVector(qdd, self.dof(), "qdd"), Y);
            return Eigen::MatrixXd(Y);
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"),
          "Y(q, qd, qdd), n x 7n, with Y theta = inverse_dynamics(q, qd, qdd).")
      .def(
          "kinetic_energy",
          [](const Model& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
            return KineticEnergy(self, JointVector(q, self.dof(), "q"),
                                 JointVector(qd, self.dof(), "qd"));
          },
          py::arg("q"), py::arg("qd"));

  py::class_<Coordinates>(m, "OperationalCoordinates", R"doc(
Operational coordinates p = f(q) of a model: cartesian() (x, y, and theta beyond two links) or
joint_angles(); p, the Jacobian J = dp/dq and Jdot qd.
)doc")
      .def_static(
          "cartesian",
          [](const Model& model) {
            return Coordinates{model, OperationalCoordinates::Cartesian(model)};
          },
          py::arg("model"))
      .def_static(
          "joint_angles",
          [](const Model& model) {
            return Coordinates{model, OperationalCoordinates::JointAngles(model)};
          },
          py::arg("model"))
      .def_property_readonly("names",
                             [](const Coordinates& self) { return self.coordinates.Names(); })
      .def(
          "p",
          [](const Coordinates& self, const Eigen::VectorXd& q) {
            const int n = self.model.dof();
            Vector p;
            self.coordinates.Evaluate(JointVector(q, n, "q"), Vector::Zero(n), &p, nullptr,
                                      nullptr);
            return Eigen::VectorXd(p);
          },
          py::arg("q"))
      .def(
          "jacobian",
          [](const Coordinates& self, const Eigen::VectorXd& q) {
            const int n = self.model.dof();
            Matrix J;
            self.coordinates.Evaluate(JointVector(q, n, "q"), Vector::Zero(n), nullptr, &J,
                                      nullptr);
            return Eigen::MatrixXd(J);
          },
          py::arg("q"))
      .def(
          "jdot_qd",
          [](const Coordinates& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
            const int n = self.model.dof();
            Vector a;
            self.coordinates.Evaluate(JointVector(q, n, "q"), JointVector(qd, n, "qd"), nullptr,
                                      nullptr, &a);
            return Eigen::VectorXd(a);
          },
          py::arg("q"), py::arg("qd"))
      .def(
          "coupling",
          [](const Coordinates& self, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const std::vector<std::string>& controlled, double kinematic_threshold) {
            const int n = self.model.dof();
            const IndexList k = CoordinateIndices(self.coordinates, controlled,
                                                  self.model.num_active(), "controlled");
            CouplingData data(self.model, k);
            return EvaluateCoupling(self.model, self.coordinates, JointVector(q, n, "q"),
                                    JointVector(qd, n, "qd"), kinematic_threshold, &data);
          },
          py::arg("q"), py::arg("qd"), py::arg("controlled") = std::vector<std::string>{"y"},
          py::arg("kinematic_threshold") = 1e-6,
          "The singularity measures of eq. 13 at (q, qd) with `controlled` as y: det M2H1, det "
          "J, the unit-free coupling and Jacobian measures (NaN where undefined).");

  py::class_<SingularityReport>(m, "SingularityReport", R"doc(
The singularity diagnostics at a state: det_coupling (det M2H1, eq. 13), det_jacobian, and the
unit-free coupling_measure (sigma_min of the row- and column-normalised M2H1; |cos| of the
angle between M2 and H1 for one passive joint) and jacobian_measure (Hadamard ratio of J).
)doc")
      .def_readonly("det_coupling", &SingularityReport::det_coupling)
      .def_readonly("det_jacobian", &SingularityReport::det_jacobian)
      .def_readonly("coupling_measure", &SingularityReport::coupling_measure)
      .def_readonly("jacobian_measure", &SingularityReport::jacobian_measure);
}

}  // namespace passivearm::python
