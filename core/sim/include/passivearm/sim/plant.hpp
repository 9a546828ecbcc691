// The simulated arm: a Model integrated by SUNDIALS, with a holding brake on every passive joint.
//
// State: q and q̇, the bristle deflection z of every joint with stiction (LuGre,
// chain_description.hpp), the drive's states (DriveDynamics), and with track_energy the friction
// work W_loss = ∫ q̇ᵀ f dt (friction, stiction's σ0 z + σ1 ż included, a gear's damping, and a
// finite brake while it slips; with stiction part of it is stored in the bristles, ½ σ0 z²,
// rather than lost). A braked joint's z is held. The work of the torques, W_in = ∫ θ̇ᵀ u dt
// (θ the motor angle, q with a rigid gear), needs no state without a current loop: u is constant
// over each interval, so W_in grows by uᵀ Δθ exactly. Then T + V + V_cogging + V_gear changes by
// W_in − W_loss − (kinetic energy lost in instantaneous locks). The torque u is held between
// Advance() calls; every change of torque, brakes or model restarts the integrator at the current
// sample (known discontinuity times).
#pragma once

#include <limits>
#include <string>

#include "passivearm/model/articulated_dynamics.hpp"
#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"
#include "passivearm/sim/ode_integrator.hpp"

namespace passivearm {

enum class BrakeEngageMode {
  // Engaging locks the joint at once. The impulse acts on the locked joints only, so the
  // generalised momentum (M q̇) of the free rows is conserved; the kinetic energy lost is logged.
  kInstantLock,
  // Engaging applies a friction torque of at most brake_torque until the joint's speed falls
  // below lock_velocity at a sample instant, then it locks.
  kFiniteTorque,
};

constexpr std::array<NamedValue<BrakeEngageMode>, 2> EnumNames(BrakeEngageMode) {
  return {{{BrakeEngageMode::kInstantLock, "lock"}, {BrakeEngageMode::kFiniteTorque, "torque"}}};
}

// What a DC motor, its current loop and its gear add to the commanded torque u of an active
// joint, inside the plant (continuous in time), beyond the sampled drive of actuator.hpp:
//   cogging / torque ripple  A sin(N θ + φ): periodic in the motor angle θ (the joint angle q
//                            with a rigid gear), N periods per joint revolution (the motor's per
//                            revolution times the gear ratio); conservative, with the potential
//                            (A / N) cos(N θ + φ);
//   current loop             the torque follows u through a first-order lag of `bandwidth` Hz,
//                            τ̇ = 2π f (u − τ), one more state per active joint (0: ideal);
//   gear compliance          a spring k and damper d between the rotor (angle θ, inertia the
//                            joint's rotor_inertia J_M, taken off M_ii) and the link:
//                              J_M θ̈ = τ + ripple − τ_g,   M_link q̈ + b = τ_g on that joint,
//                              τ_g = k s(θ − q) + d (θ̇ − q̇) while the teeth touch,
//                            two more states per compliant joint (θ, θ̇); the rotor starts at
//                            θ = q, θ̇ = q̇. The link's friction stays on the link side;
//   backlash                 a play of total width 2δ in that spring: s(x) = x − δ sgn x for
//                            |x| > δ, else 0 (and no damping: the teeth are apart).
// Per-joint lists: empty (none), one entry (every active joint) or one per joint (0 on
// passive ones).
struct DriveDynamics {
  std::vector<double> ripple;               // A, N m
  std::vector<double> ripple_cycles;        // N, periods per joint revolution (default 1)
  std::vector<double> ripple_phase;         // φ, rad
  double current_bandwidth = 0.0;           // f, Hz (0: the torque is u at once)
  std::vector<double> gear_stiffness;       // k, N m/rad (0: a rigid gear)
  std::vector<double> gear_damping;         // d, N m s/rad (needs k > 0)
  std::vector<double> backlash;             // 2δ, rad, the total play (needs k > 0)
  void Validate(const Model& model) const;  // throws InvalidInput naming the field
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("ripple", &ripple);
    a->Visit("ripple_cycles", &ripple_cycles);
    a->Visit("ripple_phase", &ripple_phase);
    a->Visit("current_bandwidth", &current_bandwidth);
    a->Visit("gear_stiffness", &gear_stiffness);
    a->Visit("gear_damping", &gear_damping);
    a->Visit("backlash", &backlash);
  }
};

