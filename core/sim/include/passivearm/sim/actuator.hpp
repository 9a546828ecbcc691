// The drive between the controller's command and the plant: torque limit, quantisation (a DAC
// step) and additive noise, per joint.
#pragma once

#include <vector>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/random.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

struct ActuatorOptions {
  std::vector<double> torque_limit;  // N m per joint (empty: none; one entry: every joint)
  double quantization = 0.0;         // N m step of the commanded torque (0: none)
  std::vector<double> noise;         // N m standard deviation per joint (empty: none)
  void Validate(int n) const;        // throws InvalidInput naming the field
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("torque_limit", &torque_limit);
    a->Visit("quantization", &quantization);
    a->Visit("noise", &noise);
  }
};

class Actuator {
 public:
  Actuator(int n, const ActuatorOptions& options);
  // Torque that acts on the plant for command u (entries of passive joints stay zero).
  void Apply(const Vector& u, JointMask active, Random& rng, Vector& applied) const;

 private:
  int n_;
  double quantization_;
  Vector limit_, noise_;
};

}  // namespace passivearm
