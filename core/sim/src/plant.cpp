#include "passivearm/sim/plant.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/articulated_dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/per_joint.hpp"
#include "passivearm/model/small_lu.hpp"
#include "passivearm/model/two_link_dynamics.hpp"
#include "passivearm/sim/runge_kutta.hpp"

namespace passivearm {

void DriveDynamics::Validate(const Model& model) const {
  const int n = model.dof();
  ValidatePerJoint(ripple, n, "ripple", 0.0, false, "an amplitude >= 0 N m");
  ValidatePerJoint(ripple_cycles, n, "ripple_cycles", 0.0, true, "periods per revolution > 0");
  ValidatePerJoint(ripple_phase, n, "ripple_phase", -INFINITY, false, "a phase");
  if (ripple.size() == static_cast<size_t>(n)) {
    for (int i = 0; i < n; ++i) {
      Require(model.is_active(i) || ripple[i] == 0.0, "ripple[" + std::to_string(i) + "]",
              "0 on a passive joint (no motor)", ripple[i]);
    }
  }
  Require(std::isfinite(current_bandwidth) && current_bandwidth >= 0.0, "current_bandwidth",
          "a bandwidth >= 0 Hz (0: ideal)", current_bandwidth);
  ValidatePerJoint(gear_stiffness, n, "gear_stiffness", 0.0, false, "a stiffness >= 0 N m/rad");
  ValidatePerJoint(gear_damping, n, "gear_damping", 0.0, false, "a damping >= 0 N m s/rad");
  ValidatePerJoint(backlash, n, "backlash", 0.0, false, "a play >= 0 rad");
  Vector k, d, play;
  ExpandPerJoint(gear_stiffness, n, 0.0, k);
  ExpandPerJoint(gear_damping, n, 0.0, d);
  ExpandPerJoint(backlash, n, 0.0, play);
  for (int i = 0; i < n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (!model.is_active(i)) {
      // One entry stands for every active joint; a list of n must say 0 on passive ones.
      if (gear_stiffness.size() == static_cast<size_t>(n)) {
        Require(k[i] == 0.0, "gear_stiffness" + at, "0 on a passive joint (no gear)", k[i]);
      }
      continue;
    }
    if (k[i] == 0.0) {
      Require(d[i] == 0.0, "gear_damping" + at, "0 on a joint with a rigid gear (gear_stiffness 0)",
              d[i]);
      Require(play[i] == 0.0, "backlash" + at, "0 on a joint with a rigid gear (gear_stiffness 0)",
              play[i]);
      continue;
    }
    const double rotor = model.theta()[StandardIndex(i, StandardParam::kRotor)];
    Require(rotor > 0.0, "gear_stiffness" + at,
            "a joint whose rotor_inertia is > 0 (the rotor sits behind the spring)",
            "rotor_inertia " + NumberText(rotor));
  }
}

void PlantOptions::Validate() const {
  integrator.Validate();
  Require(std::isfinite(brake_torque) && brake_torque > 0.0, "brake_torque", "a torque > 0 N m",
          brake_torque);
  Require(std::isfinite(brake_smoothing) && brake_smoothing > 0.0, "brake_smoothing",
          "a velocity > 0 rad/s", brake_smoothing);
  Require(std::isfinite(lock_velocity) && lock_velocity > 0.0, "lock_velocity",
          "a velocity > 0 rad/s", lock_velocity);
}

namespace {

int CountJoints(JointMask mask) {
  int count = 0;
  for (; mask; mask &= mask - 1) ++count;
  return count;
}

// The joints whose stiction uses `kind`.
JointMask StictionOf(const Model& model, StictionModel kind) {
  JointMask mask = 0;
  for (int i = 0; i < model.dof(); ++i) {
    const JointMask bit = JointMask{1} << i;
    if ((model.stiction_joints() & bit) && model.stiction(i).model == kind) mask |= bit;
  }
  return mask;
}

// Active joints with gear_stiffness > 0 (validates the drive first: it sizes the state).
int CompliantJoints(const Model& model, const DriveDynamics& drive) {
  drive.Validate(model);
  Vector k;
  ExpandPerJoint(drive.gear_stiffness, model.dof(), 0.0, k);
  int count = 0;
  for (int i = 0; i < model.dof(); ++i) count += model.is_active(i) && k[i] > 0.0;
  return count;
}

}  // namespace

Plant::Plant(const Model& model, const PlantOptions& options, double t0, const Vector& q0,
             const Vector& qd0, JointMask engaged)
    : model_(model),
      options_(options),
      n_(model.dof()),
      nz_(CountJoints(StictionOf(model, StictionModel::kLuGre))),
      nsw_(CountJoints(StictionOf(model, StictionModel::kSwitching))),
      nl_(options.drive.current_bandwidth > 0.0 ? model.num_active() : 0),
      nc_(CompliantJoints(model, options.drive)),
      size_(2 * model.dof() + nz_ + nl_ + 2 * nc_ + (nl_ > 0 ? 1 : 0) +
            (options.track_energy ? 1 : 0)),
      t_(t0),
      integrator_(size_, this, (options.Validate(), options.integrator), nsw_) {
  if (!options.track_energy) work_loss_ = std::numeric_limits<double>::quiet_NaN();
  Require(q0.size() == n_, "initial.q", std::to_string(n_) + " joint angles", q0.size());
  Require(qd0.size() == n_, "initial.qd", std::to_string(n_) + " joint velocities", qd0.size());
  Require(q0.allFinite() && qd0.allFinite(), "initial", "finite q and qd", "a non-finite value");
  for (int k = 0; k < model.num_passive(); ++k)
    passive_mask_ |= JointMask{1} << model.passive_joints()[k];
  Require((engaged & ~passive_mask_) == 0, "brakes", "brakes on passive joints only",
          "a brake on an active joint");
  q_ = q0;
  qd_ = qd0;
  u_.setZero(n_);
  z_.setZero(n_);
  tau_.setZero(n_);
  const JointMask lugre = StictionOf(model, StictionModel::kLuGre);
  switching_ = StictionOf(model, StictionModel::kSwitching);
  for (int i = 0, k = 0, e = 0; i < n_; ++i) {
    bristle_of_[i] = (lugre >> i) & 1u ? 2 * n_ + k++ : -1;
    if ((switching_ >> i) & 1u) switch_of_[e++] = i;
    direction_[i] = qd0[i] < 0.0 ? -1.0 : 1.0;
  }
  ExpandPerJoint(options.drive.ripple, n_, 0.0, ripple_);
  ExpandPerJoint(options.drive.ripple_cycles, n_, 1.0, cycles_);
  ExpandPerJoint(options.drive.ripple_phase, n_, 0.0, phase_);
  ExpandPerJoint(options.drive.gear_stiffness, n_, 0.0, stiffness_);
  ExpandPerJoint(options.drive.gear_damping, n_, 0.0, gear_damping_);
  ExpandPerJoint(options.drive.backlash, n_, 0.0, play_);
  play_ *= 0.5;
  for (int i = 0, k = 0, c = 0; i < n_; ++i) {
    if (!model.is_active(i)) {  // one entry for every joint: the active ones
      ripple_[i] = stiffness_[i] = gear_damping_[i] = play_[i] = 0.0;
    }
    torque_of_[i] = nl_ > 0 && model.is_active(i) ? 2 * n_ + nz_ + k++ : -1;
    rotor_of_[i] = stiffness_[i] > 0.0 ? 2 * n_ + nz_ + nl_ + 2 * c++ : -1;
    if (rotor_of_[i] >= 0) rotor_off_ |= JointMask{1} << i;
  }
  if (nl_ > 0) work_in_state_ = 2 * n_ + nz_ + nl_ + 2 * nc_;
  drive_dynamics_ = nl_ > 0 || nc_ > 0 || ripple_.cwiseAbs().maxCoeff() > 0.0;
  two_rigid_links_ = n_ == 2 && !drive_dynamics_ && nz_ == 0 && nsw_ == 0;
  PASSIVEARM_CHECK(!two_rigid_links_ || size_ == 4 + (options_.track_energy ? 1 : 0));
  theta_ = q0;
  thetad_ = qd0;
  engaged_ = engaged;
  for (int i = 0; i < n_; ++i) {
    if (engaged & (JointMask{1} << i)) {
      Require(qd0[i] == 0.0, "initial.qd[" + std::to_string(i) + "]",
              "0 on a joint whose brake is engaged at the start", qd0[i]);
    }
  }
  locked_ = engaged;
  // A sticking joint that starts at rest starts stuck (Advance lets it break away if the
  // torque on it is above its static level).
  for (int i = 0; i < n_; ++i) {
    const JointMask bit = JointMask{1} << i;
    if ((switching_ & bit) && !(locked_ & bit) && qd0[i] == 0.0) stuck_ |= bit;
  }
  hold_.setZero(n_);
  f_.setZero(n_);
  net_.setZero(n_);
  qd_free_.setZero(n_);
  articulated_.qdd.setZero(n_);
  articulated_.holding.setZero(n_);
}

void Plant::SetTorque(const Vector& u) {
  PASSIVEARM_CHECK(u.size() == n_);
  for (int i = 0; i < n_; ++i) {
    const double v = (passive_mask_ & (JointMask{1} << i)) ? 0.0 : u[i];
    if (v != u_[i]) {
      u_[i] = v;
      restart_ = true;
    }
  }
}

void Plant::HoldJoints(JointMask joints, JointMask* into) {
  const JointMask held = locked_ | stuck_;
  *into |= joints;
  joints &= ~held;
  if (!joints) return;
  // Impulse on the newly locked joints only: the momentum of the rows that stay free is kept.
  Matrix M;
  InertiaMatrix(model_, q_, M);
  TakeRotorsOff(M);  // a compliant joint's rotor is behind its spring: no impulse reaches it
  const double before = 0.5 * qd_.dot(M * qd_);
  const JointMask now_locked = held | joints;
  int free_joints[kMaxJoints], nf = 0;
  for (int i = 0; i < n_; ++i) {
    if (!(now_locked & (JointMask{1} << i))) free_joints[nf++] = i;
  }
  Vector dv = Vector::Zero(n_);
  if (nf > 0) {
    Matrix Mff(nf, nf);
    Vector rhs(nf), x;
    for (int a = 0; a < nf; ++a) {
      double s = 0.0;
      for (int i = 0; i < n_; ++i) {
        if (joints & (JointMask{1} << i)) s += M(free_joints[a], i) * qd_[i];
      }
      rhs[a] = s;
      for (int c = 0; c < nf; ++c) Mff(a, c) = M(free_joints[a], free_joints[c]);
    }
    SmallLu lu;
    lu.Compute(Mff);
    lu.Solve(rhs, x);
    for (int a = 0; a < nf; ++a) dv[free_joints[a]] = x[a];
  }
  for (int i = 0; i < n_; ++i) {
    if (joints & (JointMask{1} << i)) {
      qd_[i] = 0.0;
    } else {
      qd_[i] += dv[i];
    }
  }
  lock_loss_ += before - 0.5 * qd_.dot(M * qd_);
  restart_ = true;
}

void Plant::SetBrakes(JointMask engaged) {
  PASSIVEARM_CHECK((engaged & ~passive_mask_) == 0);
  const JointMask released = engaged_ & ~engaged;
  const JointMask newly = engaged & ~engaged_;
  engaged_ = engaged;
  if (released) {
    locked_ &= ~released;
    stuck_ |= released & switching_;  // at rest: stuck until the torque on it breaks it away
    restart_ = true;
  }
  if (newly) {
    if (options_.engage == BrakeEngageMode::kInstantLock) {
      HoldJoints(newly, &locked_);
    } else {
      // A joint already at rest locks at once; a moving one slips until it is slow enough.
      JointMask slow = 0;
      for (int i = 0; i < n_; ++i) {
        if ((newly & (JointMask{1} << i)) && std::abs(qd_[i]) < options_.lock_velocity) {
          slow |= JointMask{1} << i;
        }
      }
      HoldJoints(slow, &locked_);
      restart_ = true;
    }
  }
}

void Plant::SetModel(const Model& model) {
  PASSIVEARM_CHECK(model.dof() == n_);
  PASSIVEARM_CHECK(model.stiction_joints() == model_.stiction_joints());
  model_ = model;
  restart_ = true;
}

void Plant::PackState(double* y) const {
  for (int i = 0; i < n_; ++i) {
    y[i] = q_[i];
    y[n_ + i] = qd_[i];
    if (bristle_of_[i] >= 0) y[bristle_of_[i]] = z_[i];
    if (torque_of_[i] >= 0) y[torque_of_[i]] = tau_[i];
    if (rotor_of_[i] >= 0) {
      y[rotor_of_[i]] = theta_[i];
      y[rotor_of_[i] + 1] = thetad_[i];
    }
  }
  if (work_in_state_ >= 0) y[work_in_state_] = work_in_;
  if (options_.track_energy) y[size_ - 1] = work_loss_;
}

bool Plant::Advance(double t_next) {
  if (options_.engage == BrakeEngageMode::kFiniteTorque) {
    // Slipping brakes that have slowed the joint enough lock now.
    JointMask slow = 0;
    for (int i = 0; i < n_; ++i) {
      const JointMask bit = JointMask{1} << i;
      if ((engaged_ & bit) && !(locked_ & bit) && std::abs(qd_[i]) < options_.lock_velocity) {
        slow |= bit;
      }
    }
    HoldJoints(slow, &locked_);
  }
  constexpr int kMaxEvents = 1000;
  for (int events = 0;; ++events) {
    if (restart_) {
      if (nsw_ > 0) BreakAway(0);
      PackState(state_);
      if (!integrator_.Reset(t_, state_)) {
        error_ = integrator_.error();
        return false;
      }
      restart_ = false;
    }
    double reached = t_next;
    if (!integrator_.AdvanceToEvent(t_next, state_, &reached)) {
      error_ = integrator_.error();
      return false;
    }
    if (!TakeState(reached)) return false;
    if (nsw_ > 0) {
      JointMask stopped = 0, breaking = 0;
      for (int k = 0; k < nsw_; ++k) {
        if (!integrator_.event(k)) continue;
        const JointMask bit = JointMask{1} << switch_of_[k];
        (stuck_ & bit ? breaking : stopped) |= bit;
      }
      if (stopped | breaking) {
        // A sliding joint came to rest: held (it stays if the torque on it is below its
        // static level, else it reverses); a stuck one reached its static level: it slides.
        if (events >= kMaxEvents) {
          error_ = "more than " + std::to_string(kMaxEvents) +
                   " stick/slip events in one interval, at t = " + NumberText(t_, 6);
          return false;
        }
        ++friction_events_;
        last_friction_event_ = t_;
        HoldJoints(stopped, &stuck_);
        BreakAway(breaking);
        restart_ = true;
      }
    }
    if (reached >= t_next) return true;
  }
}

bool Plant::TakeState(double t) {
  const JointMask held = locked_ | stuck_;
  double zero = 0.0;  // FinitenessTerm summed: 0 while every value is finite
  for (int i = 0; i < n_; ++i) {
    const int r = rotor_of_[i];
    // Without a current loop u is held, so ∫ θ̇ᵀu dt = uᵀ Δθ; with one it is a state.
    if (work_in_state_ < 0) work_in_ += u_[i] * (state_[r >= 0 ? r : i] - theta_[i]);
    q_[i] = state_[i];
    qd_[i] = (held & (JointMask{1} << i)) ? 0.0 : state_[n_ + i];
    theta_[i] = r >= 0 ? state_[r] : q_[i];
    thetad_[i] = r >= 0 ? state_[r + 1] : qd_[i];
    if (bristle_of_[i] >= 0) z_[i] = state_[bristle_of_[i]];
    tau_[i] = torque_of_[i] >= 0 ? state_[torque_of_[i]] : u_[i];
    zero += (FinitenessTerm(q_[i]) + FinitenessTerm(qd_[i])) +
            (FinitenessTerm(z_[i]) + FinitenessTerm(thetad_[i]));
  }
  if (work_in_state_ >= 0) work_in_ = state_[work_in_state_];
  if (options_.track_energy) work_loss_ = state_[size_ - 1];
  t_ = t;
  if (zero != 0.0) {
    error_ = "the plant state became non-finite at t = " + NumberText(t, 6);
    return false;
  }
  return true;
}

void Plant::BreakAway(JointMask forced) {
  // Release, one round at a time, the stuck joints whose holding torque exceeds their static
  // level (and `forced`, which reached it at an event): each slides against that torque.
  // Releasing one changes the others' holding torques, hence the rounds.
  for (int round = 0; round <= nsw_; ++round) {
    const JointMask candidates = stuck_ & ~locked_;
    if (!candidates) return;
    PackState(state_);
    if (Evaluate(t_, state_, root_ydot_) < 0) return;  // singular: the integrator will say so
    HoldingTorques(hold_);
    JointMask release = 0;
    for (int i = 0; i < n_; ++i) {
      const JointMask bit = JointMask{1} << i;
      if (!(candidates & bit)) continue;
      if ((forced & bit) || std::abs(hold_[i]) > model_.stiction(i).static_torque) {
        release |= bit;
        direction_[i] = hold_[i] > 0.0 ? -1.0 : 1.0;
      }
    }
    if (!release) return;
    stuck_ &= ~release;
    forced = 0;
    restart_ = true;
  }
}

void Plant::HoldingTorques(Vector& hold) const { hold = articulated_.holding; }

int Plant::EvaluateRoots(double t, const double* y, double* g) noexcept {
  if (stuck_ & ~locked_) {
    const int f = Evaluate(t, y, root_ydot_);
    if (f < 0) return f;
    HoldingTorques(hold_);
  }
  for (int k = 0; k < nsw_; ++k) {
    const int i = switch_of_[k];
    const JointMask bit = JointMask{1} << i;
    if (locked_ & bit) {
      g[k] = 1.0;  // braked: no event
    } else if (stuck_ & bit) {
      g[k] = model_.stiction(i).static_torque - std::abs(hold_[i]);
    } else {
      g[k] = direction_[i] * y[n_ + i];
    }
  }
  return 0;
}

[[gnu::always_inline]] inline int Plant::EvaluateTwoRigidLinks(const double* y,
                                                               double* ydot) noexcept {
  const JointMask held = locked_;  // nothing sticks without stiction
  double qd[2], f[2], net[2];
  for (int i = 0; i < 2; ++i) {
    qd[i] = (held >> i) & 1u ? 0.0 : y[2 + i];
    f[i] = JointFriction(model_, i, qd[i]);
    f_[i] = f[i];
    net[i] = u_[i] - f[i];
  }
  bool valid;
  const TwoLinkAccelerations a =
      TwoLinkFreeAccelerations(model_, y[0], y[1], qd[0], qd[1], net[0], net[1], held, 0,
                               articulated_.holding.data(), &valid);
  if (!valid) return -1;
  ydot[0] = qd[0];
  ydot[1] = qd[1];
  ydot[2] = a.qdd1;
  ydot[3] = a.qdd2;
  // Non-finite rates are recoverable (the integrator retries smaller): one test of all of them.
  double zero = (FinitenessTerm(qd[0]) + FinitenessTerm(qd[1])) +
                (FinitenessTerm(a.qdd1) + FinitenessTerm(a.qdd2));
  if (options_.track_energy) {
    ydot[4] = (0.0 + qd[0] * f[0]) + qd[1] * f[1];
    zero += FinitenessTerm(ydot[4]);
  }
  return zero == 0.0 ? 0 : 1;
}

bool Plant::FusedRk4Step(double t0, double h, double* y, int* code) noexcept {
  if (!two_rigid_links_ || (engaged_ & ~locked_)) return false;
  // A functor whose call is always inline: GCC leaves a lambda's out of line in four stages.
  struct TwoRigidLinks {
    Plant* plant;
    [[gnu::always_inline]] int operator()(double, const double* x, double* xdot) const {
      return plant->EvaluateTwoRigidLinks(x, xdot);
    }
  } evaluate{this};
  // q, q̇ and the tracked energy, if any (size_ is 4 or 5 here, checked at construction)
  double k1[5], k2[5], k3[5], k4[5], tmp[5];
  *code = size_ == 4 ? Rk4Step<4>(evaluate, 4, t0, h, y, k1, k2, k3, k4, tmp)
                     : Rk4Step<5>(evaluate, 5, t0, h, y, k1, k2, k3, k4, tmp);
  return true;
}

int Plant::Evaluate(double /*t*/, const double* y, double* ydot) noexcept {
  if (two_rigid_links_ && !(engaged_ & ~locked_)) return EvaluateTwoRigidLinks(y, ydot);
  const int n = n_;
  const Eigen::Map<const Vector> q(y, n);
  // Held joints (braked or stuck) do not move, whatever the integrator's velocity state holds.
  const JointMask held = locked_ | stuck_;
  const double* velocity = y + n;
  if (held) {
    for (int i = 0; i < n; ++i) qd_free_[i] = (held & (JointMask{1} << i)) ? 0.0 : y[n + i];
    velocity = qd_free_.data();
  }
  const Eigen::Map<const Vector> qd(velocity, n);
  // f_, qd_free_ and net_ are sized n at construction.
  for (int i = 0; i < n; ++i) f_[i] = JointFriction(model_, i, velocity[i]);
  if (nz_ > 0 || nsw_ > 0) Stiction(y, qd, ydot);
  double brake_power = 0.0, drive_power = 0.0, gear_power = 0.0;
  const JointMask slipping = engaged_ & ~locked_;
  const bool dynamics = drive_dynamics_;
  if (slipping || dynamics) {
    drive_ = u_;
    for (int i = 0; i < n; ++i) {
      if (torque_of_[i] >= 0) {
        const double tau = y[torque_of_[i]];
        ydot[torque_of_[i]] = 2.0 * M_PI * options_.drive.current_bandwidth * (u_[i] - tau);
        drive_[i] = tau;
      }
      const int r = rotor_of_[i];
      const double motor = r >= 0 ? y[r] : q[i], motor_speed = r >= 0 ? y[r + 1] : qd[i];
      drive_power += motor_speed * drive_[i];
      if (ripple_[i] != 0.0) drive_[i] += ripple_[i] * std::sin(cycles_[i] * motor + phase_[i]);
      if (r >= 0) {
        // The rotor takes the motor's torque; the link gets the gear's.
        const double gear = GearTorque(i, motor - q[i], motor_speed - qd[i], &gear_power);
        ydot[r] = motor_speed;
        ydot[r + 1] = (drive_[i] - gear) / model_.theta()[StandardIndex(i, StandardParam::kRotor)];
        drive_[i] = gear;
      }
      if (slipping & (JointMask{1} << i)) {
        const double tb = options_.brake_torque * std::tanh(qd[i] / options_.brake_smoothing);
        drive_[i] -= tb;
        brake_power += qd[i] * tb;
      }
    }
  }
  if (work_in_state_ >= 0) ydot[work_in_state_] = drive_power;
  // The joint torques less friction, element by element: f_ was just stored one element at a
  // time, and a vector load of it would wait for both stores.
  const Vector& drive = slipping || dynamics ? drive_ : u_;
  for (int i = 0; i < n; ++i) net_[i] = drive[i] - f_[i];
  if (!ArticulatedForwardDynamics(model_, q, qd, net_, held, rotor_off_, &articulated_)) return -1;
  const Vector& qdd = articulated_.qdd;
  double power_loss = brake_power + gear_power;
  for (int i = 0; i < n; ++i) {
    ydot[i] = qd[i];
    ydot[n + i] = qdd[i];
    if (options_.track_energy) power_loss += qd[i] * f_[i];
  }
  if (options_.track_energy) ydot[size_ - 1] = power_loss;
  for (int i = 0; i < size_; ++i) {
    if (!std::isfinite(ydot[i])) return 1;  // recoverable: the integrator retries smaller
  }
  return 0;
}

void Plant::Stiction(const double* y, const Eigen::Ref<const Vector>& qd, double* ydot) {
  const double vs = model_.coulomb_smoothing_velocity();
  const JointMask sliding = switching_ & ~(locked_ | stuck_);
  for (int i = 0; i < n_; ++i) {
    const int k = bristle_of_[i];
    const JointMask bit = JointMask{1} << i;
    if (k < 0 && !(sliding & bit)) continue;  // no stiction, or held (v = 0: no friction)
    const StictionDescription& st = model_.stiction(i);
    const double c = model_.theta()[StandardIndex(i, StandardParam::kCoulomb)];
    const double v = qd[i];  // v = 0 on a braked joint: z is held
    const double s = v / st.stribeck_velocity;
    const double g = c + (st.static_torque - c) * std::exp(-s * s);
    // The rigid model's regularised Coulomb term out, the bristles' (or the sliding) force in.
    double change = -c * CoulombFactor(model_.coulomb_shape(), v / vs);
    if (k >= 0) {
      const double zd = v - st.stiffness * std::abs(v) * y[k] / g;
      change += st.stiffness * y[k] + st.damping * zd;
      ydot[k] = zd;
    } else {
      change += direction_[i] * g;  // sliding in the direction it started (an event ends it)
    }
    f_[i] += change;
  }
}

double Plant::GearTorque(int i, double x, double xd, double* damping_power) const {
  const double play = play_[i];
  if (std::abs(x) <= play) return 0.0;  // the teeth are apart
  const double damping = gear_damping_[i] * xd;
  *damping_power += damping * xd;
  return stiffness_[i] * (x > 0.0 ? x - play : x + play) + damping;
}

void Plant::TakeRotorsOff(Matrix& M) const {
  for (int i = 0; i < n_; ++i)
    if (rotor_of_[i] >= 0) M(i, i) -= model_.theta()[StandardIndex(i, StandardParam::kRotor)];
}

double Plant::CoggingEnergy() const {
  double e = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (ripple_[i] != 0.0)
      e += ripple_[i] / cycles_[i] * std::cos(cycles_[i] * theta_[i] + phase_[i]);
  }
  return e;
}

