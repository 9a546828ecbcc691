#include "passivearm/control/excitation.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm {

void ExcitationController::Options::Validate(const Model& model) const {
  const int r = model.num_active();
  Require(amplitude.size() == 1 || static_cast<int>(amplitude.size()) == r, "excitation_amplitude",
          "1 or " + std::to_string(r) + " entries", amplitude.size());
  for (size_t i = 0; i < amplitude.size(); ++i) {
    Require(std::isfinite(amplitude[i]) && amplitude[i] >= 0.0,
            "excitation_amplitude[" + std::to_string(i) + "]", "a torque >= 0 N m", amplitude[i]);
  }
  Require(!frequencies.empty(), "excitation_frequencies", "at least one frequency", 0);
  for (size_t k = 0; k < frequencies.size(); ++k) {
    Require(std::isfinite(frequencies[k]) && frequencies[k] > 0.0,
            "excitation_frequencies[" + std::to_string(k) + "]", "a frequency > 0 Hz",
            frequencies[k]);
  }
}

ExcitationController::ExcitationController(const Model& model, const Options& options)
    : model_(model), options_(options) {
  options_.Validate(model);
  const int r = model.num_active();
  amplitude_.resize(r);
  for (int k = 0; k < r; ++k)
    amplitude_[k] = options_.amplitude.size() == 1 ? options_.amplitude[0] : options_.amplitude[k];
  out_.Resize(model.dof(), r);
  out_.coordinate = model.active_joints();
  out_.singularity = SingularityReport{NAN, NAN, NAN, NAN};
  const int n = model.dof(), m = model.num_passive();
  M_.setZero(n, n);
  b_.setZero(n);
  M2_.setZero(m, n);
  M21_.setZero(m, r);
  active_columns_.setZero(n, r);
  for (int k = 0; k < r; ++k) active_columns_(model.active_joints()[k], k) = 1.0;
}

const ControlOutput& ExcitationController::Step(double t, const Vector& q, const Vector& qd,
                                                JointMask engaged) {
  const int r = model_.num_active(), K = static_cast<int>(options_.frequencies.size());
  double s = 0.0;
  for (int k = 0; k < K; ++k) {
    const double phase = -M_PI * k * (k - 1) / K;
    s += std::sin(2 * M_PI * options_.frequencies[k] * t + phase);
  }
  s /= K;
  out_.tau.setZero(model_.dof());
  for (int k = 0; k < r; ++k) {
    const int j = model_.active_joints()[k];
    out_.tau[j] = amplitude_[k] * s;
    out_.reference[k] = q.size() > j ? q[j] : 0.0;
  }
  UpdateDiagnostics(q, qd, engaged);
  out_.status = ControlStatus::kOk;
  return out_;
}

void ExcitationController::UpdateDiagnostics(const Vector& q, const Vector& qd, JointMask engaged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int n = model_.dof(), m = model_.num_passive(), r = model_.num_active();
  bool all_braked = m > 0;
  for (int k = 0; k < m; ++k)
    all_braked = all_braked && ((engaged >> model_.passive_joints()[k]) & 1u);
  if (all_braked || !IsUsableState(q, qd, n)) {
    out_.singularity = SingularityReport{nan, 1.0, nan, 1.0};
    return;
  }
  InertiaAndBias(model_, q, qd, links_, M_, b_);
  for (int a = 0; a < m; ++a) {
    const int row = model_.passive_joints()[a];
    M2_.row(a) = M_.row(row);
    for (int k = 0; k < r; ++k) M21_(a, k) = M_(row, model_.active_joints()[k]);
  }
  double det = nan;
  if (m == r) {
    lu_.Compute(M21_);
    det = lu_.determinant();
  }
  if (m == 0) det = 1.0;
  out_.singularity = SingularityReport{det, 1.0, CouplingMeasure(M2_, active_columns_, M21_), 1.0};
}

}  // namespace passivearm
