#include "passivearm/control/point_to_point.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"
#include "passivearm/model/operational_coordinates.hpp"

namespace passivearm {

Quintic::Quintic(double t0, double p0, double v0, double a0, double t1, double p1, double v1,
                 double a1)
    : t0_(t0), t1_(t1), p1_(p1), v1_(v1) {
  PASSIVEARM_CHECK(t1 > t0);
  const double T = t1 - t0, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  c_[0] = p0;
  c_[1] = v0;
  c_[2] = 0.5 * a0;
  const double h = p1 - p0;
  c_[3] = (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
  c_[4] = (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
  c_[5] = (12 * h - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T5);
}

ReferenceSample Quintic::Evaluate(double t) const {
  if (t >= t1_) return {p1_ + v1_ * (t - t1_), v1_, 0.0};
  const double s = std::max(0.0, t - t0_);
  const double p = c_[0] + s * (c_[1] + s * (c_[2] + s * (c_[3] + s * (c_[4] + s * c_[5]))));
  const double v = c_[1] + s * (2 * c_[2] + s * (3 * c_[3] + s * (4 * c_[4] + s * 5 * c_[5])));
  const double a = 2 * c_[2] + s * (6 * c_[3] + s * (12 * c_[4] + s * 20 * c_[5]));
  return {p, v, a};
}

void PointToPointController::Options::Validate(const Model& model) const {
  const int n = model.dof();
  Require(static_cast<int>(goal.size()) == n, "goal", std::to_string(n) + " joint angles",
          goal.size());
  for (size_t i = 0; i < goal.size(); ++i) {
    Require(std::isfinite(goal[i]), "goal[" + std::to_string(i) + "]", "a finite angle", goal[i]);
  }
  Require(std::isfinite(accelerate_time) && accelerate_time > 0.0, "accelerate_time",
          "a time > 0 s", accelerate_time);
  Require(std::isfinite(start_velocity) && start_velocity >= 0.0, "start_velocity",
          "a speed >= 0 rad/s", start_velocity);
  Require(std::isfinite(passive_time) && passive_time > 0.0, "passive_time", "a time > 0 s",
          passive_time);
  Require(std::isfinite(active_time) && active_time > 0.0, "active_time", "a time > 0 s",
          active_time);
  Require(model.num_passive() >= 1, "robot", "at least one passive joint", 0);
  Require(std::isfinite(settle_fraction) && settle_fraction >= 0.0 && settle_fraction < 1.0,
          "settle_fraction", "a share in [0, 1)", settle_fraction);
  ValidateFeedback(model, model.num_active());
}

PointToPointController::PointToPointController(const Model& model, const Options& options,
                                               const Vector& q0)
    : model_(model), options_(options), q0_(q0) {
  options_.Validate(model);
  const int n = model.dof(), r = model.num_active();
  Require(q0.size() == n, "initial.q", std::to_string(n) + " joint angles", q0.size());
  goal_.resize(n);
  for (int i = 0; i < n; ++i) goal_[i] = options_.goal[i];
  JointMask passive = 0;
  for (int k = 0; k < model.num_passive(); ++k)
    passive |= JointMask{1} << model.passive_joints()[k];
  const FeedbackOptions& fb = options_;
  const OperationalCoordinates joints = OperationalCoordinates::JointAngles(model);

  auto braked_stage = [&](int period, double start, double end) {
    Stage s;
    s.period = period;
    s.start = start;
    s.end = end;
    s.locked = passive;
    BrakeEngagedController::Options o;
    static_cast<FeedbackOptions&>(o) = fb;
    s.law = std::make_unique<BrakeEngagedController>(model, joints, o, nullptr);
    s.joints = model.active_joints();
    s.profiles.resize(r);
    return s;
  };
  double t = 0.0;
  stages_.push_back(braked_stage(1, t, t + options_.accelerate_time));
  t += options_.accelerate_time;
  std::vector<JointMask> releases;
  if (options_.sequential || model.num_passive() > r) {
    for (int k = 0; k < model.num_passive(); ++k) {
      releases.push_back(passive & ~(JointMask{1} << model.passive_joints()[k]));
    }
  } else {
    releases.push_back(0);
  }
  for (JointMask locked : releases) {
    Stage s;
    s.period = 2;
    s.start = t;
    s.end = t + options_.passive_time;
    s.locked = locked;
    JointSpaceController::Options o;
    static_cast<FeedbackOptions&>(o) = fb;
    o.locked = locked;
    o.singularity_threshold = options_.singularity_threshold;
    auto law = std::make_unique<JointSpaceController>(model, o, nullptr);
    s.joints = law->psi();
    s.law = std::move(law);
    s.profiles.resize(r);
    stages_.push_back(std::move(s));
    t += options_.passive_time;
  }
  stages_.push_back(braked_stage(3, t, t + options_.active_time));
  std::vector<BrakePhase> phases;
  for (const Stage& s : stages_) {
    if (phases.empty() || phases.back().engaged != s.locked) phases.push_back({s.start, s.locked});
  }
  schedule_ = BrakeSchedule(phases, passive);
  hold_.tau.setZero(n);
  yd_.setZero(r);
  ydv_.setZero(r);
  ydd_.setZero(r);
}

int PointToPointController::PeriodAt(double t) const {
  for (const Stage& s : stages_) {
    if (t < s.end - 5e-10) return s.period;
  }
  return 3;
}

void PointToPointController::Reset() {
  current_ = -1;
  clock_.Reset();
  for (Stage& s : stages_) s.law->Reset();
}

void PointToPointController::Enter(int index, double t, const Vector& q, const Vector& qd) {
  Stage& s = stages_[index];
  s.law->Reset();
  const int r = model_.num_active();
  // The compensating active joints of period (ii), which period (i) gets moving.
  IndexList phi;
  for (const Stage& st : stages_) {
    if (st.period == 2) {
      phi = static_cast<const JointSpaceController&>(*st.law).phi();
      break;
    }
  }
  for (int k = 0; k < r; ++k) {
    const int j = s.joints[k];
    if (s.period == 1) {
      const bool moving = (phi.array() == j).any() && options_.start_velocity > 0.0;
      const double dir = goal_[j] >= q[j] ? 1.0 : -1.0;
      const double a = moving ? dir * options_.start_velocity / (s.end - s.start) : 0.0;
      const double T = s.end - s.start;
      // Constant acceleration from rest, written as the quintic with these end conditions.
      s.profiles[k] = Quintic(s.start, q[j], 0.0, a, s.end, q[j] + 0.5 * a * T * T, a * T, a);
    } else {
      const double arrive = t + (1.0 - options_.settle_fraction) * (s.end - t);
      s.profiles[k] = Quintic(t, q[j], qd[j], 0.0, std::max(arrive, t + 1e-6), goal_[j], 0.0, 0.0);
    }
  }
  current_ = index;
}

const ControlOutput& PointToPointController::Step(double t, const Vector& q, const Vector& qd,
                                                  JointMask) {
  int index = static_cast<int>(stages_.size()) - 1;
  for (int k = 0; k < static_cast<int>(stages_.size()); ++k) {
    if (t < stages_[k].end - 5e-10) {
      index = k;
      break;
    }
  }
  if (index != current_) Enter(index, t, q, qd);
  const double dt = clock_.Advance(t);
  Stage& s = stages_[index];
  const int r = model_.num_active();
  for (int k = 0; k < r; ++k) {
    const ReferenceSample ref = s.profiles[k].Evaluate(t);
    yd_[k] = ref.position;
    ydv_[k] = ref.velocity;
    ydd_[k] = ref.acceleration;
  }
  return s.law->Compute(q, qd, yd_, ydv_, ydd_, dt);
}

void PointToPointController::DesiredAt(double t, Vector& q) const {
  q = goal_;
  if (current_ < 0) {
    q = q0_;
    return;
  }
  // Joints not driven by the current stage's law stay where its plan leaves them: report the
  // goal for passive joints already positioned and the plan for the others.
  const Stage& s = stages_[current_];
  for (int k = 0; k < model_.num_active(); ++k) q[s.joints[k]] = s.profiles[k].Evaluate(t).position;
}

}  // namespace passivearm
