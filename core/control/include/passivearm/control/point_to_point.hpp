// Point-to-point control with brakes (paper §2.2) as a planner plus a controller.
//
// Periods, in time order:
//   (i)   brakes ON: the compensating active joints φ accelerate at a constant rate to
//         `start_velocity` (toward their goals), the other active joints hold;
//   (ii)  brakes OFF: the joint-space law (eq. 5-7) takes ψ, all passive joints plus 2r - n
//         active ones, to their goals along quintics (zero velocity and acceleration at both
//         ends, arriving settle_fraction before the period ends) through the coupling, while
//         φ moves as eq. 5 dictates. With more passive joints
//         than actuators (or `sequential`), one stage per passive joint: only that joint's brake
//         is released, in joint order;
//   (iii) brakes ON: the active joints go to their goals along quintics that start from the
//         measured state (so the hand-over carries the velocity of period ii).
// Every period has its own PID, started from zero; the plan's brake schedule goes to the plant.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "passivearm/control/brake_engaged_controller.hpp"
#include "passivearm/control/brake_schedule.hpp"
#include "passivearm/control/controller.hpp"
#include "passivearm/control/feedback_options.hpp"
#include "passivearm/control/joint_space_controller.hpp"

namespace passivearm {

// A quintic from (p0, v0, a0) at t0 to (p1, v1, a1) at t1; constant outside.
class Quintic {
 public:
  Quintic() = default;
  Quintic(double t0, double p0, double v0, double a0, double t1, double p1, double v1, double a1);
  ReferenceSample Evaluate(double t) const;

 private:
  double t0_ = 0.0, t1_ = 1.0, c_[6] = {0, 0, 0, 0, 0, 0}, p1_ = 0.0, v1_ = 0.0;
};

class PointToPointController final : public Controller {
 public:
  struct Options : FeedbackOptions {
    std::vector<double> goal;      // joint angles, rad (size n)
    double accelerate_time = 0.2;  // s, period (i)
    double start_velocity = 0.5;   // rad/s reached by φ at the end of period (i)
    double passive_time = 1.0;     // s, period (ii), per stage
    double active_time = 1.0;      // s, period (iii)
    bool sequential = false;       // one passive joint per stage even if r >= n - r
    // Share of periods (ii) and (iii) spent holding the goal after the quintic arrives, so that
    // the PID settles before the brakes lock.
    double settle_fraction = 0.3;
    double singularity_threshold = 1e-3;
    void Validate(const Model& model) const;  // throws InvalidInput naming the field
  };

  PointToPointController(const Model& model, const Options& options, const Vector& q0);

  const ControlOutput& Step(double t, const Vector& q, const Vector& qd,
                            JointMask engaged) override;
  void Reset() override;

  // The brakes the plan needs, for the plant.
  const BrakeSchedule& brake_schedule() const { return schedule_; }
  double end_time() const { return stages_.back().end; }
  // Which period runs at t: 1, 2 or 3.
  int PeriodAt(double t) const;
  // Desired joint angles at t (for the record; size n).
  void DesiredAt(double t, Vector& q) const;

 private:
  struct Stage {
    int period = 1;
    double start = 0.0, end = 0.0;
    JointMask locked = 0;
    std::unique_ptr<TrackingController> law;
    IndexList joints;               // the joints whose references the law takes
    std::vector<Quintic> profiles;  // one per entry of `joints`, (re)planned at entry
  };
  void Enter(int stage, double t, const Vector& q, const Vector& qd);

  Model model_;
  Options options_;
  Vector q0_, goal_;
  std::vector<Stage> stages_;
  BrakeSchedule schedule_;
  int current_ = -1;
  SampleClock clock_;
  Vector yd_, ydv_, ydd_;
  ControlOutput hold_;
};

}  // namespace passivearm
