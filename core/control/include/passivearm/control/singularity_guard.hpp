// Operational control that survives dynamic singularities (the paper stops at "some algorithm
// to avoid these difficulties is necessary", §5.3).
//
// The guard runs the operational law on the primary controlled coordinates. When the unit-free
// coupling measure falls below `act_threshold` it acts by policy:
//   kStop   — nothing: the law refuses at its own threshold and the run stops with that status;
//   kSwitch — the paper's suggestion: control the alternate coordinates instead (y <-> x for the
//             2-link arm). The hand-over is bumpless: the alternate reference starts at the
//             measured position and velocity and comes smoothly to rest (a quintic over
//             `replan_time`), with the integral at zero; once the primary coordinates'
//             measure is back above `return_threshold` (hysteresis), the primary law takes over
//             again on a quintic from the measured state that rejoins the original reference
//             `replan_time` later;
//   kBrake  — engage every brake (ControlOutput::request_brakes) and hold the active joints where
//             they are by computed torque on the locked arm.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/control/brake_engaged_controller.hpp"
#include "passivearm/control/operational_controller.hpp"
#include "passivearm/control/point_to_point.hpp"
#include "passivearm/model/named_enum.hpp"

namespace passivearm {

class SingularityGuard final : public Controller, public ModelBasedLaw {
 public:
  enum class Policy { kStop, kSwitch, kBrake };
  struct Options {
    Policy policy = Policy::kSwitch;
    double act_threshold = 0.05;     // measure below which the policy acts
    double return_threshold = 0.15;  // primary measure above which a switch is undone
    double replan_time = 0.5;        // s, length of the re-planned quintics
    // Controlled coordinates after a switch; empty: the first r operational coordinates that
    // are not primary.
    std::vector<std::string> alternate;
    void Validate() const;  // throws InvalidInput naming the field
    // A given `alternate` names r operational coordinates, none of them among `controlled`
    // (InvalidInput naming alternate[k]); the guard checks it, and so may a caller whose policy
    // is stop (where it is not used, but still wrong).
    void ValidateAlternate(const OperationalCoordinates& coordinates,
                           const std::vector<std::string>& controlled, int r) const;
    // Config keys (the controller section): singularity_policy, alternate, act_threshold, ...
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit("singularity_policy", &policy);
      a->Visit("alternate", &alternate);
      a->Visit("act_threshold", &act_threshold);
      a->Visit("return_threshold", &return_threshold);
      a->Visit("replan_time", &replan_time);
    }
  };

  SingularityGuard(const Model& model, const OperationalCoordinates& coordinates,
                   const OperationalController::Options& law,
                   std::shared_ptr<const Reference> reference, const Options& options);

  const ControlOutput& Step(double t, const Vector& q, const Vector& qd,
                            JointMask engaged) override;
  void Reset() override;
  // Back to the primary law, which continues from the previous law's integral.
  void TakeOver(const ControlOutput& previous) override {
    Reset();
    primary_.TakeOver(previous);
  }
  // Every law the guard holds uses the same θ.
  void SetParameters(const ParamVector& theta) override {
    for (OperationalController* c : {&primary_, &alternate_}) c->SetParameters(theta);
    if (hold_) hold_->SetParameters(theta);
  }

  int switches() const { return switches_; }
  bool holding() const { return mode_ == Mode::kHold; }

 private:
  enum class Mode { kPrimary, kAlternate, kRejoin, kHold };
  // The coupling measure of `law`'s controlled coordinates at (q, q̇), whatever the law's
  // threshold (NaN where J is singular).
  double Measure(const OperationalController& law, const Vector& q, const Vector& qd,
                 CouplingData* data) const;

  Options options_;
  OperationalCoordinates coords_;
  std::shared_ptr<const Reference> reference_;
  OperationalController primary_, alternate_;
  CouplingData primary_coupling_, alternate_coupling_;  // for Measure
  std::unique_ptr<BrakeEngagedController> hold_;
  Mode mode_ = Mode::kPrimary;
  double mode_since_ = 0.0;
  int switches_ = 0;
  SampleClock clock_;
  std::vector<Quintic> replanned_;
  Vector hold_q_, hold_p_, yd_, ydv_, ydd_, p_, pd_, jdqd_;
  Matrix J_;
  ControlOutput out_;
};

const char* ToString(SingularityGuard::Policy policy);
constexpr std::array<NamedValue<SingularityGuard::Policy>, 3> EnumNames(SingularityGuard::Policy) {
  return {{{SingularityGuard::Policy::kStop, "stop"},
           {SingularityGuard::Policy::kSwitch, "switch"},
           {SingularityGuard::Policy::kBrake, "brake"}}};
}
SingularityGuard::Policy ParseSingularityPolicy(const std::string& name, const std::string& field);

}  // namespace passivearm