double Plant::GearEnergy() const {
  double e = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (rotor_of_[i] < 0) continue;
    const double x = theta_[i] - q_[i], s = std::max(0.0, std::abs(x) - play_[i]);
    e += 0.5 * stiffness_[i] * s * s;
  }
  return e;
}

double Plant::KineticEnergy() const {
  if (two_rigid_links_) {
    // ½ q̇ᵀ M q̇ from the closed-form M, recorded every sample (no rotor of its own here).
    double s2, c2;
    FastSinCos(q_[1], &s2, &c2);
    const TwoLinkTerms t =
        TwoLinkInertiaAndBias(model_, false, 0.0, 1.0, s2, c2, qd_.data(), JointMask{0});
    return 0.5 *
           (t.m11 * qd_[0] * qd_[0] + 2.0 * t.m12 * qd_[0] * qd_[1] + t.m22 * qd_[1] * qd_[1]);
  }
  double e = passivearm::KineticEnergy(model_, q_, qd_);
  for (int i = 0; i < n_; ++i) {
    if (rotor_of_[i] < 0) continue;
    const double rotor = model_.theta()[StandardIndex(i, StandardParam::kRotor)];
    e += 0.5 * rotor * (thetad_[i] * thetad_[i] - qd_[i] * qd_[i]);
  }
  return e;
}
double Plant::PotentialEnergy() const { return passivearm::PotentialEnergy(model_, q_); }

}  // namespace passivearm
