// Reference trajectories for the controlled coordinates: position, velocity and acceleration
// of each coordinate as a function of time. Profiles are immutable and evaluate without
// allocating, so a controller can query them inside its control step.
#pragma once

#include <memory>
#include <vector>

#include "passivearm/model/types.hpp"

namespace passivearm {

struct ReferenceSample {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

class ScalarProfile {
 public:
  virtual ~ScalarProfile() = default;
  virtual ReferenceSample Evaluate(double t) const = 0;
};

// Holds `initial` before t_step and `final` from t_step on (velocity and acceleration zero).
class StepProfile final : public ScalarProfile {
 public:
  StepProfile(double initial, double final_value, double t_step);
  ReferenceSample Evaluate(double t) const override;

 private:
  double initial_, final_, t_step_;
};

// Linear interpolation through (time, value) points, constant before the first and after the
// last; velocity is piecewise constant (it jumps at the points), acceleration zero. A rise and
// fall at constant speed from rest (the paper's Fig. 6) is three or four points.
class PiecewiseLinearProfile final : public ScalarProfile {
 public:
  // Times strictly increasing; throws InvalidInput otherwise.
  PiecewiseLinearProfile(std::vector<double> times, std::vector<double> values);
  ReferenceSample Evaluate(double t) const override;

 private:
  std::vector<double> times_, values_;
};

// A point-to-point move from `start` to `goal` beginning at t_start with a trapezoidal velocity
// profile: acceleration `max_acceleration` up to `max_velocity`, cruise, symmetric braking
// (a triangle when the distance is too short to reach the cruise speed).
class TrapezoidalProfile final : public ScalarProfile {
 public:
  TrapezoidalProfile(double start, double goal, double t_start, double max_velocity,
                     double max_acceleration);
  ReferenceSample Evaluate(double t) const override;
  double end_time() const { return t_start_ + 2.0 * t_accel_ + t_cruise_; }

 private:
  double start_, goal_, t_start_, sign_, v_, a_, t_accel_, t_cruise_;
};

// Quintic from `start` to `goal` over [t_start, t_end] with zero velocity and acceleration at
// both ends.
class PolynomialProfile final : public ScalarProfile {
 public:
  PolynomialProfile(double start, double goal, double t_start, double t_end);
  ReferenceSample Evaluate(double t) const override;

 private:
  double start_, goal_, t_start_, t_end_;
};

// A smooth oscillation for persistent excitation: start + A (1 - cos 2πf (t - t_start)) / 2 for
// t > t_start (starts at rest, with zero velocity), start before.
class SinusoidProfile final : public ScalarProfile {
 public:
  SinusoidProfile(double start, double amplitude, double frequency, double t_start);
  ReferenceSample Evaluate(double t) const override;

 private:
  double start_, amplitude_, omega_, t_start_;
};

// One profile per controlled coordinate.
class Reference {
 public:
  Reference() = default;
  explicit Reference(std::vector<std::shared_ptr<const ScalarProfile>> profiles);
  int size() const { return static_cast<int>(profiles_.size()); }
  void Evaluate(double t, Vector& position, Vector& velocity, Vector& acceleration) const;
  const std::shared_ptr<const ScalarProfile>& profile(int k) const { return profiles_[k]; }

 private:
  std::vector<std::shared_ptr<const ScalarProfile>> profiles_;
};

}  // namespace passivearm
