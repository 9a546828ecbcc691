// What every control law in passivearm shares: the status of a step, its output, and the
// Controller interface the digital loop (or a real arm's control thread) calls.
#pragma once

#include <memory>

#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/pid.hpp"
#include "passivearm/control/trajectory.hpp"
#include "passivearm/model/named_enum.hpp"
#include "passivearm/model/singularity_measure.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// A numerical outcome of a control step. Anything but kOk means the law did not divide: the
// torque is zero and the caller decides what to do (brake, switch coordinates, stop).
enum class ControlStatus {
  kOk = 0,
  kDynamicSingularity,    // normalised coupling measure below the threshold (det M2H1 ≈ 0)
  kKinematicSingularity,  // J (or the braked chain's Jacobian) is singular
  kInvalidMeasurement,    // non-finite q or q̇ (or wrong size)
};

constexpr std::array<NamedValue<ControlStatus>, 4> EnumNames(ControlStatus) {
  return {{{ControlStatus::kOk, "ok"},
           {ControlStatus::kDynamicSingularity, "dynamic singularity"},
           {ControlStatus::kKinematicSingularity, "kinematic singularity"},
           {ControlStatus::kInvalidMeasurement, "invalid measurement"}}};
}
const char* ToString(ControlStatus status);

struct ControlOutput {
  ControlStatus status = ControlStatus::kOk;
  Vector tau;        // n joint torques; 0 on passive joints, and everywhere unless status is kOk
  Vector command;    // r commanded accelerations of the controlled coordinates (eq. 15)
  Vector error;      // r position errors y_d - y
  Vector reference;  // r desired positions y_d
  Vector reference_velocity, reference_acceleration;  // r: ẏ_d, ÿ_d
  IndexList coordinate;  // r: index of each controlled coordinate in the law's coordinates
  SingularityReport singularity;
  bool saturated = false;       // a torque limit clipped the output this step
  bool request_brakes = false;  // the law asks for every brake to be engaged from now on

  // Sizes every vector once (n joints, r controlled coordinates), all zero; coordinate -1 unless
  // the law set it.
  void Resize(int n, int r);
  // Records the reference a step was computed for.
  void SetReference(const Vector& position, const Vector& velocity, const Vector& acceleration) {
    reference = position;
    reference_velocity = velocity;
    reference_acceleration = acceleration;
  }
};

class Controller {
 public:
  virtual ~Controller() = default;
  // One control step at time t from measured joint angles q and velocities q̇ (size n). Never
  // allocates, never returns NaN or Inf in tau. The reference is the one given at construction.
  virtual const ControlOutput& Step(double t, const Vector& q, const Vector& qd) = 0;
  // One step with an explicit desired y_d, ẏ_d, ÿ_d of the controlled coordinates (size r)
  // and integrator step dt, for callers that plan the reference themselves.
  virtual const ControlOutput& Compute(const Vector& q, const Vector& qd, const Vector& y_desired,
                                       const Vector& yd_desired, const Vector& ydd_desired,
                                       double dt) = 0;
  // Forget the integrator state and the time of the last step.
  virtual void Reset() = 0;
  // The PID on the controlled coordinates (for a bumpless hand-over between laws).
  virtual PidLaw& pid() = 0;
  // Replaces the θ of the law's model (adaptive control); false if the law has no model.
  // Allocation-free; θ must be finite and of the model's size.
  virtual bool SetParameters(const ParamVector& theta) {
    (void)theta;
    return false;
  }
  // The brakes engaged for the coming step (the digital loop calls it before every Step);
  // laws that do not care ignore it.
  virtual void SetEngaged(JointMask engaged) { (void)engaged; }
};

// The time step of a law's integrator from successive sample times (0 on the first sample, and
// whenever time does not advance).
class SampleClock {
 public:
  double Advance(double t) {
    double dt = started_ ? t - last_ : 0.0;
    if (!(dt > 0.0)) dt = 0.0;
    started_ = true;
    last_ = t;
    return dt;
  }
  void Reset() { started_ = false; }

 private:
  bool started_ = false;
  double last_ = 0.0;
};

// A law that follows a Reference on its r controlled coordinates: Step() evaluates the reference
// at t and calls Compute(); Reset() clears the PID and the clock.
class TrackingController : public Controller {
 public:
  const ControlOutput& Step(double t, const Vector& q, const Vector& qd) final;
  void Reset() override;
  PidLaw& pid() override { return pid_; }
  // The model whose θ the law uses (eq. 14's M and b), and a way to swap θ (adaptive control).
  const Model& model() const { return model_; }
  bool SetParameters(const ParamVector& theta) override {
    model_ = model_.WithTheta(theta);
    return true;
  }

 protected:
  // `reference` may be null when only Compute() is used; otherwise it must have one profile
  // per active joint of `model` (r controlled coordinates).
  TrackingController(std::shared_ptr<const Reference> reference, const Model& model);
  // What every tracking law sets up the same way: the output sized for n joints and r
  // controlled coordinates (`coordinate`: their indices), the per-joint torque limits and the
  // PID of eq. 15 / eq. 7 from `feedback`.
  void SetUpFeedback(const Model& model, const FeedbackOptions& feedback,
                     const IndexList& coordinate);

  Model model_;
  ControlOutput out_;
  PidLaw pid_;
  Vector torque_limits_;  // per joint, infinity where unlimited

 private:
  std::shared_ptr<const Reference> reference_;
  SampleClock clock_;
  Vector yd_, ydv_, ydd_;
};

}  // namespace passivearm
