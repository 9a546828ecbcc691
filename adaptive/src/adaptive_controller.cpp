#include "passivearm/adaptive/adaptive_controller.hpp"

#include "passivearm/model/error.hpp"

namespace passivearm::adaptive {

AdaptiveController::AdaptiveController(const Model& model, const Parametrization& set,
                                       const Eigen::VectorXd& start,
                                       std::unique_ptr<Controller> law,
                                       std::unique_ptr<Estimator> estimator,
                                       const FilteredRegression::Options& filter,
                                       const Options& options)
    : law_(std::move(law)),
      model_based_(dynamic_cast<ModelBasedLaw*>(law_.get())),
      estimator_(std::move(estimator)),
      regression_(model, set, filter),
      options_(options),
      names_(set.names) {
  PASSIVEARM_CHECK(law_ && estimator_);
  Require(start.size() == set.size(), "parameters", "a start value per adapted parameter",
          start.size());
  to_standard_ = set.to_standard;
  theta0_ = model.theta();
  pi0_ = start;
  theta_ = theta0_;
  tau_previous_.setZero(model.dof());
  released_at_.setConstant(-INFINITY);
  settle_ = filter.settle / filter.bandwidth;
  for (int i = 0; i < model.dof(); ++i) {
    if (model.is_active(i) || options.passive_rows) rows_ |= JointMask{1} << i;
  }
}

void AdaptiveController::NoteBrakes(JointMask engaged) {
  for (int i = 0; i < static_cast<int>(tau_previous_.size()); ++i) {
    const bool was = (engaged_ >> i) & 1u, is = (engaged >> i) & 1u;
    if (is) released_at_[i] = INFINITY;
    if (was && !is) released_at_[i] = t_last_;  // released from about now
  }
  engaged_ = engaged;
}

void AdaptiveController::Adapt(double t, const Vector& q, const Vector& qd) {
  const double dt = started_ ? t - t_last_ : 0.0;
  started_ = true;
  t_last_ = t;
  if (options_.adapt && q.allFinite() && qd.allFinite() &&
      regression_.Update(t, q, qd, tau_previous_, estimator_->estimate())) {
    JointMask rows = rows_;
    for (int i = 0; i < static_cast<int>(tau_previous_.size()); ++i) {
      if (!(t >= released_at_[i] + settle_)) rows &= ~(JointMask{1} << i);
    }
    estimator_->Update(regression_.phi(), regression_.y(), rows, dt);
  }
  // θ̂ = θ0 + T (π̂ − π0): exactly θ0 while π̂ = π0.
  theta_ = theta0_;
  theta_.noalias() += to_standard_ * (estimator_->estimate() - pi0_);
  if (model_based_ != nullptr) model_based_->SetParameters(theta_);
}

const ControlOutput& AdaptiveController::Step(double t, const Vector& q, const Vector& qd,
                                              JointMask engaged) {
  NoteBrakes(engaged);
  Adapt(t, q, qd);
  const ControlOutput& out = law_->Step(t, q, qd, engaged);
  tau_previous_ = out.tau;
  return out;
}

void AdaptiveController::RestartFilters() {
  regression_.Reset();
  tau_previous_.setZero();
  started_ = false;
}

void AdaptiveController::Reset() {
  law_->Reset();
  RestartFilters();
}

void AdaptiveController::TakeOver(const ControlOutput& previous) {
  law_->TakeOver(previous);
  RestartFilters();
}

}  // namespace passivearm::adaptive
