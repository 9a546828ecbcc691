#include "passivearm/control/operational_controller.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/singularity_measure.hpp"

namespace passivearm {
namespace {

bool AllFinite(const Vector& v, int n) {
  if (v.size() != n) return false;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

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
  const int n = model.dof(), r = model.num_active();
  controlled_ = CoordinateIndices(coordinates, options_.controlled, r, "controlled");
  compensating_.resize(n - r);
  int m = 0;
  for (int k = 0; k < n; ++k) {
    bool is_controlled = false;
    for (int j = 0; j < r; ++j) is_controlled = is_controlled || controlled_[j] == k;
    if (!is_controlled) compensating_[m++] = k;
  }
  SetUpFeedback(model, options_, controlled_);
  // Size the workspace once; Compute() only writes into it.
  M_.setZero(n, n);
  J_.setZero(n, n);
  H1_.setZero(n, n - r);
  M2_.setZero(n - r, n);
  M2H1_.setZero(n - r, n - r);
}

const ControlOutput& OperationalController::Compute(const Vector& q, const Vector& qd,
                                                    const Vector& y_desired,
                                                    const Vector& yd_desired,
                                                    const Vector& ydd_desired, double dt) {
  const int n = model_.dof(), r = model_.num_active(), m = n - r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out_.tau.setZero(n);
  out_.saturated = false;
  out_.SetReference(y_desired, yd_desired, ydd_desired);
  out_.singularity = SingularityReport{nan, nan, nan, nan};
  if (!AllFinite(q, n) || !AllFinite(qd, n)) {
    out_.status = ControlStatus::kInvalidMeasurement;
    return out_;
  }
  InertiaAndBias(model_, q, qd, links_, M_, b_);
  coords_.Evaluate(links_, q, &p_, &J_, &jdqd_);

  lu_j_.Compute(J_);
  const double det_j = lu_j_.determinant();
  out_.singularity.det_jacobian = det_j;
  out_.singularity.jacobian_measure = HadamardRatio(J_, det_j);
  for (int k = 0; k < r; ++k) {
    out_.error[k] = y_desired[k] - p_[controlled_[k]];
  }
  if (!(out_.singularity.jacobian_measure > options_.kinematic_threshold)) {
    out_.status = ControlStatus::kKinematicSingularity;
    return out_;
  }
  // Only the columns H1 = J⁻¹ E_x are needed explicitly; H2 a - H J̇q̇ is one more solve.
  for (int k = 0; k < m; ++k) {
    unit_.setZero(n);
    unit_[compensating_[k]] = 1.0;
    lu_j_.Solve(unit_, column_);
    H1_.col(k) = column_;
  }
  for (int k = 0; k < m; ++k) M2_.row(k) = M_.row(model_.passive_joints()[k]);
  M2H1_.noalias() = M2_.lazyProduct(H1_);
  if (m > 0) {
    lu_c_.Compute(M2H1_);
    out_.singularity.det_coupling = lu_c_.determinant();
  } else {
    out_.singularity.det_coupling = 1.0;
  }
  out_.singularity.coupling_measure = CouplingMeasure(M2_, H1_, M2H1_);
  if (!(out_.singularity.coupling_measure > options_.singularity_threshold)) {
    out_.status = ControlStatus::kDynamicSingularity;
    return out_;
  }

  // Eq. 15: PID on the controlled coordinates, ẏ = (J q̇)_y.
  Vector edot(r);
  for (int k = 0; k < r; ++k) {
    edot[k] = yd_desired[k] - J_.row(controlled_[k]).dot(qd);
  }
  pid_.Command(out_.error, edot, ydd_desired, dt, out_.command);

  // Eq. 13-14: w = H2 a - H J̇q̇ = J⁻¹ (E_y a - J̇q̇).
  unit_ = -jdqd_;
  for (int k = 0; k < r; ++k) unit_[controlled_[k]] += out_.command[k];
  lu_j_.Solve(unit_, w_);
  qdd_ = w_;
  if (m > 0) {
    Vector rhs(m);
    for (int k = 0; k < m; ++k) rhs[k] = -(M2_.row(k).dot(w_) + b_[model_.passive_joints()[k]]);
    lu_c_.Solve(rhs, xdd_);
    qdd_.noalias() += H1_.lazyProduct(xdd_);
  }
  for (int k = 0; k < r; ++k) {
    const int i = model_.active_joints()[k];
    out_.tau[i] = M_.row(i).dot(qdd_) + b_[i];
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(out_.tau[i])) {
      out_.tau.setZero(n);
      out_.status = ControlStatus::kDynamicSingularity;
      return out_;
    }
  }
  out_.saturated = ClipTorques(torque_limits_, out_.tau);
  if (!out_.saturated) pid_.Commit();
  out_.status = ControlStatus::kOk;
  return out_;
}

}  // namespace passivearm
