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
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/pid.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/operational_coupling.hpp"

namespace passivearm {

class OperationalController final : public TrackingController {
 public:
  struct Options : FeedbackOptions {
    // Names of the r controlled coordinates among the operational coordinates (e.g. {"y"}).
    std::vector<std::string> controlled = {"y"};
    // Coupling measure (SingularityReport::coupling_measure) below which the law refuses.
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
  OperationalCoordinates coords_;
  Options options_;
  // Workspace, sized once: the coupling of eq. 13, then the rest of the step.
  CouplingData coupling_;
  Vector w_, xdd_, qdd_, unit_;
};

}  // namespace passivearm