struct PlantOptions {
  IntegratorOptions integrator;
  BrakeEngageMode engage = BrakeEngageMode::kInstantLock;
  double brake_torque = 10.0;     // N m, kFiniteTorque
  double brake_smoothing = 1e-3;  // rad/s, tanh regularisation of the slipping brake
  double lock_velocity = 1e-3;    // rad/s, kFiniteTorque: slower than this locks
  bool track_energy = false;      // integrate W_loss (one more state, a little slower)
  DriveDynamics drive;            // the config's actuator section (not keys of plant)
  void Validate() const;          // throws InvalidInput naming the field
  // The integrator's keys, then these (config key of `engage`: brake_engage).
  template <typename Archive>
  void Serialize(Archive* a) {
    integrator.Serialize(a);
    a->Visit("brake_engage", &engage);
    a->Visit("brake_torque", &brake_torque);
    a->Visit("brake_smoothing", &brake_smoothing);
    a->Visit("lock_velocity", &lock_velocity);
    a->Visit("track_energy", &track_energy);
  }
};

class Plant final : public OdeRhs {
 public:
  // `engaged`: passive joints whose brakes are on at t0 (their q̇0 must be zero).
  Plant(const Model& model, const PlantOptions& options, double t0, const Vector& q0,
        const Vector& qd0, JointMask engaged);

  double time() const { return t_; }
  const Vector& q() const { return q_; }
  const Vector& qd() const { return qd_; }
  const Model& model() const { return model_; }
  // Bristle deflection per joint, rad (0 on joints without stiction).
  const Vector& bristle() const { return z_; }
  JointMask engaged() const { return engaged_; }
  JointMask locked() const { return locked_; }  // held by a brake
  // Held by switching stiction (chain_description.hpp), and the events so far: a sliding joint
  // coming to rest (sticking or reversing) or a stuck one breaking away.
  JointMask stuck() const { return stuck_; }
  long friction_events() const { return friction_events_; }
  double last_friction_event() const { return last_friction_event_; }  // s, NaN before any

  // Torque over the next interval (size n; entries of passive joints are ignored).
  void SetTorque(const Vector& u);
  // Brake command at the current instant; only passive joints can be engaged.
  void SetBrakes(JointMask engaged);
  // Replace the plant's parameters (e.g. a payload attached) at the current instant; the joints
  // with stiction stay those of the first model.
  void SetModel(const Model& model);
  // Integrate to t_next. On failure returns false and error() says why.
  bool Advance(double t_next);

  // Motor angle and velocity per joint: the rotor's with gear compliance, else q and q̇.
  const Vector& rotor_angle() const { return theta_; }
  const Vector& rotor_velocity() const { return thetad_; }

  // ∫ θ̇ᵀ τ of the drive (u, or the current loop's τ; θ = q with rigid gears), cogging
  // excluded: its work is the change of CoggingEnergy().
  double work_in() const { return work_in_; }
  double CoggingEnergy() const;  // Σ (A/N) cos(N θ + φ) over the rippling joints
  double GearEnergy() const;     // Σ ½ k s(θ − q)² over the compliant joints
  const Vector& drive_torque() const { return tau_; }  // the current loop's τ (u without one)
  double work_loss() const { return work_loss_; }      // NaN without track_energy
  double lock_loss() const { return lock_loss_; }      // kinetic energy lost in instantaneous locks
  // The links' ½ q̇ᵀ M q̇, with a compliant joint's rotor as ½ J_M θ̇² instead of ½ J_M q̇².
  double KineticEnergy() const;
  double PotentialEnergy() const;
  IntegratorStats stats() const { return integrator_.stats(); }
  const std::string& error() const { return error_; }

  int Evaluate(double t, const double* y, double* ydot) noexcept override;
  // Per switching joint: its speed in the sliding direction while it slides, the margin
  // F_s − |holding torque| while it is stuck (1 while braked).
  int EvaluateRoots(double t, const double* y, double* g) noexcept override;
  // rk4's step with EvaluateTwoRigidLinks inlined, where that is the right-hand side.
  bool FusedRk4Step(double t0, double h, double* y, int* code) noexcept override;

