// The plant: energy balance with friction and brakes, momentum kept by an instantaneous lock,
// locked joints held, the finite-torque brake, and stiction (LuGre) against its closed forms.
#include "passivearm/sim/plant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "passivearm/model/error.hpp"
#include "passivearm/sim/runge_kutta.hpp"
#include "random_chain.hpp"

namespace passivearm {
namespace {

using testing::RandomChain;
using testing::RandomVector;

PlantOptions EnergyOptions() {
  PlantOptions o;
  o.track_energy = true;
  o.integrator.rtol = 1e-11;
  o.integrator.atol = 1e-13;
  return o;
}

TEST(Plant, EnergyBalanceWithFrictionGravityAndBrakes) {
  Random rng(61);
  for (int n = 2; n <= 4; ++n) {
    const Model model = Model::FromDescription(RandomChain(rng, n, true, 1));
    const JointMask passive = JointMask{1} << model.passive_joints()[0];
    Plant plant(model, EnergyOptions(), 0.0, RandomVector(rng, n, 1.0), RandomVector(rng, n, 0.5),
                0);
    const double e0 = plant.KineticEnergy() + plant.PotentialEnergy();
    for (int k = 0; k < 400; ++k) {
      plant.SetTorque(RandomVector(rng, n, 2.0));
      if (k == 150) plant.SetBrakes(passive);  // lock on a moving joint
      if (k == 250) plant.SetBrakes(0);
      ASSERT_TRUE(plant.Advance((k + 1) * 0.002)) << plant.error();
    }
    const double e1 = plant.KineticEnergy() + plant.PotentialEnergy();
    const double balance = plant.work_in() - plant.work_loss() - plant.lock_loss();
    EXPECT_NEAR(e1 - e0, balance, 1e-7 * (1.0 + std::abs(plant.work_in()))) << "n " << n;
    EXPECT_GT(plant.work_loss(), 0.0);
    EXPECT_GE(plant.lock_loss(), 0.0);
  }
}

TEST(Plant, TwoJointKineticEnergyIsTheGeneralOne) {
  // A rigid two-joint plant records T from the closed-form M: against the O(n) pass.
  const Model model = Model::FromDescription(PaperArm(0.5));
  Vector q(2), qd(2);
  q << 0.3, 1.1;
  qd << 0.7, -1.3;
  Plant plant(model, PlantOptions{}, 0.0, q, qd, 0);
  const double expected = KineticEnergy(model, q, qd);
  EXPECT_NEAR(plant.KineticEnergy(), expected, 1e-14 * expected);
  Matrix M;
  InertiaMatrix(model, q, M);
  EXPECT_NEAR(expected, 0.5 * qd.dot(M * qd), 1e-14 * expected);
}

TEST(Plant, FusedRk4StepIsTheStageByStageStepBitForBit) {
  // rk4 takes a two-link rigid plant's step with the right-hand side inlined: the same sums as
  // the stage-by-stage step through Evaluate, with gravity, Coulomb friction, the tracked
  // energy and either joint braked; and the same code where a stage is not finite.
  Random rng(83);
  JointMask held_seen = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Model model = Model::FromDescription(RandomChain(rng, 2, trial % 2 == 0, 1));
    PlantOptions options;
    options.track_energy = trial % 3 != 0;
    const int size = options.track_energy ? 5 : 4;
    const JointMask brake = trial % 4 == 3 ? JointMask{1} << model.passive_joints()[0] : 0;
    Plant plant(model, options, 0.0, RandomVector(rng, 2, 1.0), RandomVector(rng, 2, 2.0), 0);
    plant.SetTorque(RandomVector(rng, 2, 3.0));
    plant.SetBrakes(brake);
    held_seen |= brake | (brake == 0 ? 4u : 0u);
    const bool blow_up = trial % 8 == 5;
    double y[5] = {plant.q()[0], plant.q()[1], plant.qd()[0], plant.qd()[1], 0.25};
    if (blow_up) y[2] = 1e200;  // h and q̈ overflow at the first stage
    double fused[5], staged[5], k1[5], k2[5], k3[5], k4[5], tmp[5];
    std::copy(y, y + 5, fused);
    std::copy(y, y + 5, staged);
    const double t0 = 0.125, h = 1e-3;
    int fused_code = -7;
    ASSERT_TRUE(plant.FusedRk4Step(t0, h, fused, &fused_code));
    const auto evaluate = [&plant](double t, const double* x, double* xdot) {
      return plant.Evaluate(t, x, xdot);
    };
    const int staged_code = Rk4Step<0>(evaluate, size, t0, h, staged, k1, k2, k3, k4, tmp);
    EXPECT_EQ(fused_code, staged_code) << "trial " << trial;
    EXPECT_EQ(fused_code, blow_up ? 1 : 0) << "trial " << trial;
    for (int i = 0; i < size; ++i)
      EXPECT_EQ(fused[i], staged[i]) << "trial " << trial << " i " << i;
  }
  EXPECT_EQ(held_seen, 7u);  // free, joint 1 braked and joint 2 braked all taken
  // Plants the inlined step does not cover say so: three links, and a brake slipping on a
  // moving joint (the finite-torque brake, whose torque is in the general right-hand side).
  const Model three = Model::FromDescription(RandomChain(rng, 3, false));
  Plant plant3(three, PlantOptions{}, 0.0, Vector::Zero(3), Vector::Zero(3), 0);
  double y3[6] = {};
  int code = -7;
  EXPECT_FALSE(plant3.FusedRk4Step(0.0, 1e-3, y3, &code));
  EXPECT_EQ(code, -7);
  const Model arm = Model::FromDescription(PaperArm());
  PlantOptions slipping;
  slipping.engage = BrakeEngageMode::kFiniteTorque;
  slipping.brake_torque = 0.5;
  Vector q(2), qd(2);
  q << 0.3, 1.1;
  qd << 0.7, -1.5;
  Plant braking(arm, slipping, 0.0, q, qd, 0);
  double y2[4] = {q[0], q[1], qd[0], qd[1]};
  EXPECT_TRUE(braking.FusedRk4Step(0.0, 1e-3, y2, &code));  // released: covered
  braking.SetBrakes(JointMask{1} << arm.passive_joints()[0]);
  code = -7;
  EXPECT_FALSE(braking.FusedRk4Step(0.0, 1e-3, y2, &code));
  EXPECT_EQ(code, -7);
}

TEST(Plant, InstantLockKeepsTheMomentumOfTheFreeRows) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2), qd(2);
  q << 0.3, 1.1;
  qd << 0.7, -1.5;
  Plant plant(model, PlantOptions{}, 0.0, q, qd, 0);
  Matrix M;
  InertiaMatrix(model, q, M);
  const double momentum_before = M.row(0).dot(qd);
  plant.SetBrakes(0b10);
  EXPECT_EQ(plant.qd()[1], 0.0);
  EXPECT_NEAR(M.row(0).dot(plant.qd()), momentum_before, 1e-14);
  const double lost = 0.5 * qd.dot(M * qd) - plant.KineticEnergy();
  EXPECT_NEAR(plant.lock_loss(), lost, 1e-14);
  EXPECT_GT(lost, 0.0);
}

