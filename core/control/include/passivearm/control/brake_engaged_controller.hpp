// Control while the brakes hold every passive joint: the arm is then a smaller rigid chain
// driven by its active joints alone, and computed-torque control applies.
//
// With q̇_P = q̈_P = 0 on the locked joints, r controlled coordinates y (by default the active
// joint angles; or tip coordinates, as in the paper's Fig. 6 where the initial acceleration of
// y is done with the brake ON) obey ÿ = J_yA q̈_A + (J̇q̇)_y, with J_yA the r x r block of J on
// the active columns. So q̈_A = J_yA⁻¹ (a - (J̇q̇)_y) and τ_A = (M q̈ + b)_A, a from eq. 15.
// The same PID structure as the operational law allows a bumpless hand-over at brake release.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/control/controller.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/small_lu.hpp"

namespace passivearm {

class BrakeEngagedController final : public TrackingController {
 public:
  struct Options : FeedbackOptions {
    // r controlled coordinates among `coordinates`. Empty: the active joint angles (the
    // coordinates must then include them).
    std::vector<std::string> controlled;
    double kinematic_threshold = 1e-6;  // on the Hadamard ratio of J_yA

    void Validate(const Model& model, const OperationalCoordinates& coordinates) const;
    std::vector<std::string> ResolvedControlled(const Model& model) const;
  };

  BrakeEngagedController(const Model& model, const OperationalCoordinates& coordinates,
                         const Options& options, std::shared_ptr<const Reference> reference);

  const ControlOutput& Compute(const Vector& q, const Vector& qd, const Vector& y_desired,
                               const Vector& yd_desired, const Vector& ydd_desired,
                               double dt) override;
  const IndexList& controlled() const { return controlled_; }

 private:
  OperationalCoordinates coords_;
  Options options_;
  IndexList controlled_;
  Matrix M_, J_, Jya_;
  Vector b_, p_, jdqd_, qd_locked_, qdd_;
  SmallLu lu_;
  LinkStates links_;
};

}  // namespace passivearm
