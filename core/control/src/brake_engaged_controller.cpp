#include "passivearm/control/brake_engaged_controller.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/singularity_measure.hpp"

namespace passivearm {

std::vector<std::string> BrakeEngagedController::Options::ResolvedControlled(
    const Model& model) const {
  if (!controlled.empty()) return controlled;
  std::vector<std::string> out;
  for (int k = 0; k < model.num_active(); ++k) {
    out.push_back(Coordinate::Joint(model.active_joints()[k]).Name());
  }
  return out;
}

void BrakeEngagedController::Options::Validate(const Model& model,
                                               const OperationalCoordinates& coordinates) const {
  const int r = model.num_active();
  CoordinateIndices(coordinates, ResolvedControlled(model), r, "controlled");
  ValidateFeedback(model, r);
  Require(kinematic_threshold >= 0.0 && kinematic_threshold < 1.0, "kinematic_threshold",
          "a value in [0, 1)", kinematic_threshold);
}

BrakeEngagedController::BrakeEngagedController(const Model& model,
                                               const OperationalCoordinates& coordinates,
                                               const Options& options,
                                               std::shared_ptr<const Reference> reference)
    : TrackingController(std::move(reference), model), coords_(coordinates), options_(options) {
  options_.Validate(model, coordinates);
  const int n = model.dof(), r = model.num_active();
  controlled_ = CoordinateIndices(coords_, options_.ResolvedControlled(model), r, "controlled");
  SetUpFeedback(model, options_, controlled_);
  M_.setZero(n, n);
  J_.setZero(n, n);
  Jya_.setZero(r, r);
}

const ControlOutput& BrakeEngagedController::Compute(const Vector& q, const Vector& qd,
                                                     const Vector& y_desired,
                                                     const Vector& yd_desired,
                                                     const Vector& ydd_desired, double dt) {
  const int n = model_.dof(), r = model_.num_active();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out_.tau.setZero(n);
  out_.saturated = false;
  out_.SetReference(y_desired, yd_desired, ydd_desired);
  out_.singularity = SingularityReport{nan, nan, nan, nan};
  if (!IsUsableState(q, qd, n)) {
    return Refuse(ControlStatus::kInvalidMeasurement, "q or qd is not finite");
  }
  // The brakes hold the passive joints: their measured velocity is noise, use zero.
  qd_locked_ = qd;
  for (int k = 0; k < model_.num_passive(); ++k) qd_locked_[model_.passive_joints()[k]] = 0.0;
  InertiaAndBias(model_, q, qd_locked_, links_, M_, b_);
  coords_.Evaluate(links_, q, &p_, &J_, &jdqd_);
  for (int a = 0; a < r; ++a) {
    for (int c = 0; c < r; ++c) Jya_(a, c) = J_(controlled_[a], model_.active_joints()[c]);
  }
  lu_.Compute(Jya_);
  const double det = lu_.determinant();
  out_.singularity.det_jacobian = det;
  out_.singularity.jacobian_measure = HadamardRatio(Jya_, det);
  Vector edot(r);
  for (int k = 0; k < r; ++k) {
    out_.error[k] = y_desired[k] - p_[controlled_[k]];
    edot[k] = yd_desired[k] - J_.row(controlled_[k]).dot(qd_locked_);
  }
  if (!(out_.singularity.jacobian_measure > options_.kinematic_threshold)) {
    return Refuse(ControlStatus::kKinematicSingularity,
                  "the braked arm's Jacobian measure is not above kinematic_threshold");
  }
  if (CheckCrossing(det, 1.0) != ControlStatus::kOk) {
    return Refuse(ControlStatus::kKinematicSingularity,
                  "the braked arm's det J changed sign since the last sample");
  }
  pid_.Command(out_.error, edot, ydd_desired, dt, out_.command);
  Vector rhs(r);
  for (int k = 0; k < r; ++k) rhs[k] = out_.command[k] - jdqd_[controlled_[k]];
  Vector qdd_active;
  lu_.Solve(rhs, qdd_active);
  qdd_.setZero(n);
  for (int k = 0; k < r; ++k) qdd_[model_.active_joints()[k]] = qdd_active[k];
  for (int k = 0; k < r; ++k) {
    const int i = model_.active_joints()[k];
    out_.tau[i] = M_.row(i).dot(qdd_) + b_[i];
  }
  return FinishStep(qdd_, ControlStatus::kKinematicSingularity,
                    "the braked law diverges: joint acceleration above max_joint_acceleration or "
                    "torque above divergence_factor x torque_limit");
}

}  // namespace passivearm
