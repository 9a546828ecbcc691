// Eq. 14 by recursion: the active torques that give r controlled coordinates y their commanded
// accelerations a while every free passive joint carries zero torque, without forming M, J or
// H densely (docs/equations.md, "Eq. 14 in linear time", has the derivation and the operation
// count beside the paper's).
//
// Eq. 14 is the unique solution of n linear conditions on q̈:
//   ÿ = J_y q̈ + (J̇ q̇)_y = a            (r rows: the controlled coordinates)
//   (M q̈ + b)_P = 0                      (n − r rows: the passive joints)
// and τ_A = (M q̈ + b)_A; the compensating coordinates x do not enter. Here the joints split
// into prescribed ones (a controlled joint angle, q̈_i = a; a braked joint, q̈_i = 0), free ones
// with zero torque (the other passive joints) and free ones with unknown torque u (the other
// active joints). The articulated-body recursion with prescribed joints (Featherstone's hybrid
// dynamics) gives q̈, the tip's acceleration and the prescribed joints' torques as an affine
// function of u: one pass with the velocities and gravity, and one unit pass per unknown,
// which share the articulated inertias. The conditions left — the controlled tip coordinates
// (at most 3) and zero torque on controlled passive joints — form a small system G u = d.
// Cost O(n (1 + k)), k = the size of G: O(n) whenever few passive joint angles are controlled;
// the coupling measure (no SVD) costs one more pass: its k passes give G by reciprocity, and a
// last one applies the solved torques.
#pragma once

#include <Eigen/Core>

#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/planar_spatial.hpp"
#include "passivearm/model/small_lu.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

enum class RecursiveStatus {
  kOk,
  kSingular,        // G is singular (|det G| <= 1e-12 Π ‖G_k‖ over its rows): a dynamic or
                    // kinematic singularity
  kOverconstrained  // a braked joint's angle is controlled, or the counts do not match
};

// The workspace of SolveOperationalTorques for one model and one choice of controlled
// coordinates: sized once, nothing allocated per call.
struct RecursiveOperationalData {
  static constexpr int kMaxUnknowns = kMaxJoints;
  static constexpr int kMaxColumns = kMaxUnknowns + 2;  // base, k unit passes, solved torques

  RecursiveOperationalData() = default;
  // `controlled`: indices into `coordinates` (as CoordinateIndices returns them).
  RecursiveOperationalData(const Model& model, const OperationalCoordinates& coordinates,
                           const IndexList& controlled);

  // Outputs of the last preparation: the controlled coordinates' values y and rates ẏ (r
  // entries, in the order of `controlled`).
  Vector value, rate;
  // Outputs of the last solve.
  Vector qdd;   // n joint accelerations
  Vector tau;   // n joint torques: the active joints' law, 0 on free passive joints, the
                // brake's holding torque on braked ones
  Matrix gain;  // G, k x k: the conditions' response to the unknown torques
  // |det G| / Π_r n_r, n_r the length of condition r's response to unit torques on all the free
  // joints (a fully actuated arm's): in [0, 1], 0 at a singularity, unit-free; no SVD. For one
  // condition it is the share of the fully actuated arm's authority over the coordinate that
  // the active joints have. 1 with no conditions; NaN when `measure` is off, and not updated
  // when the solve stops at a singular G.
  double coupling_measure = 0.0;
  bool measure = true;  // compute coupling_measure (k + 2 passes instead of k + 1)
  // Two-joint chains take the recursion's closed form (M, b, the tip's Jacobian rows and a
  // k x k solve, k <= 2: the same outputs to rounding); false forces the recursion, the closed
  // form's reference in the tests.
  bool closed_form = true;
  double gain_determinant = 1.0;  // det G of the last solve (1 with no conditions)
  int unknowns = 0;
  RecursiveStatus status = RecursiveStatus::kOk;

