// Dynamic parameters as data: the standard inertial set θ and the parametrisations mapped onto it.
//
// Standard inertial set (the one the regressor is linear in), 7 entries per joint i = 1..n,
// stored in blocks [m_i, mx_i, my_i, I_i, JM_i, D_i, C_i] at offset 7(i-1):
//   m_i    mass of link i                                    kg
//   mx_i   first moment along link i  (m_i * com_along)      kg m
//   my_i   first moment across link i (m_i * com_across)     kg m
//   I_i    inertia of link i about joint i                   kg m^2
//   JM_i   rotor inertia at joint i                          kg m^2
//   D_i    viscous friction at joint i                       N m s/rad
//   C_i    Coulomb friction at joint i (regularised)         N m
// A tip payload m_t is folded into the last link: m_n += m_t, mx_n += m_t L_n, I_n += m_t L_n^2.
//
// Any other parametrisation is an affine map θ = offset + to_standard · π of its own vector π.
// RodStructuredSet is the paper's physical view: uniform rods of fixed length, so link i
// contributes m_i (mass), m_i L_i / 2 (first moment) and m_i L_i^2 / 3 (inertia about its joint);
// π = [m_1..m_n, JM_1..JM_n, D_1..D_n, C_1..C_n, m_t].
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/model.hpp"

namespace passivearm {

enum class StandardParam { kMass = 0, kMomentX, kMomentY, kInertia, kRotor, kViscous, kCoulomb };

inline int StandardIndex(int joint, StandardParam which) {
  return kParamsPerJoint * joint + static_cast<int>(which);
}

// "m1", "mx1", "my1", "I1", "JM1", "D1", "C1", "m2", ... (joints numbered from 1).
std::string StandardParameterName(int index);

// θ of a description (with the tip mass folded into the last link). Does not validate.
Eigen::VectorXd StandardParametersOf(const ChainDescription& description);

// Why θ (standard set) is not physically consistent, or "" if it is: each link's mass > 0
// (or a massless link with no first moment), its inertia about the centre of mass,
// I - (mx² + my²) / m, >= 0; rotor inertia and friction >= 0.
std::string PhysicalViolation(const Eigen::VectorXd& theta);

// The description with `structure`'s geometry, joints' kinds and friction shape, and the values
// of θ (the tip mass is then part of the last link). Throws InvalidInput naming the violation
// when θ is not physically consistent.
ChainDescription DescriptionOfStandard(const ChainDescription& structure,
                                       const Eigen::VectorXd& theta);

// θ = offset + to_standard * π.
struct Parametrization {
  std::string name;
  std::vector<std::string> names;  // one per entry of π
  Eigen::MatrixXd to_standard;     // (7n) x size(π)
  Eigen::VectorXd offset;          // 7n

  int size() const { return static_cast<int>(names.size()); }
  Eigen::VectorXd ToStandard(const Eigen::VectorXd& pi) const { return offset + to_standard * pi; }
  // Index of a named entry, or -1.
  int IndexOf(const std::string& name) const;
};

// The identity map on the standard set of an n-joint chain.
Parametrization StandardSet(int dof);

// The paper's rod-structured physical set for a model's lengths.
Parametrization RodStructuredSet(const Model& model);

// π of the rod-structured set for a description. Throws InvalidInput if a link is not a uniform
// rod on its axis (such a link is not expressible in this set).
Eigen::VectorXd RodParametersOf(const ChainDescription& description);

// π of `set` for a standard θ: the least-squares solution of offset + to_standard π = θ, for a
// caller that has a Model but not its description (a uniform-rod arm has an exact π in the rod
// set). Throws InvalidInput("theta") when θ is not in the set's range (relative residual above
// 1e-9: a link that is not a uniform rod, for the rod set).
Eigen::VectorXd ParametersOfTheta(const Parametrization& set, const Eigen::VectorXd& theta);

// A sub-parametrisation: the entries named in `free` stay free; every other entry is fixed at
// its value in `values` (a full π of `base`) and moves into the offset.
// Throws InvalidInput for an unknown or repeated name.
Parametrization SelectParameters(const Parametrization& base, const Eigen::VectorXd& values,
                                 const std::vector<std::string>& free);

}  // namespace passivearm
