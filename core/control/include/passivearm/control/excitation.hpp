// Open-loop excitation for identification logs: a multi-sine torque on every active joint,
// τ_i(t) = A_i Σ_k sin(2π f_k t + φ_k) / K, k = 0..K-1, with Schroeder phases φ_k = -π k (k - 1) /
// K (low crest factor, so the torque stays within ±A_i). No feedback: the log shows the arm's own
// response.
#pragma once

#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/model/model.hpp"

namespace passivearm {

class ExcitationController final : public Controller {
 public:
  struct Options {
    std::vector<double> amplitude = {1.0};  // N m per active joint (or one for all)
    std::vector<double> frequencies = {0.3, 0.7, 1.3, 2.1, 3.4};  // Hz
    void Validate(const Model& model) const;  // throws InvalidInput naming the field
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit("excitation_amplitude", &amplitude);
      a->Visit("excitation_frequencies", &frequencies);
    }
  };
  ExcitationController(const Model& model, const Options& options);

  const ControlOutput& Step(double t, const Vector& q, const Vector& qd,
                            JointMask engaged) override;
  void Reset() override {}

 private:
  Model model_;
  Options options_;
  Vector amplitude_;
  ControlOutput out_;
};

}  // namespace passivearm
