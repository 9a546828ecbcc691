#include "passivearm/control/operational_controller.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/error.hpp"
#include "passivearm/model/recursive_operational.hpp"

namespace passivearm {
void OperationalController::Options::Validate(const Model& model,
                                              const OperationalCoordinates& coordinates) const {
  const int r = model.num_active();
  CoordinateIndices(coordinates, controlled, r, "controlled");
  ValidateFeedback(model, r);
  Require(singularity_threshold >= 0.0 && singularity_threshold < 1.0, "singularity_threshold",
          "a value in [0, 1)", singularity_threshold);
  Require(kinematic_threshold >= 0.0 && kinematic_threshold < 1.0, "kinematic_threshold",
          "a value in [0, 1)", kinematic_threshold);
}

OperationalController::OperationalController(const Model& model,
                                             const OperationalCoordinates& coordinates,
                                             const Options& options,
                                             std::shared_ptr<const Reference> reference)
    : TrackingController(std::move(reference), model), coords_(coordinates), options_(options) {
  Require(coordinates.size() == model.dof(), "coordinates",
          std::to_string(model.dof()) + " coordinates", coordinates.size());
  Require(model.num_active() >= model.num_passive(), "joints",
          "at least as many active as passive joints for operational control",
          std::to_string(model.num_active()) + " active, " + std::to_string(model.num_passive()) +
              " passive");
  options_.Validate(model, coordinates);
  const int r = model.num_active();
  // Size the workspace once; Compute() only writes into it.
  coupling_ =
      CouplingData(model, CoordinateIndices(coordinates, options_.controlled, r, "controlled"));
  if (options_.algorithm == OperationalAlgorithm::kRecursive) {
    recursive_ = RecursiveOperationalData(model, coordinates, coupling_.controlled);
    recursive_.measure = options_.singularity_threshold > 0.0;
  }
  SetUpFeedback(model, options_, coupling_.controlled);
}

const ControlOutput& OperationalController::ComputeRecursive(const Vector& q, const Vector& qd,
                                                             const Vector& y_desired,
                                                             const Vector& yd_desired,
                                                             const Vector& ydd_desired, double dt) {
  const int n = model_.dof(), r = model_.num_active();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out_.singularity = SingularityReport{nan, nan, nan, nan};
  if (!IsUsableState(q, qd, n)) {
    return Refuse(ControlStatus::kInvalidMeasurement, "q or qd is not finite");
  }
  RecursiveOperationalData& d = recursive_;
  // The counts match by construction (r controlled coordinates, no brakes held).
  PASSIVEARM_CHECK(PrepareOperationalTorques(model_, q, qd, 0, &d) == RecursiveStatus::kOk);
  Vector edot(r);
  for (int k = 0; k < r; ++k) {
    out_.error[k] = y_desired[k] - d.value[k];
    edot[k] = yd_desired[k] - d.rate[k];
  }
  pid_.Command(out_.error, edot, ydd_desired, dt, out_.command);  // eq. 15
  if (FinishOperationalTorques(model_, out_.command, &d) != RecursiveStatus::kOk) {
    out_.singularity.det_coupling = 0.0;
    out_.singularity.coupling_measure = 0.0;
    return Refuse(ControlStatus::kDynamicSingularity,
                  "the recursion's coupling gain G is singular");
  }
  out_.singularity.det_coupling = d.gain_determinant;
  out_.singularity.coupling_measure = d.coupling_measure;
  if (d.measure && !(d.coupling_measure > options_.singularity_threshold)) {
    return Refuse(ControlStatus::kDynamicSingularity,
                  "the coupling measure is not above singularity_threshold");
  }
  if (CheckCrossing(nan, out_.singularity.det_coupling) != ControlStatus::kOk) {
    return Refuse(ControlStatus::kDynamicSingularity, "det G changed sign since the last sample");
  }
  for (int k = 0; k < r; ++k) {
    const int i = model_.active_joints()[k];
    out_.tau[i] = d.tau[i];
  }
  return FinishStep(d.qdd, ControlStatus::kDynamicSingularity,
                    "the law diverges: joint acceleration above max_joint_acceleration or "
                    "torque above divergence_factor x torque_limit");
}

// The rest of Compute for two joints and one passive joint (CouplingData::two_joints_one_passive):
// SmallLu's 2 x 2 and 1 x 1 solves, the dot products and the lazy product written out with the
// same operations in the same order, so the torque is the general path's bit for bit.
const ControlOutput& OperationalController::FinishTwoJointsOnePassive() {
  const CouplingData& c = coupling_;
  const double det_j = out_.singularity.det_jacobian, det_c = out_.singularity.det_coupling;
  const double u0 = unit_[0], u1 = unit_[1];
  const double w0 = (c.J(1, 1) * u0 - c.J(0, 1) * u1) / det_j;
  const double w1 = (c.J(0, 0) * u1 - c.J(1, 0) * u0) / det_j;
  const int passive = model_.passive_joints()[0], active = model_.active_joints()[0];
  const double rhs = -((c.M2(0, 0) * w0 + c.M2(0, 1) * w1) + c.b[passive]);
  const double xdd = rhs / det_c;
  qdd_.resize(2);
  qdd_[0] = w0 + c.H1(0, 0) * xdd;
  qdd_[1] = w1 + c.H1(1, 0) * xdd;
  out_.tau[active] = (c.M(active, 0) * qdd_[0] + c.M(active, 1) * qdd_[1]) + c.b[active];
  return FinishStep(qdd_, ControlStatus::kDynamicSingularity,
                    "the law diverges: joint acceleration above max_joint_acceleration or "
                    "torque above divergence_factor x torque_limit");
}

const ControlOutput& OperationalController::Compute(const Vector& q, const Vector& qd,
                                                    const Vector& y_desired,
                                                    const Vector& yd_desired,
                                                    const Vector& ydd_desired, double dt) {
  const int n = model_.dof(), r = model_.num_active(), m = n - r;
  ZeroEntries(n, out_.tau);
  out_.saturated = false;
  out_.SetReference(y_desired, yd_desired, ydd_desired);
  if (options_.algorithm == OperationalAlgorithm::kRecursive) {
    return ComputeRecursive(q, qd, y_desired, yd_desired, ydd_desired, dt);
  }
  CouplingData& c = coupling_;
  out_.singularity =
      EvaluateCoupling(model_, coords_, q, qd, options_.kinematic_threshold, &coupling_);
  if (!IsUsableState(q, qd, n)) {
    return Refuse(ControlStatus::kInvalidMeasurement, "q or qd is not finite");
  }
  for (int k = 0; k < r; ++k) out_.error[k] = y_desired[k] - c.p[c.controlled[k]];
  if (!(out_.singularity.jacobian_measure > options_.kinematic_threshold)) {
    return Refuse(ControlStatus::kKinematicSingularity,
                  "the Jacobian measure is not above kinematic_threshold");
  }
  if (!(out_.singularity.coupling_measure > options_.singularity_threshold)) {
    return Refuse(ControlStatus::kDynamicSingularity,
                  "the coupling measure is not above singularity_threshold");
  }
  const ControlStatus crossed =
      CheckCrossing(out_.singularity.det_jacobian, out_.singularity.det_coupling);
  if (crossed != ControlStatus::kOk) {
    return Refuse(crossed, crossed == ControlStatus::kKinematicSingularity
                               ? "det J changed sign since the last sample"
                               : "det M2H1 changed sign since the last sample");
  }

  // Eq. 15: PID on the controlled coordinates, ẏ = (J q̇)_y.
  Vector edot(r);
  for (int k = 0; k < r; ++k) {
    edot[k] = yd_desired[k] - c.J.row(c.controlled[k]).dot(qd);
  }
  pid_.Command(out_.error, edot, ydd_desired, dt, out_.command);

  // Eq. 13-14: w = H2 a - H J̇q̇ = J⁻¹ (E_y a - J̇q̇).
  unit_ = -c.jdqd;
  for (int k = 0; k < r; ++k) unit_[c.controlled[k]] += out_.command[k];
  if (c.two_joints_one_passive) return FinishTwoJointsOnePassive();
  c.lu_j.Solve(unit_, w_);
  qdd_ = w_;
  if (m > 0) {
    Vector rhs(m);
    for (int k = 0; k < m; ++k) rhs[k] = -(c.M2.row(k).dot(w_) + c.b[model_.passive_joints()[k]]);
    c.lu_c.Solve(rhs, xdd_);
    qdd_.noalias() += c.H1.lazyProduct(xdd_);
  }
  for (int k = 0; k < r; ++k) {
    const int i = model_.active_joints()[k];
    out_.tau[i] = c.M.row(i).dot(qdd_) + c.b[i];
  }
  return FinishStep(qdd_, ControlStatus::kDynamicSingularity,
                    "the law diverges: joint acceleration above max_joint_acceleration or "
                    "torque above divergence_factor x torque_limit");
}

}  // namespace passivearm
