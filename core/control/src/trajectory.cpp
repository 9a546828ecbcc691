#include "passivearm/control/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "passivearm/model/error.hpp"

namespace passivearm {

StepProfile::StepProfile(double initial, double final_value, double t_step)
    : initial_(initial), final_(final_value), t_step_(t_step) {
  Require(std::isfinite(initial) && std::isfinite(final_value) && std::isfinite(t_step), "step",
          "finite initial, final and time", "a non-finite value");
}

ReferenceSample StepProfile::Evaluate(double t) const {
  return {t < t_step_ ? initial_ : final_, 0.0, 0.0};
}

PiecewiseLinearProfile::PiecewiseLinearProfile(std::vector<double> times,
                                               std::vector<double> values)
    : times_(std::move(times)), values_(std::move(values)) {
  Require(!times_.empty(), "points", "at least one point", 0);
  Require(times_.size() == values_.size(), "points", "as many values as times", values_.size());
  for (size_t k = 0; k < times_.size(); ++k) {
    Require(std::isfinite(times_[k]) && std::isfinite(values_[k]),
            "points[" + std::to_string(k) + "]", "finite time and value", "a non-finite value");
    if (k > 0) {
      Require(times_[k] > times_[k - 1], "points[" + std::to_string(k) + "]",
              "a time after " + NumberText(times_[k - 1]), times_[k]);
    }
  }
}

ReferenceSample PiecewiseLinearProfile::Evaluate(double t) const {
  if (t < times_.front()) return {values_.front(), 0.0, 0.0};
  if (t >= times_.back()) return {values_.back(), 0.0, 0.0};
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const size_t k = static_cast<size_t>(it - times_.begin()) - 1;
  const double slope = (values_[k + 1] - values_[k]) / (times_[k + 1] - times_[k]);
  return {values_[k] + slope * (t - times_[k]), slope, 0.0};
}

TrapezoidalProfile::TrapezoidalProfile(double start, double goal, double t_start,
                                       double max_velocity, double max_acceleration)
    : start_(start), goal_(goal), t_start_(t_start) {
  Require(max_velocity > 0.0 && std::isfinite(max_velocity), "max_velocity", "a finite value > 0",
          max_velocity);
  Require(max_acceleration > 0.0 && std::isfinite(max_acceleration), "max_acceleration",
          "a finite value > 0", max_acceleration);
  const double distance = std::abs(goal - start);
  sign_ = goal >= start ? 1.0 : -1.0;
  a_ = max_acceleration;
  v_ = std::min(max_velocity, std::sqrt(distance * max_acceleration));
  t_accel_ = v_ / a_;
  t_cruise_ = v_ > 0.0 ? (distance - v_ * t_accel_) / v_ : 0.0;
}

ReferenceSample TrapezoidalProfile::Evaluate(double t) const {
  const double s = t - t_start_;
  if (s <= 0.0) return {start_, 0.0, 0.0};
  const double t1 = t_accel_, t2 = t_accel_ + t_cruise_, t3 = t2 + t_accel_;
  double p, v, a;
  if (s < t1) {
    p = 0.5 * a_ * s * s, v = a_ * s, a = a_;
  } else if (s < t2) {
    p = 0.5 * a_ * t1 * t1 + v_ * (s - t1), v = v_, a = 0.0;
  } else if (s < t3) {
    const double u = t3 - s;
    p = std::abs(goal_ - start_) - 0.5 * a_ * u * u, v = a_ * u, a = -a_;
  } else {
    return {goal_, 0.0, 0.0};
  }
  return {start_ + sign_ * p, sign_ * v, sign_ * a};
}

PolynomialProfile::PolynomialProfile(double start, double goal, double t_start, double t_end)
    : start_(start), goal_(goal), t_start_(t_start), t_end_(t_end) {
  Require(t_end > t_start, "t_end", "a time after t_start = " + NumberText(t_start), t_end);
}

ReferenceSample PolynomialProfile::Evaluate(double t) const {
  if (t <= t_start_) return {start_, 0.0, 0.0};
  if (t >= t_end_) return {goal_, 0.0, 0.0};
  const double T = t_end_ - t_start_, s = (t - t_start_) / T, d = goal_ - start_;
  const double s2 = s * s, s3 = s2 * s;
  const double shape = s3 * (10.0 - 15.0 * s + 6.0 * s2);
  const double dshape = 30.0 * s2 * (1.0 - 2.0 * s + s2);
  const double ddshape = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2);
  return {start_ + d * shape, d * dshape / T, d * ddshape / (T * T)};
}

SinusoidProfile::SinusoidProfile(double start, double amplitude, double frequency, double t_start)
    : start_(start), amplitude_(amplitude), omega_(2 * M_PI * frequency), t_start_(t_start) {
  Require(std::isfinite(frequency) && frequency > 0.0, "frequency", "a frequency > 0 Hz",
          frequency);
  Require(std::isfinite(amplitude), "amplitude", "a finite amplitude", amplitude);
}

ReferenceSample SinusoidProfile::Evaluate(double t) const {
  if (t <= t_start_) return {start_, 0.0, 0.0};
  const double a = omega_ * (t - t_start_), h = 0.5 * amplitude_;
  return {start_ + h * (1.0 - std::cos(a)), h * omega_ * std::sin(a),
          h * omega_ * omega_ * std::cos(a)};
}

Reference::Reference(std::vector<std::shared_ptr<const ScalarProfile>> profiles)
    : profiles_(std::move(profiles)) {
  Require(static_cast<int>(profiles_.size()) <= kMaxJoints, "reference",
          "at most " + std::to_string(kMaxJoints) + " profiles", profiles_.size());
  for (size_t k = 0; k < profiles_.size(); ++k) {
    Require(profiles_[k] != nullptr, "reference[" + std::to_string(k) + "]", "a profile", "null");
  }
}

void Reference::Evaluate(double t, Vector& position, Vector& velocity, Vector& acceleration) const {
  const int r = size();
  position.resize(r);
  velocity.resize(r);
  acceleration.resize(r);
  for (int k = 0; k < r; ++k) {
    const ReferenceSample s = profiles_[k]->Evaluate(t);
    position[k] = s.position;
    velocity[k] = s.velocity;
    acceleration[k] = s.acceleration;
  }
}

}  // namespace passivearm
