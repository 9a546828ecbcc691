#include "passivearm/control/excitation.hpp"

#include <cmath>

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
}

const ControlOutput& ExcitationController::Step(double t, const Vector& q, const Vector&,
                                                JointMask) {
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
  out_.status = ControlStatus::kOk;
  return out_;
}

}  // namespace passivearm
