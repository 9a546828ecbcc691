// Open-loop excitation for identification logs: a multi-sine torque on every active joint,
// τ_i(t) = A_i Σ_k sin(2π f_k t + φ_k) / K, k = 0..K-1, with Schroeder phases φ_k = -π k (k - 1) /
// K (low crest factor, so the torque stays within ±A_i). No feedback: the log shows the arm's own
// response. Its diagnostics are those of the joint-space coupling (eq. 5): det and measure of
// M21, the passive joints' rows of M on the active joints' columns (how strongly the torque
// reaches the passive joints), NaN while every passive joint is braked.
#pragma once

#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/model/link_states.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/small_lu.hpp"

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
  void UpdateDiagnostics(const Vector& q, const Vector& qd, JointMask engaged);
  // Workspace of the diagnostics, sized once.
  LinkStates links_;
  Matrix M_, M2_, active_columns_, M21_;
  Vector b_;
  SmallLu lu_;
};

}  // namespace passivearm
