// The plant: energy balance with friction and brakes, momentum kept by an instantaneous lock,
// locked joints held, the finite-torque brake, and stiction (LuGre) against its closed forms.
#include "passivearm/sim/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "passivearm/model/error.hpp"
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

}  // namespace
}  // namespace passivearm