 private:
  // Adds `joints` to *into (locked_ or stuck_). Those not yet held stop at once: the impulse
  // acts on them only, keeping the generalised momentum of the rows that stay free.
  void HoldJoints(JointMask joints, JointMask* into);
  // Releases the stuck joints whose holding torque exceeds their static level, and `forced`.
  void BreakAway(JointMask forced);
  // M q̈ + b − τ of the last Evaluate on held joints (the torque that holds them), 0 elsewhere.
  void HoldingTorques(Vector& hold) const;
  bool TakeState(double t);  // q, q̇, ... from state_ at t; false if non-finite
  void PackState(double* y) const;
  // Stiction's bristle rates into ydot and its force into f_ (in place of the rigid model's
  // Coulomb term), at the state y.
  void Stiction(const double* y, const Eigen::Ref<const Vector>& qd, double* ydot);
  // Evaluate for two joints without stiction, drive dynamics or a slipping brake (the paper's
  // arm, the recorded double pendulum, most of the time): the same sums in the same order, with
  // nothing sized at run time around the closed-form dynamics.
  int EvaluateTwoRigidLinks(const double* y, double* ydot) noexcept;
  // The gear's torque τ_g of compliant joint i at x = θ − q, ẋ, and its damping power.
  double GearTorque(int i, double x, double xd, double* damping_power) const;
  // M without the rotor inertia of the compliant joints (their rotors sit behind a spring).
  void TakeRotorsOff(Matrix& M) const;

  Model model_;
  PlantOptions options_;
  int n_;
  int nz_;   // joints with LuGre stiction
  int nsw_;  // joints with switching stiction (one event function each)
  int nl_;   // active joints with a current loop (all of them, or none)
  int nc_;   // active joints with a compliant gear
  // ODE state: q, q̇ (2n), nz bristles, nl drive torques, (θ, θ̇) of the nc compliant joints,
  // W_in with a loop, W_loss if tracked.
  int size_;
  int bristle_of_[kMaxJoints] = {};    // state offset of joint i's z (past 2n), -1: none
  int torque_of_[kMaxJoints] = {};     // state offset of joint i's τ, -1: none
  int rotor_of_[kMaxJoints] = {};      // state offset of joint i's θ (θ̇ follows), -1: rigid
  int switch_of_[kMaxJoints] = {};     // joint of event function k
  double direction_[kMaxJoints] = {};  // ±1: a switching joint's sliding direction
  int work_in_state_ = -1;             // state offset of W_in (with a current loop), -1: none
  Vector ripple_, cycles_, phase_;     // per joint
  Vector stiffness_, gear_damping_, play_;  // per joint; play_ = δ, half the backlash
  bool drive_dynamics_ = false;             // a current loop or ripple on some joint
  bool two_rigid_links_ = false;            // n = 2, no stiction, no drive dynamics
  JointMask passive_mask_ = 0;
  JointMask rotor_off_ = 0;  // compliant joints: J_M is the rotor state's, not on M_ii
  JointMask engaged_ = 0;    // brake commanded on
  JointMask locked_ = 0;     // joint held by its brake (q̇ = 0)
  JointMask switching_ = 0;  // joints with switching stiction
  JointMask stuck_ = 0;      // switching joints held by stiction (q̇ = 0)
  long friction_events_ = 0;
  double last_friction_event_ = std::numeric_limits<double>::quiet_NaN();
  double t_;
  Vector q_, qd_, u_, z_, tau_, theta_, thetad_;
  double work_in_ = 0.0, work_loss_ = 0.0, lock_loss_ = 0.0;
  bool restart_ = true;
  std::string error_;
  OdeIntegrator integrator_;
  double state_[6 * kMaxJoints + 2] = {};
  double root_ydot_[6 * kMaxJoints + 2] = {};  // scratch of the event functions
  // Right-hand-side workspace.
  ArticulatedData articulated_;
  Vector f_, net_, drive_, qd_free_, hold_;  // f_: friction with stiction's force
};

}  // namespace passivearm
