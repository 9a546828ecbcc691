// Joint-space control of a chain with passive joints (Arai & Tachi 1991, eq. 5-7), optionally
// with some passive joints held by their brakes (sequential release, paper §2.2).
//
// Let F be the free joints (all but `locked`), P the free passive joints (m of them), and the
// r active joints split into ψ_A (r - m of them, controlled) and φ (m, compensating); ψ = P ∪ ψ_A
// follows a desired trajectory. With the rows of P and the columns of F, M21 = M(P, φ) must be
// non-singular:
//   φ̈ = -M21⁻¹ (M22 ψ̈'_d + b_P)                (eq. 5, M22 = M(P, ψ), ψ̈'_d from eq. 7)
//   τ  = (M q̈ + b)_A = (M12 - M11 M21⁻¹ M22) ψ̈'_d + b1 - M11 M21⁻¹ b2   (eq. 6)
// Locked joints have q̇ = q̈ = 0. With nothing locked this is the operational law for p = q.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/link_states.hpp"
#include "passivearm/model/small_lu.hpp"

namespace passivearm {

class JointSpaceController final : public TrackingController {
 public:
  struct Options : FeedbackOptions {
    // Names of the joints in ψ ("q2", ...): every free passive joint plus r - m active joints.
    // Empty: the free passive joints plus the first r - m active joints.
    std::vector<std::string> psi;
    // Passive joints held by their brakes while this law runs.
    JointMask locked = 0;
    double singularity_threshold = 1e-3;  // on σ_min(D M21) with D scaling the rows of M(P, F)

    void Validate(const Model& model) const;
    // ψ as resolved for `model` (the default filled in).
    std::vector<std::string> ResolvedPsi(const Model& model) const;
  };

  // `reference` gives ψ_d(t), one profile per joint of ψ in the order of ResolvedPsi(); it may
  // be null if only Compute() is used.
  JointSpaceController(const Model& model, const Options& options,
                       std::shared_ptr<const Reference> reference);

  const ControlOutput& Compute(const Vector& q, const Vector& qd, const Vector& psi_desired,
                               const Vector& psid_desired, const Vector& psidd_desired,
                               double dt) override;
  // Joint indices of ψ and φ.
  const IndexList& psi() const { return psi_; }
  const IndexList& phi() const { return phi_; }

 private:
  Options options_;
  IndexList psi_, phi_, free_passive_;
  LinkStates links_;
  Matrix M_, M2_, M21_;
  Vector b_, qd_locked_, qdd_;
  SmallLu lu_;
};

}  // namespace passivearm
