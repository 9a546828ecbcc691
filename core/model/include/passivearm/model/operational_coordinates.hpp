// Operational coordinates p = f(q): n scalar coordinates chosen from the tip's x and y, the tip
// orientation and joint angles, with the Jacobian J = ∂f/∂q and the drift term J̇ q̇ (eq. 8-9).
//
// A redundant choice of tip coordinates is completed with joint angles (auxiliary coordinates,
// as the paper suggests), so that J is square and can be inverted.
#pragma once

#include <string>
#include <vector>

#include "passivearm/model/link_states.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

struct Coordinate {
  enum class Kind { kTipX, kTipY, kTipAngle, kJointAngle };
  Kind kind = Kind::kTipX;
  int joint = -1;  // for kJointAngle: the joint index (0-based)

  static Coordinate TipX() { return {Kind::kTipX, -1}; }
  static Coordinate TipY() { return {Kind::kTipY, -1}; }
  static Coordinate TipAngle() { return {Kind::kTipAngle, -1}; }
  static Coordinate Joint(int j) { return {Kind::kJointAngle, j}; }

  // "x", "y", "theta", "q1", "q2", ... (joints from 1).
  std::string Name() const;
  // Inverse of Name(); throws InvalidInput naming `field`.
  static Coordinate Parse(const std::string& name, const std::string& field);
};

// The number k of a joint named "qk" (k from 1, at most three digits, no leading zero), or -1
// for any other name. Bounded on purpose: a name is user input.
int JointNumber(const std::string& name);

class OperationalCoordinates {
 public:
  // Throws InvalidInput if the list does not have n entries, repeats one, or names a joint
  // outside the chain.
  OperationalCoordinates(const Model& model, const std::vector<Coordinate>& coordinates);

  // The paper's Cartesian choice: p = (x, y) for n = 2, (x, y, theta) for n = 3, and
  // (x, y, theta, q1, ..., q_{n-3}) beyond.
  static OperationalCoordinates Cartesian(const Model& model);
  // p = q.
  static OperationalCoordinates JointAngles(const Model& model);

  int size() const { return size_; }
  const Coordinate& coordinate(int k) const { return coords_[k]; }
  std::vector<std::string> Names() const;
  // Index of a coordinate in p, or -1.
  int IndexOf(const Coordinate& c) const;

  // p, J (n x n) and J̇ q̇ (n). Any output pointer may be null.
  void Evaluate(const Eigen::Ref<const Vector>& q, const Eigen::Ref<const Vector>& qd, Vector* p,
                Matrix* J, Vector* jdot_qd) const;
  // The same from a forward pass already computed for (q, q̇) (see InertiaAndBias).
  void Evaluate(const LinkStates& s, const Eigen::Ref<const Vector>& q, Vector* p, Matrix* J,
                Vector* jdot_qd) const;

 private:
  // p, J and J̇q̇ from L_i cos θ_i (cx), L_i sin θ_i (sy), the absolute rates ω_i and the last
  // link's absolute angle θ_n: what both Evaluate overloads share.
  void Fill(const double* cx, const double* sy, const double* w, double th,
            const Eigen::Ref<const Vector>& q, Vector* p, Matrix* J, Vector* jdot_qd) const;

  int size_ = 0;
  Vector lengths_;
  Coordinate coords_[kMaxJoints];
};

// The indices in `coordinates` of `names` (e.g. a law's controlled coordinates): exactly
// `count` of them, each known and each once. Throws InvalidInput naming `field` or
// `field[k]`.
IndexList CoordinateIndices(const OperationalCoordinates& coordinates,
                            const std::vector<std::string>& names, int count,
                            const std::string& field);

// Tip position (x, y) for joint angles q; lengths from the model.
Vector2 TipPosition(const Model& model, const Eigen::Ref<const Vector>& q);

// Joint angles (q1, ψ) of a 2-link arm with link lengths L1, L2 that put the tip at (x, y),
// with ψ > 0 (`positive_elbow`) or ψ < 0. False if the point is out of reach, i.e. |tip| is
// not within [|L1 - L2|, L1 + L2] (q is then unchanged).
bool TwoLinkAngles(double L1, double L2, double x, double y, bool positive_elbow, Vector2& q);

}  // namespace passivearm
