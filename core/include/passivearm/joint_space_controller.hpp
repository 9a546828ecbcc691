// Joint-space control of a chain with passive joints (Arai & Tachi 1991, eq. 5-7).
//
// ψ: r joints, all passive joints plus 2r - n active ones, follow a desired trajectory;
// φ: the remaining n - r active joints compensate. With rows split active/passive and columns
// [φ, ψ], M21 = M2(:, φ) must be non-singular:
//   φ̈ = -M21⁻¹ (M22 ψ̈'_d + b2)                 (eq. 5, ψ̈'_d the PID command of eq. 7)
//   τ  = M1 q̈ + b1 = (M12 - M11 M21⁻¹ M22) ψ̈'_d + b1 - M11 M21⁻¹ b2   (eq. 6)
// This is the operational law with p = q (H = I, so M2 H1 = M21), and is built on it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/controller.hpp"
#include "passivearm/feedback_options.hpp"
#include "passivearm/operational_controller.hpp"

namespace passivearm {

class JointSpaceController final : public Controller {
 public:
  struct Options : FeedbackOptions {
    // Names of the r joints in ψ ("q2", ...). Empty: all passive joints plus the first
    // 2r - n active joints.
    std::vector<std::string> psi;
    double singularity_threshold = 1e-3;  // on σ_min(M21) / (‖M2‖_F ‖I_φ‖_F)

    void Validate(const Model& model) const;
    // ψ as resolved for `model` (the default filled in).
    std::vector<std::string> ResolvedPsi(const Model& model) const;
  };

  // `reference` gives ψ_d(t), one profile per joint of ψ in the order of ResolvedPsi().
  JointSpaceController(const Model& model, const Options& options,
                       std::shared_ptr<const Reference> reference);

  const ControlOutput& Step(double t, const Vector& q, const Vector& qd) override {
    return law_.Step(t, q, qd);
  }
  const ControlOutput& Compute(const Vector& q, const Vector& qd, const Vector& psi_desired,
                               const Vector& psid_desired, const Vector& psidd_desired,
                               double dt) {
    return law_.Compute(q, qd, psi_desired, psid_desired, psidd_desired, dt);
  }
  void Reset() override { law_.Reset(); }
  const Model& model() const { return law_.model(); }
  void SetParameters(const ParamVector& theta) { law_.SetParameters(theta); }
  PidLaw& pid() override { return law_.pid(); }
  // Joint indices of ψ (as indices into p = q).
  const IndexList& psi() const { return law_.controlled(); }

 private:
  static OperationalController::Options ToOperational(const Model& model, const Options& o);
  OperationalController law_;
};

}  // namespace passivearm
