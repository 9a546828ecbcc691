// Adaptive control: each sample the estimator updates π̂ from the filtered momentum rows, and
// the wrapped law (the operational law of eq. 14, the joint-space law of eq. 6, or any other
// ModelBasedLaw) runs with θ̂ = θ0 + T (π̂ − π0). A law without a model (open-loop excitation)
// runs unchanged while π̂ is learnt.
//
// θ̂ is formed that way (not offset + T π̂) so that at π̂ = π0 it is θ0 bit for bit: with
// `adapt` false the update is skipped but the same θ passes through the same SetParameters,
// and the run equals the fixed-model run exactly. The torque fed to the estimator is the law's
// own output of the previous sample (what was commanded and held); rows of passive joints are
// used, as their torque is zero while the law runs (a braked phase runs another law, and the
// filters restart after it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/adaptive/estimator.hpp"
#include "passivearm/adaptive/filtered_regression.hpp"
#include "passivearm/control/controller.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm::adaptive {

class AdaptiveController final : public Controller {
 public:
  struct Options {
    bool adapt = true;         // false: the update is skipped (a fixed-model run, same path)
    bool passive_rows = true;  // use the passive joints' zero-torque rows
  };
  // `model`: the law's starting model (θ0); `set` with `start` (π0) its adapted parametrisation
  // (θ0 = set.offset + set.to_standard π0 up to rounding); the law is owned.
  AdaptiveController(const Model& model, const Parametrization& set, const Eigen::VectorXd& start,
                     std::unique_ptr<Controller> law, std::unique_ptr<Estimator> estimator,
                     const FilteredRegression::Options& filter, const Options& options);

  // A passive joint's row is used only once its brake has been released for the filter's
  // settling time (a held joint's torque is the brake's, unknown); active rows always (a lock
  // keeps the active rows' momentum, so their filtered equation stays valid).
  const ControlOutput& Step(double t, const Vector& q, const Vector& qd,
                            JointMask engaged) override;
  // The law forgets its integral; the estimate is kept (it is what was learnt), the filters
  // restart.
  void Reset() override;
  // As Reset(), the law taking over from `previous`.
  void TakeOver(const ControlOutput& previous) override;

  const std::vector<std::string>& names() const { return names_; }
  const ParamVector& estimate() const { return estimator_->estimate(); }
  double covariance_trace() const { return estimator_->covariance_trace(); }
  double excitation() const { return estimator_->excitation(); }
  const ParamVector& theta() const { return theta_; }  // what the law uses now
  Controller& law() { return *law_; }

 private:
  void Adapt(double t, const Vector& q, const Vector& qd);
  void NoteBrakes(JointMask engaged);
  void RestartFilters();

  std::unique_ptr<Controller> law_;
  ModelBasedLaw* model_based_;  // law_ as a law with a θ, or null (then only π̂ is learnt)
  std::unique_ptr<Estimator> estimator_;
  FilteredRegression regression_;
  Options options_;
  std::vector<std::string> names_;
  ParamMatrix to_standard_;
  ParamVector theta0_, pi0_, theta_;
  Vector tau_previous_;
  JointMask rows_ = 0, engaged_ = 0;
  Eigen::Matrix<double, kMaxJoints, 1> released_at_;  // s, per joint (-inf: from the start)
  double settle_ = 0.0;                               // s
  double t_last_ = 0.0;
  bool started_ = false;
};

}  // namespace passivearm::adaptive