TEST(Plant, LockedJointStaysPutWhileTheOtherMoves) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2);
  q << 0.3, 1.1;
  Plant plant(model, PlantOptions{}, 0.0, q, Vector::Zero(2), 0b10);
  Vector u(2);
  u << 2.0, 0.0;
  plant.SetTorque(u);
  for (int k = 1; k <= 100; ++k) ASSERT_TRUE(plant.Advance(0.002 * k));
  EXPECT_EQ(plant.q()[1], 1.1);
  EXPECT_EQ(plant.qd()[1], 0.0);
  EXPECT_GT(plant.qd()[0], 0.1);
}

TEST(Plant, FiniteBrakeSlowsThenLocks) {
  const Model model = Model::FromDescription(PaperArm());
  PlantOptions o = EnergyOptions();
  o.engage = BrakeEngageMode::kFiniteTorque;
  o.brake_torque = 0.5;
  Vector q(2), qd(2);
  q << 0.0, 1.0;
  qd << 0.0, 2.0;
  Plant plant(model, o, 0.0, q, qd, 0);
  plant.SetBrakes(0b10);
  EXPECT_EQ(plant.locked(), 0u);  // still slipping
  int k = 0;
  while (plant.locked() == 0 && k < 2000) ASSERT_TRUE(plant.Advance(0.002 * ++k));
  EXPECT_EQ(plant.locked(), 0b10u);
  EXPECT_GT(k, 5);  // it took time: a finite torque
  EXPECT_EQ(plant.qd()[1], 0.0);
}

