#include "passivearm/adaptive/filtered_regression.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"
#include "passivearm/model/momentum_regressor.hpp"

namespace passivearm::adaptive {

void FilteredRegression::Options::Validate() const {
  Require(std::isfinite(bandwidth) && bandwidth > 0.0, "filter_bandwidth", "a rate > 0 rad/s",
          bandwidth);
  Require(std::isfinite(settle) && settle >= 0.0, "settle", "a factor >= 0", settle);
}

FilteredRegression::FilteredRegression(const Model& model, const Parametrization& set,
                                       const Options& options)
    : model_(model), options_(options), p_(set.size()) {
  options.Validate();
  Require(set.size() >= 1 && set.size() <= kMaxParams, "parameters",
          "1 to " + std::to_string(kMaxParams) + " adapted parameters", set.size());
  Require(set.to_standard.rows() == model.num_params(), "parameters",
          "a parametrisation of this model's " + std::to_string(model.num_params()) +
              " standard entries",
          set.to_standard.rows());
  to_standard_ = set.to_standard;
  offset_ = set.offset;
  const int n = model.dof();
  for (RegressorMatrix* m : {&yp_, &yw_, &yp_f_, &yw_f_, &yp_last_, &yw_last_, &phi_})
    m->setZero(n, p_);
  Yp_.setZero(n, model.num_params());
  Yw_.setZero(n, model.num_params());
  for (Vector* v : {&kp_, &kw_, &kp_last_, &kw_last_, &kp_f_, &kw_f_, &tau_f_, &y_}) v->setZero(n);
}

bool FilteredRegression::Update(double t, const Vector& q, const Vector& qd,
                                const Vector& tau_previous, const ParamVector& estimate) {
  MomentumRegressor(model_, q, qd, Yp_, Yw_);
  yp_.noalias() = Yp_ * to_standard_;
  yw_.noalias() = Yw_ * to_standard_;
  kp_.noalias() = Yp_ * offset_;
  kw_.noalias() = Yw_ * offset_;
  const double lambda = options_.bandwidth;
  const double h = t - t_last_;
  // A pause (the law was not called, e.g. while the brakes held the arm) restarts the filters.
  if (!started_ || !(h > 0.0) || h > 2.5 * last_interval_) {
    yp_f_ = yp_;
    yw_f_ = yw_;
    kp_f_ = kp_;
    kw_f_ = kw_;
    tau_f_.noalias() = yw_ * estimate.head(p_) + kw_;
    started_ = true;
    valid_from_ = t + options_.settle / lambda;
    last_interval_ = INFINITY;
  } else {
    const double a = std::exp(-lambda * h), lh = lambda * h;
    const double b0 = (1.0 - a - lh * a) / lh, b1 = 1.0 - a - b0;
    yp_f_ = a * yp_f_ + b0 * yp_last_ + b1 * yp_;
    yw_f_ = a * yw_f_ + b0 * yw_last_ + b1 * yw_;
    kp_f_ = a * kp_f_ + b0 * kp_last_ + b1 * kp_;
    kw_f_ = a * kw_f_ + b0 * kw_last_ + b1 * kw_;
    tau_f_ = a * tau_f_ + (1.0 - a) * tau_previous;
    last_interval_ = h;
  }
  yp_last_ = yp_;
  yw_last_ = yw_;
  kp_last_ = kp_;
  kw_last_ = kw_;
  t_last_ = t;
  phi_ = lambda * (yp_ - yp_f_) + yw_f_;
  y_ = tau_f_ - (lambda * (kp_ - kp_f_) + kw_f_);
  return t >= valid_from_ - 1e-12;
}

}  // namespace passivearm::adaptive
