// The model layer for Python: Model (structure + θ), its dynamics, regressor and operational
// coordinates, numpy arrays in and out. Sizes are checked here, before anything reaches Eigen's
// bounded vectors (kMaxJoints), so a wrong shape is a ValueError, never an assertion.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/regressor.hpp"

namespace py = pybind11;

namespace passivearm::python {

Vector JointVector(const Eigen::VectorXd& v, int n, const char* name) {
  Require(v.size() == n, name, std::to_string(n) + " values (one per joint)",
          std::to_string(v.size()));
  return Vector(v);
}

namespace {

JointMask LockedMask(const std::vector<int>& locked, int n) {
  JointMask mask = 0;
  for (int j : locked) {
    Require(j >= 0 && j < n, "locked", "joint indices in 0.." + std::to_string(n - 1),
            std::to_string(j));
    mask |= JointMask{1} << j;
  }
  return mask;
}

// Cartesian or joint-angle coordinates of a model, kept with their own copy of the model.
struct Coordinates {
  Model model;
  OperationalCoordinates coordinates;
};

}  // namespace

void BindModel(py::module_& m) {
  py::class_<Model>(m, "Model", R"doc(
The structure of a planar chain (links, active and passive joints, gravity) and its dynamic
parameters theta (7 per joint: m, m*cx, m*cy, I_zz about the joint, rotor inertia, viscous,
Coulomb). Immutable: with_theta() returns a copy. Angles are relative, rad; torques N m.
)doc")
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
                            LockedMask(locked, self.dof()), qdd);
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
          py::arg("q"), py::arg("qd"));
}

}  // namespace passivearm::python
