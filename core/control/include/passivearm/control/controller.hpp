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
inline bool IsSingularity(ControlStatus status) {
  return status == ControlStatus::kDynamicSingularity ||
         status == ControlStatus::kKinematicSingularity;
}

struct ControlOutput {
  ControlStatus status = ControlStatus::kOk;
  Vector tau;        // n joint torques; 0 on passive joints, and everywhere unless status is kOk
  Vector command;    // r commanded accelerations of the controlled coordinates (eq. 15)
  Vector error;      // r position errors y_d - y
  Vector reference;  // r desired positions y_d
  Vector reference_velocity, reference_acceleration;  // r: ẏ_d, ÿ_d
  IndexList coordinate;  // r: index of each controlled coordinate in the law's coordinates
  Vector integral;       // r: the PID integral ∫e after the step (for a bumpless hand-over)
  SingularityReport singularity;
  bool saturated = false;       // a torque limit clipped the output this step
  bool request_brakes = false;  // the law asks for every brake to be engaged from now on
  // Why the law refused (a static string; empty while status is kOk).
  const char* refusal = "";

  // Sizes every vector once (n joints, r controlled coordinates), all zero; coordinate -1 unless
  // the law set it.
  void Resize(int n, int r);
  // Records the reference a step was computed for.
  void SetReference(const Vector& position, const Vector& velocity, const Vector& acceleration) {
    CopyEntries(position, reference);
    CopyEntries(velocity, reference_velocity);
    CopyEntries(acceleration, reference_acceleration);
  }
};

// What the sample loop calls: one Step per sample, a Reset to start over, and TakeOver when the
// Supervisor hands the arm from one law to another.
class Controller {
 public:
  virtual ~Controller() = default;
  // One control step at time t from measured joint angles q and velocities q̇ (size n), with
  // the brakes `engaged` for this step. Never allocates, never returns NaN or Inf in tau. The
  // reference is the one the law was built with.
  virtual const ControlOutput& Step(double t, const Vector& q, const Vector& qd,
                                    JointMask engaged) = 0;
  // Forget the integrator state and the time of the last step.
  virtual void Reset() = 0;
  // Start over as the successor of the law whose last output is `previous` (bumpless
  // hand-over): as Reset(), and a law with a PID continues from previous.integral where the
  // sizes match.
  virtual void TakeOver(const ControlOutput& previous) {
    (void)previous;
    Reset();
  }
};

// A law computed from a model's θ (eq. 14's M and b): adaptive control replaces θ between steps.
class ModelBasedLaw {
 public:
  virtual ~ModelBasedLaw() = default;
  // Allocation-free; θ must be finite and of the model's size.
  virtual void SetParameters(const ParamVector& theta) = 0;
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
class TrackingController : public Controller, public ModelBasedLaw {
 public:
  const ControlOutput& Step(double t, const Vector& q, const Vector& qd, JointMask engaged) final;
  // One step with an explicit desired y_d, ẏ_d, ÿ_d of the controlled coordinates (size r)
  // and integrator step dt, for callers that plan the reference themselves.
  virtual const ControlOutput& Compute(const Vector& q, const Vector& qd, const Vector& y_desired,
                                       const Vector& yd_desired, const Vector& ydd_desired,
                                       double dt) = 0;
  void Reset() override;
  void TakeOver(const ControlOutput& previous) override;
  // The PID on the controlled coordinates (eq. 15 / eq. 7).
  const PidLaw& pid() const { return pid_; }
  // The model whose θ the law uses (eq. 14's M and b).
  const Model& model() const { return model_; }
  void SetParameters(const ParamVector& theta) override { model_ = model_.WithTheta(theta); }

 protected:
  // `reference` may be null when only Compute() is used; otherwise it must have one profile
  // per active joint of `model` (r controlled coordinates).
  TrackingController(std::shared_ptr<const Reference> reference, const Model& model);
  // What every tracking law sets up the same way: the output sized for n joints and r
  // controlled coordinates (`coordinate`: their indices), the per-joint torque limits and the
  // PID of eq. 15 / eq. 7 from `feedback`.
  void SetUpFeedback(const Model& model, const FeedbackOptions& feedback,
                     const IndexList& coordinate);
  // The end of a step that produced torques: the integrator advance is kept unless a limit
  // clipped the torque (anti-windup), and the output reports the integral.
  void CommitFeedback() {
    if (!out_.saturated) pid_.Commit();
    CopyEntries(pid_.integral(), out_.integral);
  }
  // Ends a step without torque: zero torque, `status` and why.
  const ControlOutput& Refuse(ControlStatus status, const char* why) {
    out_.tau.setZero();
    out_.status = status;
    out_.refusal = why;
    return out_;
  }
  // The sign of det J and of the coupling determinant at the last step that passed the
  // thresholds is remembered until Reset(): a sign change means the arm crossed a singular set
  // between two samples, where no measure was ever small. Returns the status to refuse with
  // (kOk: no crossing) and records this step's signs.
  ControlStatus CheckCrossing(double det_jacobian, double det_coupling);
  // True if the joint accelerations `qdd` or the unclipped torques `tau` are beyond
  // FeedbackOptions::max_joint_acceleration or divergence_factor times the torque limits.
  bool Diverges(const Vector& qdd, const Vector& tau) const;
  // The end of a step whose torques are in out_.tau, with joint accelerations `qdd`: a diverging
  // step is refused with `diverged` (the law's name in the message: "the <law> diverges: ..."),
  // any other is clipped to the limits, its feedback committed and reported ok.
  const ControlOutput& FinishStep(const Vector& qdd, ControlStatus diverged, const char* why);

  Model model_;
  ControlOutput out_;
  PidLaw pid_;
  Vector torque_limits_;  // per joint, infinity where unlimited

 private:
  std::shared_ptr<const Reference> reference_;
  SampleClock clock_;
  double max_joint_acceleration_ = 0.0, divergence_factor_ = 0.0;
  double last_det_jacobian_ = 0.0, last_det_coupling_ = 0.0;  // 0: no step since Reset()
  Vector yd_, ydv_, ydd_;
};

}  // namespace passivearm