TEST(Plant, RejectsBadInitialState) {
  const Model model = Model::FromDescription(PaperArm());
  Vector q(2), qd(2);
  q << 0.0, 1.0;
  qd << 0.0, 1.0;
  EXPECT_THROW(Plant(model, PlantOptions{}, 0.0, q, qd, 0b10), InvalidInput);  // braked but moving
  EXPECT_THROW(Plant(model, PlantOptions{}, 0.0, q, qd, 0b01), InvalidInput);  // brake on active
  PlantOptions bad;
  bad.integrator.rtol = -1.0;
  EXPECT_THROW(Plant(model, bad, 0.0, q, Vector::Zero(2), 0), InvalidInput);
}

// The paper's arm with joint 2 braked and LuGre stiction on joint 1: C = 0.03 N m sliding,
// F_s = 0.05 N m static, bristles stiff (1000 N m/rad) and damped beyond critical, so that a
// constant torque u from rest loads them monotonically.
struct StictionRig {
  static constexpr double kCoulomb = 0.03, kStatic = 0.05, kStribeck = 0.01, kStiffness = 1000.0;
  Model model;
  explicit StictionRig(double stiffness = kStiffness) {
    ChainDescription d = PaperArm();
    d.joints[0].coulomb = kCoulomb;
    d.joints[0].stiction = StictionDescription{kStatic, kStribeck, stiffness, 100.0};
    model = Model::FromDescription(d);
  }
  // Joint 1 under u from rest for `seconds`, sampled every 2 ms; q1 at the sample times asked.
  std::vector<double> Run(double u, double seconds, const std::vector<double>& at,
                          Plant** out = nullptr) {
    static PlantOptions options = EnergyOptions();
    plant = std::make_unique<Plant>(model, options, 0.0, Vector::Zero(2), Vector::Zero(2), 0b10);
    Vector tau(2);
    tau << u, 0.0;
    plant->SetTorque(tau);
    std::vector<double> q;
    const int samples = static_cast<int>(std::lround(seconds / 0.002));
    size_t next = 0;
    for (int k = 1; k <= samples; ++k) {
      EXPECT_TRUE(plant->Advance(0.002 * k)) << plant->error();
      if (next < at.size() && std::abs(0.002 * k - at[next]) < 1e-9) {
        q.push_back(plant->q()[0]);
        ++next;
      }
    }
    if (out) *out = plant.get();
    return q;
  }
  std::unique_ptr<Plant> plant;
};

TEST(Stiction, HoldsBelowTheStaticLevelAfterItsPresliding) {
  // Between the Coulomb and the static level (a tanh Coulomb joint would slide here) and below
  // both. From rest the bristles load with ż = q̇ (1 − σ0 z / g) and g ≈ F_s at presliding
  // speeds, so the joint settles at Δq = −(F_s / σ0) ln(1 − u / F_s) where σ0 z = u.
  for (const double u : {0.04, 0.02}) {
    StictionRig rig;
    Plant* plant = nullptr;
    const std::vector<double> q = rig.Run(u, 20.0, {10.0, 20.0}, &plant);
    ASSERT_EQ(q.size(), 2u);
    const double presliding = -(rig.kStatic / rig.kStiffness) * std::log(1.0 - u / rig.kStatic);
    EXPECT_NEAR(q[0], presliding, 0.005 * presliding) << "u " << u;
    EXPECT_LE(std::abs(q[1] - q[0]), 1e-9) << "u " << u;         // held for the next 10 s
    EXPECT_NEAR(rig.kStiffness * plant->bristle()[0], u, 1e-9);  // the bristles carry u
    EXPECT_LT(std::abs(plant->qd()[0]), 1e-9);
  }
}

TEST(Stiction, BreaksAwayAboveTheStaticLevelAndSlidesAtTheStribeckCurve) {
  // Above F_s the joint slides; at the steady speed v the bristles are at σ0 z = g(v), so
  // u = g(v) + D v, which bisection solves here independently of the plant.
  StictionRig rig;
  const double u = 0.06, D = PaperArm().joints[0].viscous;
  auto residual = [&](double v) {
    const double s = v / rig.kStribeck;
    return rig.kCoulomb + (rig.kStatic - rig.kCoulomb) * std::exp(-s * s) + D * v - u;
  };
  // With D = 2.2 N m s/rad the curve g(v) + D v rises monotonically (its slope is at least
  // D − 0.02 √2 e^(−1/2) / v_S ≈ 0.48), from F_s − u < 0 at rest: one root, bisected.
  double lo = 0.0, hi = 1.0;
  ASSERT_LT(residual(lo), 0.0);
  ASSERT_GT(residual(hi), 0.0);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) > 0.0 ? hi : lo) = mid;
  }
  Plant* plant = nullptr;
  const std::vector<double> q = rig.Run(u, 10.0, {10.0}, &plant);
  EXPECT_GT(q[0], 0.05);  // it moved
  EXPECT_NEAR(plant->qd()[0], lo, 1e-6 * lo);
}

