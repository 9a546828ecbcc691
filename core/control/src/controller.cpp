#include "passivearm/control/controller.hpp"

#include <cmath>
#include <string>

#include "passivearm/model/error.hpp"

namespace passivearm {

void ControlOutput::Resize(int n, int r) {
  tau.setZero(n);
  command.setZero(r);
  error.setZero(r);
  reference.setZero(r);
  reference_velocity.setZero(r);
  reference_acceleration.setZero(r);
  integral.setZero(r);
  if (coordinate.size() != r) coordinate.setConstant(r, -1);  // -1: unknown, a law sets them
}

TrackingController::TrackingController(std::shared_ptr<const Reference> reference,
                                       const Model& model)
    : model_(model), reference_(std::move(reference)) {
  const int r = model.num_active();
  if (reference_) {
    Require(reference_->size() == r, "reference",
            std::to_string(r) + " profiles (one per controlled coordinate)", reference_->size());
  }
  yd_.setZero(r);
  ydv_.setZero(r);
  ydd_.setZero(r);
}

const ControlOutput& TrackingController::Step(double t, const Vector& q, const Vector& qd,
                                              JointMask) {
  PASSIVEARM_CHECK(reference_ != nullptr);
  reference_->Evaluate(t, yd_, ydv_, ydd_);
  return Compute(q, qd, yd_, ydv_, ydd_, clock_.Advance(t));
}

void TrackingController::SetUpFeedback(const Model& model, const FeedbackOptions& feedback,
                                       const IndexList& coordinate) {
  const int r = static_cast<int>(coordinate.size());
  out_.coordinate = coordinate;
  torque_limits_ = feedback.TorqueLimits(model);
  max_joint_acceleration_ = feedback.max_joint_acceleration;
  divergence_factor_ = feedback.divergence_factor;
  pid_ = PidLaw(feedback.Gains(r), feedback.integral_limit);
  out_.Resize(model.dof(), r);
}

void TrackingController::Reset() {
  pid_.Reset();
  out_.integral = pid_.integral();
  clock_.Reset();
  last_det_jacobian_ = last_det_coupling_ = 0.0;
}

ControlStatus TrackingController::CheckCrossing(double det_jacobian, double det_coupling) {
  const bool crossed_j = det_jacobian * last_det_jacobian_ < 0.0;
  const bool crossed_c = det_coupling * last_det_coupling_ < 0.0;
  last_det_jacobian_ = det_jacobian;
  last_det_coupling_ = det_coupling;
  if (crossed_j) return ControlStatus::kKinematicSingularity;
  return crossed_c ? ControlStatus::kDynamicSingularity : ControlStatus::kOk;
}

bool TrackingController::Diverges(const Vector& qdd, const Vector& tau) const {
  for (int i = 0; i < qdd.size(); ++i) {
    if (!(std::abs(qdd[i]) <= max_joint_acceleration_)) return true;
  }
  for (int i = 0; i < tau.size(); ++i) {
    if (!(std::abs(tau[i]) <= divergence_factor_ * torque_limits_[i])) return true;
  }
  return false;
}

const ControlOutput& TrackingController::FinishStep(const Vector& qdd, ControlStatus diverged,
                                                    const char* why) {
  if (Diverges(qdd, out_.tau)) return Refuse(diverged, why);
  out_.saturated = ClipTorques(torque_limits_, out_.tau);
  CommitFeedback();
  out_.status = ControlStatus::kOk;
  out_.refusal = "";
  return out_;
}

void TrackingController::TakeOver(const ControlOutput& previous) {
  Reset();
  if (previous.integral.size() == pid_.size()) {
    pid_.SetIntegral(previous.integral);
    out_.integral = pid_.integral();
  }
}

const char* ToString(ControlStatus status) { return NameOf(status); }

}  // namespace passivearm
