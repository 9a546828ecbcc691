// The dynamic coupling of eq. 13 for one choice of controlled coordinates y (r of the n
// operational coordinates p) and compensating coordinates x (the other n - r):
//   H1 = J⁻¹ E_x (the columns of J⁻¹ that map ẍ to q̈), M2 = the passive joints' rows of M,
//   and the coupling matrix M2 H1, whose inverse eq. 14 needs.
// EvaluateCoupling is the first half of the operational law's step; the singularity guard and
// the singularity map call it alone to read the measures at a state (Model / Data style: the
// model is read, the workspace written, nothing allocated).
#pragma once

#include "passivearm/model/link_states.hpp"
#include "passivearm/model/model.hpp"
#include "passivearm/model/operational_coordinates.hpp"
#include "passivearm/model/singularity_measure.hpp"
#include "passivearm/model/small_lu.hpp"
#include "passivearm/model/types.hpp"

namespace passivearm {

// Everything EvaluateCoupling computes, sized once for one model and one choice of y.
struct CouplingData {
  CouplingData() = default;
  // `controlled`: the indices of y in the coordinates (r = model.num_active() of them, as
  // CoordinateIndices returns them); x is the rest, in coordinate order.
  CouplingData(const Model& model, const IndexList& controlled);

  IndexList controlled, compensating;  // r and n - r coordinate indices
  // Two joints, one of them passive (the paper's arm): J⁻¹, H1 and M2 H1 by EvaluateCoupling's
  // closed form, bit for bit the general path's numbers; lu_j and lu_c are then not computed
  // (the law solves with J, det J and det M2H1 written out the same way).
  bool two_joints_one_passive = false;
  LinkStates links;          // the forward pass at q, q̇
  Matrix M;                  // n x n inertia (eq. 1)
  Vector b;                  // n bias torques (Coriolis, gravity, friction)
  Vector p, jdqd;            // n coordinates and J̇ q̇
  Matrix J;                  // n x n Jacobian
  SmallLu lu_j;              // of J
  Matrix H1;                 // n x (n - r)
  Matrix M2;                 // (n - r) x n
  Matrix M2H1;               // (n - r) x (n - r), eq. 13
  SmallLu lu_c;              // of M2 H1 (not computed when n = r)
  SingularityReport report;  // of the last evaluation
  Vector unit, column;       // scratch
};

// Fills `data` at (q, q̇) and returns its report. Where q or q̇ is not finite everything in the
// report is NaN; where the Jacobian measure is not above `kinematic_threshold`, J⁻¹ is not
// formed and the coupling entries stay NaN. For n = r, det M2H1 is 1 and the measure 1.
const SingularityReport& EvaluateCoupling(const Model& model,
                                          const OperationalCoordinates& coordinates,
                                          const Vector& q, const Vector& qd,
                                          double kinematic_threshold, CouplingData* data);

}  // namespace passivearm