TEST(Stiction, EnergyBalanceIncludesTheBristles) {
  // W_in − W_loss = ΔT (no gravity, no lock after the start): the bristles' force is part of
  // the friction work, and while it holds, that work is the bristles' stored ½ σ0 z².
  StictionRig rig;
  Plant* plant = nullptr;
  rig.Run(0.04, 10.0, {}, &plant);
  EXPECT_NEAR(plant->work_in() - plant->work_loss(), plant->KineticEnergy(), 1e-12);
  const double stored = 0.5 * rig.kStiffness * plant->bristle()[0] * plant->bristle()[0];
  EXPECT_GE(plant->work_loss(), stored - 1e-12);  // the damping lost the rest
}

StictionDescription Switching(double static_torque, double stribeck_velocity = 0.01) {
  StictionDescription st{static_torque, stribeck_velocity, 1e4, 0.0};
  st.model = StictionModel::kSwitching;
  return st;
}

TEST(SwitchingStiction, ASlidingJointStopsWhereCoulombFrictionStopsItAndStays) {
  // Two uniform rods (m = 1 kg, l = 0.3 m), joint 1 unpowered, joint 2 braked straight: joint 1
  // turns
  // I = m l²/3 + m (l² + l²/3 + 2 l (l/2)) = 0.24 kg m² sliding with F_s = C: I q̈ = −C, so it
  // stops at t_s = I q̇0 / C after q̇0² I / (2 C), and then, with no torque on it, stays there
  // exactly.
  ChainDescription d = UniformChain({true, false});
  const double C = 0.2, I = 0.24, v0 = 1.0;
  d.joints[0].coulomb = C;
  d.joints[0].stiction = Switching(C);
  const Model model = Model::FromDescription(d);
  Vector q(2), qd(2);
  q << 0.4, 0.0;
  qd << v0, 0.0;
  // CVODE locates the event on both paths: Adams with continued restarts (the deviation from
  // a polynomial is what it integrates) and BDF with cold ones.
  for (const bool bdf : {false, true}) {
    PlantOptions o = EnergyOptions();
    if (bdf) {
      o.integrator.method = IntegratorMethod::kCvodeBdf;
      o.integrator.restart = RestartMode::kCold;
    }
    Plant plant(model, o, 0.0, q, qd, 0b10);
    const double stop = I * v0 / C, travel = v0 * v0 * I / (2.0 * C);
    for (int k = 1; k <= 5000; ++k) {
      const double t = 0.002 * k;
      ASSERT_TRUE(plant.Advance(t)) << plant.error();
      // The stop falls on the sample at 1.2 s: there rounding decides whether the event came
      // before the sample's end, and only the state is checked.
      const bool at_stop = std::abs(t - stop) < 1e-9;
      if (t < stop && !at_stop) {
        EXPECT_EQ(plant.stuck(), 0u) << t;
        EXPECT_NEAR(plant.qd()[0], v0 - C / I * t, 1e-9) << t;
      } else if (at_stop) {
        EXPECT_NEAR(plant.qd()[0], 0.0, 1e-9) << t;
        EXPECT_NEAR(plant.q()[0], 0.4 + travel, 1e-9) << t;
      } else {
        EXPECT_EQ(plant.stuck(), 1u) << t;
        EXPECT_EQ(plant.qd()[0], 0.0) << t;
        EXPECT_NEAR(plant.q()[0], 0.4 + travel, 1e-9) << t;
      }
    }
    EXPECT_EQ(plant.friction_events(), 1);
    EXPECT_NEAR(plant.last_friction_event(), stop, 1e-9);
    // All the kinetic energy went to friction; none was lost in the (speed-zero) stop.
    EXPECT_NEAR(plant.work_loss(), 0.5 * I * v0 * v0, 1e-9);
    EXPECT_LT(plant.lock_loss(), 1e-15);
  }
}

