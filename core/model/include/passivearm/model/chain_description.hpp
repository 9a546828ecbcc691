// User-facing description of a planar serial chain with active and passive revolute joints.
//
// Joint i connects link i-1 (the base for i = 0) to link i; link i's frame has its x axis along
// the link, from joint i towards joint i+1. A description is plain data: Model::FromDescription
// validates it and turns it into structure plus the parameter vector θ.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "passivearm/model/named_enum.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

struct LinkDescription {
  double mass = 1.0;    // kg
  double length = 0.3;  // m, joint i to joint i+1 (the last link: joint n to the tip)
  // Centre of mass in the link frame. Defaults: halfway along the link, on its axis.
  std::optional<double> com_along;  // m
  double com_across = 0.0;          // m
  // Moment of inertia about the centre of mass. Default: uniform rod, mass * length^2 / 12.
  std::optional<double> inertia_com;  // kg m^2
};

// Friction that sticks, for the simulated arm only. Two models of the same Stribeck curve
// g(q̇) = C + (F_s − C) exp(−(q̇ / v_S)²), with C the joint's `coulomb` (the sliding level, > 0)
// and F_s >= C the static level; the viscous D q̇ stays.
//   lugre      (Canudas de Wit et al. 1995) the joint's regularised Coulomb term C φ(q̇ / v_s)
//              is replaced by σ0 z + σ1 ż, the bristle deflection z (rad) following
//              ż = q̇ − σ0 |q̇| z / g(q̇). At rest under a torque below F_s the joint holds
//              (after a presliding displacement); above it the joint breaks away.
//   switching  a stick/slip machine on the plant's brake-lock machinery: a sliding joint feels
//              g(q̇) sgn(q̇) (no regularisation); where its speed falls through zero (an event
//              the integrator locates) it sticks, momentum-conserving, if the torque needed to
//              hold it is at most F_s, else it reverses; a stuck joint is held exactly, and
//              breaks away where that holding torque reaches F_s (another located event).
//              Needs a CVODE integrator (its root finding); stiffness and damping are unused.
// The laws and identification use the rigid model (C φ): stiction is a plant-side error source.
enum class StictionModel { kLuGre, kSwitching };
constexpr std::array<NamedValue<StictionModel>, 2> EnumNames(StictionModel) {
  return {{{StictionModel::kLuGre, "lugre"}, {StictionModel::kSwitching, "switching"}}};
}

struct StictionDescription {
  double static_torque = 0.0;       // F_s, N m, >= the joint's coulomb (config key: static)
  double stribeck_velocity = 0.01;  // v_S, rad/s
  double stiffness = 1e4;           // σ0, N m/rad, of the bristles (lugre)
  double damping = 0.0;             // σ1, N m s/rad, of the bristles (lugre)
  StictionModel model = StictionModel::kLuGre;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("model", &model);
    a->Visit("static", &static_torque);
    a->Visit("stribeck_velocity", &stribeck_velocity);
    a->Visit("stiffness", &stiffness);
    a->Visit("damping", &damping);
  }
};

// Throws InvalidInput unless the joint can stick: coulomb (the sliding level, named
// `coulomb_field`) > 0, static >= coulomb, stribeck_velocity > 0, stiffness > 0, damping >= 0,
// each named `stiction_field`.<key>.
void ValidateStiction(const StictionDescription& stiction, double coulomb,
                      const std::string& stiction_field, const std::string& coulomb_field);

struct JointDescription {
  bool active = true;          // false: passive joint with a holding brake and an encoder
  double rotor_inertia = 0.0;  // J_M, kg m^2, adds to M_ii only (high-ratio drive)
  double viscous = 0.0;        // D, N m s/rad
  double coulomb = 0.0;        // C, N m; regularised as C φ(qd / coulomb_smoothing_velocity)
  std::optional<StictionDescription> stiction;  // the plant's LuGre friction on this joint
};

struct ChainDescription {
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;
  double tip_mass = 0.0;  // kg, point payload at the end of the last link
  // Gravitational acceleration in the base plane, m/s^2. Zero: a horizontal arm.
  Vector2 gravity = Vector2::Zero();
  // Velocity scale of the regularised Coulomb friction C tanh(qd / v_s), rad/s. The plant stays
  // smooth for the integrator; at |qd| = 3 v_s the friction reaches 99.5% of C.
  double coulomb_smoothing_velocity = 1e-3;
  // The shape φ of the regularised Coulomb friction C φ(qd / v_s); both rise from 0 to ±1.
  CoulombShape coulomb_shape = CoulombShape::kTanh;
};

// The arm of Arai & Tachi (1991), Table 1: horizontal, two uniform rods of 0.3 m,
// m1 = 2 kg, m2 = 1 kg, joint 1 active (J_M = 0.24 kg m^2, D1 = 2.2 N m s/rad), joint 2 passive.
ChainDescription PaperArm(double tip_mass = 0.0);

// A horizontal chain of n uniform rods. active[i] says whether joint i is actuated.
ChainDescription UniformChain(const std::vector<bool>& active, double mass = 1.0,
                              double length = 0.3);

}  // namespace passivearm
