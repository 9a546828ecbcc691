#include "passivearm/model/operational_coupling.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/dynamics.hpp"
#include "passivearm/model/error.hpp"
#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/two_link_dynamics.hpp"

namespace passivearm {
CouplingData::CouplingData(const Model& model, const IndexList& controlled_coordinates)
    : controlled(controlled_coordinates) {
  const int n = model.dof(), r = model.num_active();
  PASSIVEARM_CHECK(controlled.size() == r);
  compensating.resize(n - r);
  int m = 0;
  for (int k = 0; k < n; ++k) {
    bool is_controlled = false;
    for (int j = 0; j < r; ++j) is_controlled = is_controlled || controlled[j] == k;
    if (!is_controlled) compensating[m++] = k;
  }
  PASSIVEARM_CHECK(m == n - r);
  two_joints_one_passive = n == 2 && r == 1;
  M.setZero(n, n);
  b.setZero(n);
  p.setZero(n);
  jdqd.setZero(n);
  J.setZero(n, n);
  H1.setZero(n, n - r);
  M2.setZero(n - r, n);
  M2H1.setZero(n - r, n - r);
  unit.setZero(n);
  column.setZero(n);
}

namespace {

// The rest of EvaluateCoupling for two joints and one passive joint, from J, M and b: SmallLu's
// 2 x 2 and 1 x 1 closed forms, HadamardRatio, the unit solve for H1, the lazy product and
// CouplingMeasure's one-by-one case with the same operations in the same order (no contraction
// without -mfma), so every number is the general path's, without its sizes, copies and calls.
void TwoJointsOnePassive(const Model& model, double kinematic_threshold, CouplingData& d) {
  const double j00 = d.J(0, 0), j01 = d.J(0, 1), j10 = d.J(1, 0), j11 = d.J(1, 1);
  const double det_j = j00 * j11 - j01 * j10;
  d.report.det_jacobian = det_j;
  // ‖row‖ = sqrt(a² + b²) as Eigen sums two entries; the product from 1.0 as HadamardRatio's.
  const double rows = (1.0 * std::sqrt(j00 * j00 + j01 * j01)) * std::sqrt(j10 * j10 + j11 * j11);
  double measure = 0.0;
  if (rows > 0.0) {
    measure = std::abs(det_j) / rows;
    if (!std::isfinite(measure)) measure = 0.0;
  }
  d.report.jacobian_measure = measure;
  if (!(measure > kinematic_threshold)) return;
  // H1 = J⁻¹ e_x, the unit's zero entry multiplied as the solve does.
  const double u0 = d.compensating[0] == 0 ? 1.0 : 0.0, u1 = d.compensating[0] == 0 ? 0.0 : 1.0;
  const double h0 = (j11 * u0 - j01 * u1) / det_j, h1 = (j00 * u1 - j10 * u0) / det_j;
  d.H1(0, 0) = h0;
  d.H1(1, 0) = h1;
  const int passive = model.passive_joints()[0];
  const double a0 = d.M(passive, 0), a1 = d.M(passive, 1);
  d.M2(0, 0) = a0;
  d.M2(0, 1) = a1;
  const double coupling = a0 * h0 + a1 * h1;
  d.M2H1(0, 0) = coupling;
  d.report.det_coupling = coupling;
  const double s = std::sqrt(a0 * a0 + a1 * a1) * std::sqrt(h0 * h0 + h1 * h1);
  double smin = 0.0;
  if (s > 0.0 && std::isfinite(s)) {
    smin = std::abs(coupling / s);
    if (!std::isfinite(smin)) smin = 0.0;
  }
  d.report.coupling_measure = smin;
}

}  // namespace

const SingularityReport& EvaluateCoupling(const Model& model,
                                          const OperationalCoordinates& coordinates,
                                          const Vector& q, const Vector& qd,
                                          double kinematic_threshold, CouplingData* data) {
  CouplingData& d = *data;
  const int n = model.dof(), m = n - model.num_active();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d.report = SingularityReport{nan, nan, nan, nan};
  if (!IsUsableState(q, qd, n)) return d.report;
  if (n == 2) {
    // Two joints: M and b in closed form (two_link_dynamics.hpp), the coordinates from q.
    coordinates.Evaluate(q, qd, &d.p, &d.J, &d.jdqd);
    const bool gravity = model.has_gravity();
    double s1 = 0.0, c1 = 1.0, s2, c2, inertia[3], bias[2];
    if (gravity) FastSinCos(q[0], &s1, &c1);
    FastSinCos(q[1], &s2, &c2);
    TwoLinkInertiaAndFullBias(model, gravity, s1, c1, s2, c2, qd.data(), inertia, bias);
    d.M.resize(2, 2);
    d.M << inertia[0], inertia[1], inertia[1], inertia[2];
    d.b.resize(2);
    d.b << bias[0], bias[1];
    if (d.two_joints_one_passive) {
      TwoJointsOnePassive(model, kinematic_threshold, d);
      return d.report;
    }
  } else {
    InertiaAndBias(model, q, qd, d.links, d.M, d.b);
    coordinates.Evaluate(d.links, q, &d.p, &d.J, &d.jdqd);
  }

  d.lu_j.Compute(d.J);
  const double det_j = d.lu_j.determinant();
  d.report.det_jacobian = det_j;
  d.report.jacobian_measure = HadamardRatio(d.J, det_j);
  if (!(d.report.jacobian_measure > kinematic_threshold)) return d.report;
  // Only the columns H1 = J⁻¹ E_x are needed explicitly; H2 a - H J̇q̇ is one more solve.
  for (int k = 0; k < m; ++k) {
    d.unit.setZero(n);
    d.unit[d.compensating[k]] = 1.0;
    d.lu_j.Solve(d.unit, d.column);
    d.H1.col(k) = d.column;
  }
  for (int k = 0; k < m; ++k) d.M2.row(k) = d.M.row(model.passive_joints()[k]);
  d.M2H1.noalias() = d.M2.lazyProduct(d.H1);
  if (m > 0) {
    d.lu_c.Compute(d.M2H1);
    d.report.det_coupling = d.lu_c.determinant();
  } else {
    d.report.det_coupling = 1.0;
  }
  d.report.coupling_measure = CouplingMeasure(d.M2, d.H1, d.M2H1);
  return d.report;
}

}  // namespace passivearm
