// Model: the immutable structure of a planar chain plus its dynamic parameters θ.
//
// The structure (number of joints, link lengths, which joints are active, gravity, friction
// smoothing) never changes after construction. θ is the standard inertial parameter vector,
// kept as explicit data beside the structure (see parameters.hpp for its layout and for the
// rod-structured physical set of the paper): identification and adaptation act on θ through the
// regressor, and WithTheta() makes a copy with new parameters without touching the heap.
#pragma once

#include <array>

#include "passivearm/model/chain_description.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

class Model {
 public:
  // An empty placeholder (dof 0) to be assigned from FromDescription().
  Model() = default;
  // Validates the description; throws InvalidInput naming the bad field. The laws that move
  // all passive joints at once need r >= n - r actuators; `sequential_release` admits more
  // passive joints than actuators, for point-to-point control that releases the brakes one at
  // a time (paper §2.2).
  static Model FromDescription(const ChainDescription& description,
                               bool sequential_release = false);

  int dof() const { return dof_; }
  int num_active() const { return static_cast<int>(active_joints_.size()); }
  int num_passive() const { return static_cast<int>(passive_joints_.size()); }
  bool is_active(int joint) const { return active_mask_[joint] != 0; }
  // Joint indices (0-based, increasing) of the active and the passive joints.
  const IndexList& active_joints() const { return active_joints_; }
  const IndexList& passive_joints() const { return passive_joints_; }
  double length(int link) const { return lengths_[link]; }
  const Vector& lengths() const { return lengths_; }
  const Vector2& gravity() const { return gravity_; }
  // Whether gravity acts (else link 1's angle drops out of the dynamics).
  // Kept beside the vector: the two-joint closed forms ask at every stage.
  bool has_gravity() const { return has_gravity_; }
  double coulomb_smoothing_velocity() const { return coulomb_smoothing_velocity_; }
  CoulombShape coulomb_shape() const { return coulomb_shape_; }

  // Joints with the plant's stiction (chain_description.hpp) and its parameters there.
  JointMask stiction_joints() const { return stiction_joints_; }
  const StictionDescription& stiction(int joint) const { return stiction_[joint]; }

  // Standard inertial parameters, 7 per joint (parameters.hpp).
  const ParamVector& theta() const { return theta_; }
  int num_params() const { return kParamsPerJoint * dof_; }

  // Sums of θ and the lengths that the two-joint closed forms (two_link_dynamics.hpp) use at
  // every evaluation, formed once with θ in the order those forms summed them, so their results
  // keep their bits. Index 0 with the joint's rotor inertia, 1 with it taken off. Zero unless
  // dof is 2.
  struct TwoLinkSums {
    double hx = 0.0, hy = 0.0;        // link 2's first moment (h_x, h_y)
    double l1_hx = 0.0, l1_hy = 0.0;  // L_1 h_x, L_1 h_y
    double i2 = 0.0;                  // I_2, link 2's inertia about joint 2
    double m11_rest[2] = {};          // (I_1 + m_2 L_1²) + (I_2 + J_M1): M_11 less 2 L_1 a_x
    double m22[2] = {};               // I_2 + J_M2
    double g1_x = 0.0, g1_y = 0.0;    // (h_x1 + m_2 L_1, h_y1): link 1's moment, link 2's mass on
  };
  const TwoLinkSums& two_link_sums() const { return two_link_sums_; }

  // Copy with other parameters. Throws InvalidInput on a size mismatch or non-finite entries;
  // allocation-free (all storage is bounded).
  Model WithTheta(const Eigen::Ref<const Eigen::VectorXd>& theta) const;
  // A copy with another Coulomb smoothing velocity v_s (> 0, rad/s); throws InvalidInput.
  Model WithCoulombSmoothing(double velocity) const;

 private:
  int dof_ = 0;
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxJoints, 1> active_mask_;
  IndexList active_joints_;
  IndexList passive_joints_;
  Vector lengths_;
  Vector2 gravity_ = Vector2::Zero();
  bool has_gravity_ = false;  // gravity_ != 0
  double coulomb_smoothing_velocity_ = 1e-3;
  CoulombShape coulomb_shape_ = CoulombShape::kTanh;
  JointMask stiction_joints_ = 0;
  std::array<StictionDescription, kMaxJoints> stiction_{};
  ParamVector theta_;
  TwoLinkSums two_link_sums_;

  void FormTwoLinkSums();  // from theta_ and lengths_
};

}  // namespace passivearm