TEST(SwitchingStiction, BreaksAwayWhereTheHoldingTorqueReachesTheStaticLevel) {
  // The paper's arm without viscous friction, joint 2 stuck: joint 1 accelerates uniformly,
  // q̇1 = u t / M11, and the torque that holds joint 2 is M21 u / M11 + m2 l1 c2 sin(q2) q̇1²
  // (the two-link arm's closed form, c2 = l2 / 2, I2 = m2 l2² / 3 about the joint). It reaches
  // F_s at t_e; joint 2 must not move before and must slide back (against it) after.
  ChainDescription d = PaperArm();
  d.joints[0].viscous = 0.0;
  const double C = 0.1, Fs = 0.2, u = 1.0, q2 = 0.8;
  d.joints[1].coulomb = C;
  d.joints[1].stiction = Switching(Fs);
  const Model model = Model::FromDescription(d);
  const double m1 = 2.0, m2 = 1.0, l = 0.3, c = 0.15, JM = 0.24;
  const double M11 = JM + m1 * l * l / 3 + m2 * (l * l + l * l / 3 + 2 * l * c * std::cos(q2));
  const double M21 = m2 * (l * l / 3 + l * c * std::cos(q2));
  const double k = m2 * l * c * std::sin(q2);
  const double t_e = M11 / u * std::sqrt((Fs - M21 * u / M11) / k);
  Vector q(2);
  q << 0.0, q2;
  Plant plant(model, EnergyOptions(), 0.0, q, Vector::Zero(2), 0);
  EXPECT_EQ(plant.stuck(), 0b10u);
  Vector tau(2);
  tau << u, 0.0;
  plant.SetTorque(tau);
  for (int j = 1; j <= 500; ++j) {
    const double t = 0.002 * j;
    ASSERT_TRUE(plant.Advance(t)) << plant.error();
    if (t < t_e) {
      EXPECT_EQ(plant.q()[1], q2) << t;
      EXPECT_NEAR(plant.qd()[0], u * t / M11, 1e-9) << t;
    } else if (t > t_e + 0.05) {
      EXPECT_LT(plant.q()[1], q2 - 1e-6) << t;  // the holding torque was positive
    }
  }
  EXPECT_EQ(plant.friction_events(), 1);
  EXPECT_NEAR(plant.last_friction_event(), t_e, 1e-8);
  // At the located event the dense forward dynamics says the same holding torque.
  Plant again(model, EnergyOptions(), 0.0, q, Vector::Zero(2), 0);
  again.SetTorque(tau);
  ASSERT_TRUE(again.Advance(plant.last_friction_event()));
  Vector qdd, hold;
  ForwardDynamics(model, again.q(), again.qd(), tau, 0b10, qdd, &hold);
  EXPECT_NEAR(hold[1], Fs, 1e-8);
}

TEST(SwitchingStiction, HoldsBelowItsStaticLevelExactlyAndConservesMomentumAtTheStops) {
  // Both joints stick (joint 1 active, joint 2 passive), gravity in the plane, random torques
  // and a brake: the energy balance holds with every event, no energy is lost at the stops (the
  // joint is at rest there), and a joint under less than F_s does not creep at all.
  ChainDescription d = PaperArm();
  d.gravity = Vector2(0.0, -9.81);
  d.joints[0].coulomb = 0.3;
  d.joints[0].stiction = Switching(0.5, 0.02);
  d.joints[1].coulomb = 0.05;
  d.joints[1].stiction = Switching(0.08, 0.02);
  const Model model = Model::FromDescription(d);
  Vector q(2), qd(2);
  q << 0.2, -0.5;
  qd << 0.3, 0.6;
  Plant plant(model, EnergyOptions(), 0.0, q, qd, 0);
  auto balance = [&] {
    return plant.KineticEnergy() + plant.PotentialEnergy() -
           (plant.work_in() - plant.work_loss() - plant.lock_loss());
  };
  const double e0 = balance();
  Random rng(5);
  double brake_loss = 0.0;
  for (int j = 1; j <= 1500; ++j) {
    if (j % 100 == 1) plant.SetTorque(RandomVector(rng, 2, 6.0));
    if (j == 500) {
      const double before = plant.lock_loss();
      plant.SetBrakes(0b10);  // a moving joint locked: that loses energy
      brake_loss = plant.lock_loss() - before;
    }
    if (j == 700) plant.SetBrakes(0);
    ASSERT_TRUE(plant.Advance(0.002 * j)) << plant.error();
    // The integrator's tolerance, relative to the work done (as in the tests above).
    EXPECT_NEAR(balance(), e0, 1e-8 * (1.0 + std::abs(plant.work_in()) + plant.work_loss())) << j;
  }
  EXPECT_GT(plant.friction_events(), 4);
  EXPECT_GT(brake_loss, 0.0);
  EXPECT_LT(plant.lock_loss() - brake_loss, 1e-12);  // the stops themselves lose nothing
  // Joint 1 under 0.45 N m, below its static level of 0.5, from rest, the arm hanging straight
  // down with joint 2 braked (gravity adds no torque there): 10 s without any creep.
  Vector rest(2), hold(2);
  rest << -M_PI / 2, 0.0;  // hanging down: gravity exerts no torque on either joint
  Plant still(model, EnergyOptions(), 0.0, rest, Vector::Zero(2), 0b10);
  hold << 0.45, 0.0;
  still.SetTorque(hold);
  for (int j = 1; j <= 5000; ++j) ASSERT_TRUE(still.Advance(0.002 * j)) << still.error();
  EXPECT_EQ(still.q()[0], rest[0]);
  EXPECT_EQ(still.friction_events(), 0);
}

