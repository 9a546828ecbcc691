// What the controller sees: encoder angles (quantised, with additive noise) and velocities
// estimated from successive encoder samples by a filtered difference, unless the options say
// ideal. All randomness comes from the caller's seeded passivearm::Random.
#pragma once

#include <vector>

#include "passivearm/model/named_enum.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

struct SensorOptions {
  // Encoder counts per revolution, per joint; 0 = no quantisation. Empty: all ideal; one entry
  // applies to every joint. The reading is rounded to the nearest count.
  std::vector<double> encoder_counts;
  // Standard deviation of additive Gaussian noise on each joint angle, rad (empty: none).
  std::vector<double> position_noise;
  enum class Velocity {
    kIdeal,               // true q̇ (plus velocity_noise)
    kFilteredDifference,  // (q_k - q_{k-1}) / T through a first-order low-pass
  };
  Velocity velocity = Velocity::kIdeal;
  // Cut-off of the first-order low-pass on the difference quotient, Hz.
  double velocity_cutoff = 50.0;
  // Standard deviation of noise on the ideal velocity, rad/s (empty: none).
  std::vector<double> velocity_noise;
  // Encoder eccentricity: a disc mounted off its axis reads q + e sin(q + φ) (e the offset over
  // the track radius), once per revolution, before the counts. Amplitude e in rad per joint
  // (empty: none; one entry: every joint) and phase φ in rad.
  std::vector<double> eccentricity, eccentricity_phase;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("encoder_counts", &encoder_counts);
    a->Visit("position_noise", &position_noise);
    a->Visit("velocity", &velocity);
    a->Visit("velocity_cutoff", &velocity_cutoff);
    a->Visit("velocity_noise", &velocity_noise);
    a->Visit("eccentricity", &eccentricity);
    a->Visit("eccentricity_phase", &eccentricity_phase);
  }
  void Validate(int n, double sample_time) const;  // throws InvalidInput naming the field
  bool ideal() const;
};

constexpr std::array<NamedValue<SensorOptions::Velocity>, 2> EnumNames(SensorOptions::Velocity) {
  return {{{SensorOptions::Velocity::kIdeal, "ideal"},
           {SensorOptions::Velocity::kFilteredDifference, "filtered_difference"}}};
}

class Sensors {
 public:
  Sensors(int n, const SensorOptions& options, double sample_time);
  // One sample at t_k from the true state. The first call starts the velocity filter at rest.
  void Measure(const Vector& q_true, const Vector& qd_true, Random& rng, Vector& q, Vector& qd);

 private:
  int n_;
  SensorOptions options_;
  double sample_time_, alpha_;
  bool ideal_ = false;  // SensorOptions::ideal(): Measure copies the state
  Vector step_, noise_, vnoise_, eccentricity_, phase_, last_q_, velocity_;
  bool started_ = false;
};

}  // namespace passivearm