  // Structure of the controlled set.
  int tip_rows[3] = {};    // which tip coordinate each tip condition is (0 x, 1 y, 2 angle)
  int tip_target[3] = {};  // its index in `a`
  int num_tip = 0;
  int joint_target[kMaxJoints] = {};  // per joint: index in `a` of its controlled angle, or -1

  // Per-link workspace (link frames, origin at each joint).
  double c[kMaxJoints] = {}, s[kMaxJoints] = {};  // cos, sin of q_i
  double abs_c = 1.0, abs_s = 0.0;                // of the last link's absolute angle
  double parent_length[kMaxJoints] = {};          // L of link i − 1 (0 for the first link)
  double rotor[kMaxJoints] = {};                  // J_M of joint i
  planar::Inertia inertia[kMaxJoints];            // the link's spatial inertia
  planar::Inertia articulated[kMaxJoints];        // IA_i
  planar::Inertia reduced[kMaxJoints];            // what joint i passes on to its parent
  planar::Spatial bias[kMaxJoints];               // pA_i of the base pass
  static constexpr int kMaxInterleaved = 3;       // unit passes run side by side
  planar::Spatial unit_bias[kMaxJoints][kMaxInterleaved];  // pA_i of the current unit passes
  double unit_u[kMaxJoints][kMaxInterleaved] = {};         // u_i of the current unit passes
  double unit_torque[kMaxJoints] = {};                     // a pass's torques (0 between passes)
  planar::Spatial velocity[kMaxJoints], coriolis[kMaxJoints];
  planar::Spatial velocity_bias[kMaxJoints];  // v ×* I v, the base pass's link biases
  planar::Spatial U[kMaxJoints];
  double D[kMaxJoints] = {}, inverse_D[kMaxJoints] = {}, u[kMaxJoints] = {};
  double friction[kMaxJoints] = {};
  int free_unknown[kMaxJoints] = {};        // unknown-torque joints, in order
  int passive_conditions[kMaxJoints] = {};  // controlled passive joints, in order
  int num_passive_conditions = 0, conditions = 0;
  JointMask prescribed = 0, held = 0;
  bool prepared = false;  // PrepareOperationalTorques succeeded since the last change
  // Responses: pass 0 the base (velocities, gravity); with the measure, pass r + 1 the unit
  // input of condition r and pass k + 1 the solved torques; without, pass j + 1 a unit torque
  // on unknown j.
  Eigen::Matrix<double, kMaxJoints, kMaxColumns> pass_qdd, pass_tau;
  Eigen::Matrix<double, kMaxJoints, kMaxColumns> pass_condition;
  Vector rhs, solution;
  SmallLu lu;
  // The closed form's state (n = 2): M (m11, m12, m22), b = h + g + friction, and the tip's
  // Jacobian rows and J̇q̇ for x, y and the angle.
  double two_m[3] = {}, two_b[2] = {}, two_jacobian[3][2] = {}, two_drift[3] = {};
};

// Eq. 14 at (q, q̇) for commanded accelerations `a` (r entries, in the order of `controlled`)
// with the passive joints in `held` braked (their q̇ must be given as 0). Writes data->qdd and
// data->tau, and returns the status (also in data->status). The same as Prepare then Finish.
RecursiveStatus SolveOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& q,
                                        const Eigen::Ref<const Vector>& qd,
                                        const Eigen::Ref<const Vector>& a, JointMask held,
                                        RecursiveOperationalData* data);

// The part that does not depend on a: link frames, velocities, articulated inertias, and the
// controlled coordinates' y and ẏ (data->value, data->rate), which a feedback law needs to
// form a. kOverconstrained if the counts do not match (nothing else is then valid).
RecursiveStatus PrepareOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& q,
                                          const Eigen::Ref<const Vector>& qd, JointMask held,
                                          RecursiveOperationalData* data);

// The passes with a, from the last successful preparation (an always-on check).
RecursiveStatus FinishOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& a,
                                         RecursiveOperationalData* data);

}  // namespace passivearm