TEST(SwitchingStiction, NeedsAnIntegratorThatLocatesEvents) {
  ChainDescription d = PaperArm();
  d.joints[1].coulomb = 0.05;
  d.joints[1].stiction = Switching(0.08);
  const Model model = Model::FromDescription(d);
  PlantOptions o;
  o.integrator.method = IntegratorMethod::kRk4;
  try {
    Plant(model, o, 0.0, Vector::Zero(2), Vector::Zero(2), 0);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("integrator"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rk4"), std::string::npos) << e.what();
  }
}

TEST(DriveDynamics, CoggingIsConservative) {
  // A frictionless arm coasting with ripple A sin(N q1 + φ) on joint 1: T + (A/N) cos(N q1 + φ)
  // stays constant, while T alone swings by the ripple's work.
  ChainDescription d = PaperArm();
  d.joints[0].viscous = 0.0;
  const Model model = Model::FromDescription(d);
  PlantOptions o = EnergyOptions();
  const double A = 0.2, N = 50.0, phi = 0.4;
  o.drive.ripple = {A};
  o.drive.ripple_cycles = {N};
  o.drive.ripple_phase = {phi};
  Vector q(2), qd(2);
  q << 0.1, 0.8;
  qd << 0.5, -0.3;
  Plant plant(model, o, 0.0, q, qd, 0);
  auto cogging = [&](const Vector& angles) { return A / N * std::cos(N * angles[0] + phi); };
  const double t0 = plant.KineticEnergy(), v0 = cogging(plant.q());
  EXPECT_DOUBLE_EQ(plant.CoggingEnergy(), v0);
  double swing = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_TRUE(plant.Advance(0.002 * k)) << plant.error();
    swing = std::max(swing, std::abs(plant.KineticEnergy() - t0));
    EXPECT_NEAR(plant.KineticEnergy() + cogging(plant.q()), t0 + v0, 1e-9) << k;
  }
  EXPECT_GT(swing, 1e-3);  // the ripple did move energy between T and its potential
  EXPECT_EQ(plant.work_in(), 0.0);
}

TEST(DriveDynamics, CurrentLoopLagsTheTorqueAsAFirstOrderSystem) {
  // Joint 2 braked: joint 1 is J q̈ = τ − D q̇ with τ̇ = ω (u − τ) from rest, whose solution is
  // q̇ = (u / D) [1 − (ω e^(−a t) − a e^(−ω t)) / (ω − a)], a = D / J, τ = u (1 − e^(−ω t)).
  const Model model = Model::FromDescription(PaperArm());
  PlantOptions o = EnergyOptions();
  o.drive.current_bandwidth = 5.0;
  Vector q(2);
  q << 0.0, 0.8;
  Plant plant(model, o, 0.0, q, Vector::Zero(2), 0b10);
  Matrix M;
  InertiaMatrix(model, q, M);
  const double u = 1.0, D = PaperArm().joints[0].viscous, J = M(0, 0), a = D / J,
               w = 2 * M_PI * 5.0;
  Vector tau(2);
  tau << u, 0.0;
  plant.SetTorque(tau);
  for (int k = 1; k <= 500; ++k) {
    ASSERT_TRUE(plant.Advance(0.002 * k)) << plant.error();
    const double t = 0.002 * k;
    EXPECT_NEAR(plant.drive_torque()[0], u * (1 - std::exp(-w * t)), 1e-9) << t;
    const double v = u / D * (1 - (w * std::exp(-a * t) - a * std::exp(-w * t)) / (w - a));
    EXPECT_NEAR(plant.qd()[0], v, 1e-9) << t;
  }
  // The drive's work with the lagging torque: ΔT = W_in − W_loss.
  EXPECT_NEAR(plant.KineticEnergy(), plant.work_in() - plant.work_loss(),
              1e-8 * (1.0 + plant.work_in()));          // the integrator tolerance, as above
  EXPECT_LT(plant.work_in(), u * plant.q()[0] - 1e-6);  // less than u Δq: the torque lagged
}

