#include "passivearm/sim/sensors.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"
#include "passivearm/model/per_joint.hpp"

namespace passivearm {

void SensorOptions::Validate(int n, double sample_time) const {
  ValidatePerJoint(encoder_counts, n, "encoder_counts", 0.0, false, "a count >= 0");
  for (size_t i = 0; i < encoder_counts.size(); ++i) {
    Require(encoder_counts[i] == std::floor(encoder_counts[i]),
            "encoder_counts[" + std::to_string(i) + "]",
            "a whole number of counts per revolution (0: ideal)", encoder_counts[i]);
  }
  ValidatePerJoint(position_noise, n, "position_noise", 0.0, false, "a standard deviation >= 0");
  ValidatePerJoint(velocity_noise, n, "velocity_noise", 0.0, false, "a standard deviation >= 0");
  // Below 1 rad the reading stays monotonic in q (its slope is 1 + e cos(q + φ) > 0).
  ValidatePerJoint(eccentricity, n, "eccentricity", 0.0, false, "an amplitude >= 0 rad");
  for (size_t i = 0; i < eccentricity.size(); ++i) {
    Require(eccentricity[i] < 1.0, "eccentricity[" + std::to_string(i) + "]",
            "an amplitude below 1 rad", eccentricity[i]);
  }
  ValidatePerJoint(eccentricity_phase, n, "eccentricity_phase", -INFINITY, false, "a phase");
  Require(std::isfinite(velocity_cutoff) && velocity_cutoff > 0.0, "velocity_cutoff",
          "a frequency > 0 Hz", velocity_cutoff);
  Require(velocity_cutoff < 0.5 / sample_time, "velocity_cutoff",
          "a frequency below the Nyquist frequency " + NumberText(0.5 / sample_time, 6) + " Hz",
          velocity_cutoff);
}

bool SensorOptions::ideal() const {
  auto zero = [](const std::vector<double>& v) {
    for (double x : v) {
      if (x != 0.0) return false;
    }
    return true;
  };
  return zero(encoder_counts) && zero(position_noise) && zero(velocity_noise) &&
         zero(eccentricity) && velocity == Velocity::kIdeal;
}

Sensors::Sensors(int n, const SensorOptions& options, double sample_time)
    : n_(n), options_(options), sample_time_(sample_time) {
  options.Validate(n, sample_time);
  alpha_ = 1.0 - std::exp(-2.0 * M_PI * options.velocity_cutoff * sample_time);
  Vector counts;
  ExpandPerJoint(options.encoder_counts, n, 0.0, counts);
  step_.resize(n);
  for (int i = 0; i < n; ++i) step_[i] = counts[i] > 0.0 ? 2.0 * M_PI / counts[i] : 0.0;
  ExpandPerJoint(options.position_noise, n, 0.0, noise_);
  ExpandPerJoint(options.velocity_noise, n, 0.0, vnoise_);
  ExpandPerJoint(options.eccentricity, n, 0.0, eccentricity_);
  ExpandPerJoint(options.eccentricity_phase, n, 0.0, phase_);
  last_q_.setZero(n);
  velocity_.setZero(n);
  ideal_ = options.ideal();
}

void Sensors::Measure(const Vector& q_true, const Vector& qd_true, Random& rng, Vector& q,
                      Vector& qd) {
  q.resize(n_);
  qd.resize(n_);
  if (ideal_) {  // what the loops below give without error sources, 0.0 added as there
    for (int i = 0; i < n_; ++i) {
      q[i] = q_true[i];
      qd[i] = qd_true[i] + 0.0;
    }
    started_ = true;
    return;
  }
  for (int i = 0; i < n_; ++i) {
    double v = q_true[i];
    if (eccentricity_[i] > 0.0) v += eccentricity_[i] * std::sin(q_true[i] + phase_[i]);
    if (noise_[i] > 0.0) v += noise_[i] * rng.Normal();
    if (step_[i] > 0.0) v = std::round(v / step_[i]) * step_[i];
    q[i] = v;
  }
  if (options_.velocity == SensorOptions::Velocity::kIdeal) {
    for (int i = 0; i < n_; ++i) {
      qd[i] = qd_true[i] + (vnoise_[i] > 0.0 ? vnoise_[i] * rng.Normal() : 0.0);
    }
  } else {
    // Element by element: whole-vector copies of these bounded vectors trip a false
    // -Wstringop-overflow in GCC 12.
    for (int i = 0; i < n_; ++i) {
      if (!started_) {
        last_q_[i] = q[i];
        velocity_[i] = 0.0;
      }
      const double raw = (q[i] - last_q_[i]) / sample_time_;
      velocity_[i] += alpha_ * (raw - velocity_[i]);
      last_q_[i] = q[i];
      qd[i] = velocity_[i];
    }
  }
  started_ = true;
}

}  // namespace passivearm
