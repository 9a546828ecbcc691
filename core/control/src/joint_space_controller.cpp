#include "passivearm/control/joint_space_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "passivearm/model/error.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/singularity_measure.hpp"

namespace passivearm {
namespace {

bool Has(JointMask m, int i) { return (m >> i) & 1u; }

}  // namespace

std::vector<std::string> JointSpaceController::Options::ResolvedPsi(const Model& model) const {
  if (!psi.empty()) return psi;
  std::vector<std::string> out;
  int m = 0;
  for (int k = 0; k < model.num_passive(); ++k) {
    const int j = model.passive_joints()[k];
    if (Has(locked, j)) continue;
    out.push_back(Coordinate::Joint(j).Name());
    ++m;
  }
  const int extra = model.num_active() - m;
  for (int k = 0; k < extra && k < model.num_active(); ++k) {
    out.push_back(Coordinate::Joint(model.active_joints()[k]).Name());
  }
  return out;
}

void JointSpaceController::Options::Validate(const Model& model) const {
  const int n = model.dof(), r = model.num_active();
  for (int i = 0; i < n; ++i) {
    if (Has(locked, i)) {
      Require(!model.is_active(i), "locked", "passive joints only", "q" + std::to_string(i + 1));
    }
  }
  int m = 0;
  for (int k = 0; k < model.num_passive(); ++k) m += Has(locked, model.passive_joints()[k]) ? 0 : 1;
  Require(m <= r, "locked",
          "at most " + std::to_string(r) + " free passive joints (one per actuator)",
          std::to_string(m) + " free");
  const std::vector<std::string> resolved = ResolvedPsi(model);
  Require(static_cast<int>(resolved.size()) == r, "psi",
          std::to_string(r) + " joints (one per active joint)", resolved.size());
  for (size_t k = 0; k < resolved.size(); ++k) {
    const std::string field = "psi[" + std::to_string(k) + "]";
    const Coordinate c = Coordinate::Parse(resolved[k], field);
    Require(c.kind == Coordinate::Kind::kJointAngle && c.joint < n, field,
            "a joint name q1..q" + std::to_string(n), resolved[k]);
    Require(!Has(locked, c.joint), field, "a free joint", resolved[k] + " (locked)");
    for (size_t j = 0; j < k; ++j)
      Require(resolved[j] != resolved[k], field, "each joint once", resolved[k]);
  }
  for (int k = 0; k < model.num_passive(); ++k) {
    const int j = model.passive_joints()[k];
    if (Has(locked, j)) continue;
    const std::string name = Coordinate::Joint(j).Name();
    Require(std::find(resolved.begin(), resolved.end(), name) != resolved.end(), "psi",
            "every free passive joint in psi (missing " + name + ")", "a psi without it");
  }
  ValidateFeedback(model, r);
  Require(singularity_threshold >= 0.0 && singularity_threshold < 1.0, "singularity_threshold",
          "a value in [0, 1)", singularity_threshold);
}

JointSpaceController::JointSpaceController(const Model& model, const Options& options,
                                           std::shared_ptr<const Reference> reference)
    : TrackingController(std::move(reference), model), options_(options) {
  options_.Validate(model);
  const int n = model.dof(), r = model.num_active();
  const std::vector<std::string> names = options_.ResolvedPsi(model);
  psi_.resize(r);
  for (int k = 0; k < r; ++k) psi_[k] = Coordinate::Parse(names[k], "psi").joint;
  int m = 0;
  free_passive_.resize(n);
  for (int k = 0; k < model.num_passive(); ++k) {
    const int j = model.passive_joints()[k];
    if (!Has(options_.locked, j)) free_passive_[m++] = j;
  }
  free_passive_.conservativeResize(m);
  phi_.resize(m);
  int f = 0;
  for (int k = 0; k < r; ++k) {
    const int j = model.active_joints()[k];
    if (!(psi_.array() == j).any()) phi_[f++] = j;
  }
  PASSIVEARM_CHECK(f == m);
  SetUpFeedback(model, options_, psi_);
  M_.setZero(n, n);
  M2_.setZero(m, n);
  M21_.setZero(m, m);
}

const ControlOutput& JointSpaceController::Compute(const Vector& q, const Vector& qd,
                                                   const Vector& psi_desired,
                                                   const Vector& psid_desired,
                                                   const Vector& psidd_desired, double dt) {
  const int n = model_.dof(), r = model_.num_active(), m = static_cast<int>(phi_.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out_.tau.setZero(n);
  out_.saturated = false;
  out_.SetReference(psi_desired, psid_desired, psidd_desired);
  out_.singularity = SingularityReport{nan, 1.0, nan, 1.0};
  if (!IsUsableState(q, qd, n)) {
    return Refuse(ControlStatus::kInvalidMeasurement, "q or qd is not finite");
  }
  qd_locked_ = qd;
  for (int i = 0; i < n; ++i) {
    if (Has(options_.locked, i)) qd_locked_[i] = 0.0;
  }
  InertiaAndBias(model_, q, qd_locked_, links_, M_, b_);
  for (int a = 0; a < m; ++a) {
    const int row = free_passive_[a];
    for (int c = 0; c < n; ++c) M2_(a, c) = Has(options_.locked, c) ? 0.0 : M_(row, c);
    for (int c = 0; c < m; ++c) M21_(a, c) = M_(row, phi_[c]);
  }
  if (m > 0) {
    lu_.Compute(M21_);
    out_.singularity.det_coupling = lu_.determinant();
    Matrix unit_columns = Matrix::Zero(n, m);
    for (int c = 0; c < m; ++c) unit_columns(phi_[c], c) = 1.0;
    out_.singularity.coupling_measure = CouplingMeasure(M2_, unit_columns, M21_);
  } else {
    out_.singularity.det_coupling = 1.0;
    out_.singularity.coupling_measure = 1.0;
  }
  Vector edot(r);
  for (int k = 0; k < r; ++k) {
    out_.error[k] = psi_desired[k] - q[psi_[k]];
    edot[k] = psid_desired[k] - qd_locked_[psi_[k]];
  }
  if (!(out_.singularity.coupling_measure > options_.singularity_threshold)) {
    return Refuse(ControlStatus::kDynamicSingularity,
                  "the coupling measure is not above singularity_threshold");
  }
  if (CheckCrossing(1.0, out_.singularity.det_coupling) != ControlStatus::kOk) {
    return Refuse(ControlStatus::kDynamicSingularity, "det M21 changed sign since the last sample");
  }
  pid_.Command(out_.error, edot, psidd_desired, dt, out_.command);
  qdd_.setZero(n);
  for (int k = 0; k < r; ++k) qdd_[psi_[k]] = out_.command[k];
  if (m > 0) {
    Vector rhs(m), phidd;
    for (int a = 0; a < m; ++a) {
      double s = b_[free_passive_[a]];
      for (int k = 0; k < r; ++k) s += M_(free_passive_[a], psi_[k]) * out_.command[k];
      rhs[a] = -s;
    }
    lu_.Solve(rhs, phidd);
    for (int c = 0; c < m; ++c) qdd_[phi_[c]] = phidd[c];
  }
  for (int k = 0; k < r; ++k) {
    const int i = model_.active_joints()[k];
    out_.tau[i] = M_.row(i).dot(qdd_) + b_[i];
  }
  return FinishStep(qdd_, ControlStatus::kDynamicSingularity,
                    "the law diverges: joint acceleration above max_joint_acceleration or "
                    "torque above divergence_factor x torque_limit");
}

}  // namespace passivearm