TEST(DriveDynamics, RejectsBadOptions) {
  const Model model = Model::FromDescription(PaperArm());
  PlantOptions o;
  o.drive.ripple = {0.1, 0.1};  // joint 2 is passive: no motor
  EXPECT_THROW(Plant(model, o, 0.0, Vector::Zero(2), Vector::Zero(2), 0), InvalidInput);
  o.drive = {};
  o.drive.ripple_cycles = {0.0};
  EXPECT_THROW(Plant(model, o, 0.0, Vector::Zero(2), Vector::Zero(2), 0), InvalidInput);
  o.drive = {};
  o.drive.current_bandwidth = -1.0;
  EXPECT_THROW(Plant(model, o, 0.0, Vector::Zero(2), Vector::Zero(2), 0), InvalidInput);
}

// The paper's arm without friction, joint 2 braked: joint 1's link (inertia I = M11 − J_M at
// the braked q2) and its rotor (J_M) form a linear two-mass system, since the braked joint
// leaves neither Coriolis nor centrifugal terms on joint 1.
struct TwoMass {
  Model model;
  double rotor, link;
  Vector q0;
};

TwoMass GearedArm() {
  ChainDescription d = PaperArm();
  d.joints[0].viscous = 0.0;
  TwoMass s{Model::FromDescription(d), d.joints[0].rotor_inertia, 0.0, Vector(2)};
  s.q0 << 0.3, 0.8;
  Matrix M;
  InertiaMatrix(s.model, s.q0, M);
  s.link = M(0, 0) - s.rotor;
  return s;
}

TEST(GearCompliance, RotorAndLinkFollowTheTwoMassClosedForm) {
  // J θ̈ = u − k x, I q̈ = k x, x = θ − q: the centre c = (J θ + I q) / (J + I) accelerates
  // uniformly, c̈ = u / (J + I), and x = (u / J) / Ω² (1 − cos Ω t), Ω² = k (J + I) / (J I).
  const TwoMass s = GearedArm();
  PlantOptions o = EnergyOptions();
  const double k = 300.0, u = 0.5;
  o.drive.gear_stiffness = {k};
  Plant plant(s.model, o, 0.0, s.q0, Vector::Zero(2), 0b10);
  Vector tau(2);
  tau << u, 0.0;
  plant.SetTorque(tau);
  const double J = s.rotor, I = s.link, W = std::sqrt(k * (J + I) / (J * I));
  double largest = 0.0;
  for (int j = 1; j <= 500; ++j) {
    ASSERT_TRUE(plant.Advance(0.002 * j)) << plant.error();
    const double t = 0.002 * j;
    const double c = s.q0[0] + 0.5 * u / (J + I) * t * t;
    const double x = u / J / (W * W) * (1.0 - std::cos(W * t));
    EXPECT_NEAR(plant.rotor_angle()[0], c + I / (J + I) * x, 1e-9) << t;
    EXPECT_NEAR(plant.q()[0], c - J / (J + I) * x, 1e-9) << t;
    EXPECT_EQ(plant.q()[1], s.q0[1]);
    largest = std::max(largest, std::abs(plant.rotor_angle()[0] - plant.q()[0]));
    // Every joule the motor put in is kinetic or in the spring.
    EXPECT_NEAR(plant.KineticEnergy() + plant.GearEnergy(), plant.work_in(), 1e-9) << t;
  }
  EXPECT_NEAR(largest, 2.0 * u / J / (W * W), 1e-6);  // the spring did wind up
}

