#include "passivearm/sim/sensors.hpp"

#include <cmath>

#include "passivearm/error.hpp"

namespace passivearm {
namespace {

void CheckPerJoint(const std::vector<double>& v, int n, const char* field, bool positive_or_zero) {
  Require(v.empty() || v.size() == 1 || static_cast<int>(v.size()) == n, field,
          "0, 1 or " + std::to_string(n) + " entries", v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string f = std::string(field) + "[" + std::to_string(i) + "]";
    Require(std::isfinite(v[i]), f, "a finite number", v[i]);
    if (positive_or_zero) Require(v[i] >= 0.0, f, "a value >= 0", v[i]);
  }
}

// Fills `out` (size n) in place: returning a bounded vector by value trips a false
// -Wstringop-overflow in GCC 12.
void PerJoint(const std::vector<double>& v, int n, Vector& out) {
  out.setZero(n);
  for (int i = 0; i < n; ++i) {
    if (v.size() == 1) {
      out[i] = v[0];
    } else if (static_cast<int>(v.size()) == n) {
      out[i] = v[i];
    }
  }
}

}  // namespace

void SensorOptions::Validate(int n, double sample_time) const {
  CheckPerJoint(encoder_counts, n, "encoder_counts", true);
  CheckPerJoint(position_noise, n, "position_noise", true);
  CheckPerJoint(velocity_noise, n, "velocity_noise", true);
  Require(std::isfinite(velocity_cutoff) && velocity_cutoff > 0.0, "velocity_cutoff",
          "a frequency > 0 Hz", velocity_cutoff);
  Require(velocity_cutoff < 0.5 / sample_time, "velocity_cutoff",
          "a frequency below the Nyquist frequency " + std::to_string(0.5 / sample_time) + " Hz",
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
         velocity == Velocity::kIdeal;
}

Sensors::Sensors(int n, const SensorOptions& options, double sample_time)
    : n_(n), options_(options), sample_time_(sample_time) {
  options.Validate(n, sample_time);
  alpha_ = 1.0 - std::exp(-2.0 * M_PI * options.velocity_cutoff * sample_time);
  Vector counts;
  PerJoint(options.encoder_counts, n, counts);
  step_.resize(n);
  for (int i = 0; i < n; ++i) step_[i] = counts[i] > 0.0 ? 2.0 * M_PI / counts[i] : 0.0;
  PerJoint(options.position_noise, n, noise_);
  PerJoint(options.velocity_noise, n, vnoise_);
  last_q_.setZero(n);
  velocity_.setZero(n);
}

void Sensors::Measure(const Vector& q_true, const Vector& qd_true, Random& rng, Vector& q,
                      Vector& qd) {
  q.resize(n_);
  qd.resize(n_);
  for (int i = 0; i < n_; ++i) {
    double v = q_true[i];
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
