// Operational-space control of a chain with passive joints (Arai & Tachi 1991, eq. 13-15).
//
// With M1, b1 the active rows and M2, b2 the passive rows of M q̈ + b = u, H = J⁻¹ split into
// H1 (columns of the n - r compensating coordinates x) and H2 (columns of the r controlled
// coordinates y), and a the PID command of eq. 15:
//   w  = H2 a - H J̇q̇  (computed as J⁻¹ (E_y a - J̇q̇), with H1 the only explicit columns of H)
//   ẍ  = -(M2 H1)⁻¹ (M2 w + b2)                       (eq. 13 with ÿ_d = a)
//   τ  = M1 (w + H1 ẍ) + b1                            (eq. 14, same value, fewer products)
// The passive rows then hold by construction, and ÿ = a (eq. 16) when the model is exact.
// Below `singularity_threshold` on the unit-free coupling measure the law does not divide and
// returns kDynamicSingularity with zero torque.
//
// `algorithm` chooses how eq. 14 is computed. kDense is the paper's form above, the reference.
// kRecursive solves the same n conditions on q̈ (ÿ = a, zero torque on the passive joints) by
// articulated-body passes (recursive_operational.hpp): O(n) for Cartesian y, no J⁻¹, so the
// compensating coordinates x and kinematic_threshold play no part, and a singular J with a
// regular coupling does not stop it. Its coupling measure is the recursion's own, |det G| /
// Π n_r (docs/equations.md): like the dense one unit-free, in [0, 1] and 0 at a singularity, but
// a different number away from it, so the same singularity_threshold refuses at a different
// distance; its crossing test is the sign of det G.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/pid.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/named_enum.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/operational_coupling.hpp"
#include "passivearm/model/recursive_operational.hpp"

namespace passivearm {

enum class OperationalAlgorithm { kDense, kRecursive };
constexpr std::array<NamedValue<OperationalAlgorithm>, 2> EnumNames(OperationalAlgorithm) {
  return {
      {{OperationalAlgorithm::kDense, "dense"}, {OperationalAlgorithm::kRecursive, "recursive"}}};
}

class OperationalController final : public TrackingController {
 public:
  struct Options : FeedbackOptions {
    // How eq. 14 is computed (see above): dense (the paper's form) or recursive (O(n)).
    OperationalAlgorithm algorithm = OperationalAlgorithm::kDense;
    // Names of the r controlled coordinates among the operational coordinates (e.g. {"y"}).
    std::vector<std::string> controlled = {"y"};
    // Coupling measure (SingularityReport::coupling_measure; the recursion's with kRecursive)
    // below which the law refuses. With kRecursive, 0 also skips the measure's passes.
    double singularity_threshold = 1e-3;
    // Jacobian measure (Hadamard ratio of J) below which the law refuses.
    double kinematic_threshold = 1e-6;

    // Throws InvalidInput naming the field.
    void Validate(const Model& model, const OperationalCoordinates& coordinates) const;
  };

  // `reference` gives y_d(t), one profile per controlled coordinate, in the order of
  // options.controlled. It may be null if only Compute() is used.
  OperationalController(const Model& model, const OperationalCoordinates& coordinates,
                        const Options& options, std::shared_ptr<const Reference> reference);

  // One step with an explicit desired y_d, ẏ_d, ÿ_d (size r) and integrator step dt.
  const ControlOutput& Compute(const Vector& q, const Vector& qd, const Vector& y_desired,
                               const Vector& yd_desired, const Vector& ydd_desired,
                               double dt) override;

  const OperationalCoordinates& coordinates() const { return coords_; }
  // Indices into p of the controlled (y) and compensating (x) coordinates.
  const IndexList& controlled() const { return coupling_.controlled; }
  const IndexList& compensating() const { return coupling_.compensating; }
  const Options& options() const { return options_; }

 private:
  const ControlOutput& ComputeRecursive(const Vector& q, const Vector& qd, const Vector& y_desired,
                                        const Vector& yd_desired, const Vector& ydd_desired,
                                        double dt);
  // Compute's end for two joints and one passive joint, from unit_ = E_y a − J̇q̇.
  const ControlOutput& FinishTwoJointsOnePassive();

  OperationalCoordinates coords_;
  Options options_;
  // Workspace, sized once: the coupling of eq. 13, then the rest of the step.
  CouplingData coupling_;
  RecursiveOperationalData recursive_;
  Vector w_, xdd_, qdd_, unit_;
};

}  // namespace passivearm