TEST(GearCompliance, BacklashLeavesTheLinkAtRestUntilTheTeethMeet) {
  // Within the play the rotor alone accelerates, θ − θ0 = ½ (u / J) t², so the teeth meet at
  // t_c = sqrt(2 δ J / u); the link does not move before. Throughout (impacts included) the
  // joint's angular momentum J θ̇ + I q̇ grows as u t: no external torque but u acts on it.
  const TwoMass s = GearedArm();
  PlantOptions o = EnergyOptions();
  const double k = 2000.0, d = 5.0, play = 0.01, u = 0.4;
  o.drive.gear_stiffness = {k};
  o.drive.gear_damping = {d};
  o.drive.backlash = {play};
  Plant plant(s.model, o, 0.0, s.q0, Vector::Zero(2), 0b10);
  Vector tau(2);
  tau << u, 0.0;
  plant.SetTorque(tau);
  const double J = s.rotor, I = s.link, contact = std::sqrt(2.0 * (play / 2) * J / u);
  bool moved_early = false, moved_after = false;
  for (int j = 1; j <= 600; ++j) {
    const double t = 0.001 * j;
    ASSERT_TRUE(plant.Advance(t)) << plant.error();
    if (t < contact) {
      moved_early |= plant.q()[0] != s.q0[0];
      EXPECT_NEAR(plant.rotor_angle()[0] - s.q0[0], 0.5 * u / J * t * t, 1e-10) << t;
    } else if (t > contact + 0.01) {
      moved_after |= plant.q()[0] > s.q0[0] + 1e-6;
    }
    EXPECT_NEAR(J * plant.rotor_velocity()[0] + I * plant.qd()[0], u * t, 1e-9) << t;
    // The gear's damping works only while the teeth touch: W_in = T + V_gear + W_loss.
    EXPECT_NEAR(plant.KineticEnergy() + plant.GearEnergy() + plant.work_loss(), plant.work_in(),
                1e-9)
        << t;
  }
  EXPECT_FALSE(moved_early);
  EXPECT_TRUE(moved_after);
  EXPECT_GT(plant.work_loss(), 1e-6);  // the damper did dissipate at the impacts
}

TEST(GearCompliance, EnergyBalanceWithEverySourceOnAMovingArm) {
  // Both joints free, gravity, friction, stiction on the passive joint, ripple on the motor
  // angle, a current loop, a damped gear with play, brakes on and off: T + V + V_cogging +
  // V_gear − (W_in − W_loss − lock loss) stays at its start.
  ChainDescription d = PaperArm();
  d.gravity = Vector2(0.0, -9.81);
  d.joints[1].coulomb = 0.05;
  d.joints[1].stiction = StictionDescription{0.08, 0.02, 2e3, 1.0};
  const Model model = Model::FromDescription(d);
  PlantOptions o = EnergyOptions();
  o.integrator.method = IntegratorMethod::kCvodeBdf;
  o.drive.gear_stiffness = {800.0};
  o.drive.gear_damping = {2.0};
  o.drive.backlash = {0.004};
  o.drive.ripple = {0.05};
  o.drive.ripple_cycles = {30.0};
  o.drive.current_bandwidth = 40.0;
  Vector q(2), qd(2);
  q << 0.2, -0.5;
  qd << 0.3, 0.6;
  Plant plant(model, o, 0.0, q, qd, 0);
  auto balance = [&] {
    return plant.KineticEnergy() + plant.PotentialEnergy() + plant.CoggingEnergy() +
           plant.GearEnergy() - (plant.work_in() - plant.work_loss() - plant.lock_loss());
  };
  const double e0 = balance();
  Random rng(17);
  for (int j = 1; j <= 600; ++j) {
    if (j % 50 == 1) plant.SetTorque(RandomVector(rng, 2, 3.0));
    if (j == 200) plant.SetBrakes(0b10);
    if (j == 400) plant.SetBrakes(0);
    ASSERT_TRUE(plant.Advance(0.002 * j)) << plant.error();
    EXPECT_NEAR(balance(), e0, 1e-7) << j;
  }
  EXPECT_GT(plant.work_loss(), 1e-3);
  EXPECT_GT(std::abs(plant.rotor_angle()[0] - plant.q()[0]), 0.0);
}

TEST(GearCompliance, RejectsBadOptions) {
  const Model model = Model::FromDescription(PaperArm());
  auto build = [&](DriveDynamics drive) {
    PlantOptions o;
    o.drive = drive;
    Plant(model, o, 0.0, Vector::Zero(2), Vector::Zero(2), 0);
  };
  DriveDynamics drive;
  drive.gear_stiffness = {100.0, 100.0};  // joint 2 is passive
  EXPECT_THROW(build(drive), InvalidInput);
  drive = {};
  drive.backlash = {0.01};  // play without a spring
  EXPECT_THROW(build(drive), InvalidInput);
  drive = {};
  drive.gear_stiffness = {-1.0};
  EXPECT_THROW(build(drive), InvalidInput);
  drive.gear_stiffness = {100.0};
  drive.gear_damping = {-1.0};
  EXPECT_THROW(build(drive), InvalidInput);
  drive.gear_damping = {1.0};
  EXPECT_NO_THROW(build(drive));
  ChainDescription d = PaperArm();
  d.joints[0].rotor_inertia = 0.0;  // nothing behind the spring
  const Model bare = Model::FromDescription(d);
  PlantOptions o;
  o.drive = drive;
  try {
    Plant(bare, o, 0.0, Vector::Zero(2), Vector::Zero(2), 0);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("gear_stiffness[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace passivearm
