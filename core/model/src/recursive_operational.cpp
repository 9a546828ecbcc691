#include "passivearm/model/recursive_operational.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/error.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {
namespace {

using planar::AddInertiaToParent;
using planar::CrossForce;
using planar::ForceToParent;
using planar::Inertia;
using planar::MotionToChild;
using planar::Spatial;
constexpr double kSingularRatio = 1e-12;

}  // namespace

RecursiveOperationalData::RecursiveOperationalData(const Model& model,
                                                   const OperationalCoordinates& coordinates,
                                                   const IndexList& controlled) {
  const int n = model.dof();
  for (int i = 0; i < kMaxJoints; ++i) joint_target[i] = -1;
  for (int k = 0; k < controlled.size(); ++k) {
    const Coordinate& co = coordinates.coordinate(controlled[k]);
    switch (co.kind) {
      case Coordinate::Kind::kJointAngle:
        joint_target[co.joint] = k;
        break;
      case Coordinate::Kind::kTipX:
      case Coordinate::Kind::kTipY:
      case Coordinate::Kind::kTipAngle:
        PASSIVEARM_CHECK(num_tip < 3);
        tip_rows[num_tip] = co.kind == Coordinate::Kind::kTipX   ? 0
                            : co.kind == Coordinate::Kind::kTipY ? 1
                                                                 : 2;
        tip_target[num_tip++] = k;
        break;
    }
  }
  qdd.setZero(n);
  tau.setZero(n);
  value.setZero(controlled.size());
  rate.setZero(controlled.size());
  rhs.setZero(n);
  solution.setZero(n);
}

RecursiveStatus PrepareOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& q,
                                          const Eigen::Ref<const Vector>& qd, JointMask held,
                                          RecursiveOperationalData* data) {
  RecursiveOperationalData& d = *data;
  const int n = model.dof();
  const auto& theta = model.theta();
  const double vs = model.coulomb_smoothing_velocity();
  d.prepared = false;

  // Which joints are prescribed, which carry an unknown torque, which conditions remain.
  d.prescribed = held;
  d.held = held;
  int unknowns = 0;
  d.num_passive_conditions = 0;
  for (int i = 0; i < n; ++i) {
    const JointMask bit = JointMask{1} << i;
    if (d.joint_target[i] >= 0) {
      if (held & bit) return d.status = RecursiveStatus::kOverconstrained;
      d.prescribed |= bit;
      if (!model.is_active(i)) d.passive_conditions[d.num_passive_conditions++] = i;
    } else if (model.is_active(i) && !(held & bit)) {
      d.free_unknown[unknowns++] = i;
    }
  }
  d.conditions = d.num_tip + d.num_passive_conditions;
  if (d.conditions != unknowns) return d.status = RecursiveStatus::kOverconstrained;
  d.unknowns = unknowns;

  // Outward: link inertias, velocities and the velocity-product terms; the absolute angle's
  // sine and cosine by angle addition, and with them the tip's position.
  for (int i = 0; i < n; ++i) planar::SinCos(q[i], &d.s[i], &d.c[i]);
  double abs_c = 1.0, abs_s = 0.0, angle = 0.0, rate = 0.0, tip_x = 0.0, tip_y = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ci = abs_c * d.c[i] - abs_s * d.s[i];
    abs_s = abs_s * d.c[i] + abs_c * d.s[i];
    abs_c = ci;
    angle += q[i];
    rate += qd[i];
    tip_x += model.length(i) * abs_c;
    tip_y += model.length(i) * abs_s;
    const int o = StandardIndex(i, StandardParam::kMass);
    const double m = theta[o], hx = theta[o + 1], hy = theta[o + 2], I = theta[o + 3];
    d.inertia[i] = planar::LinkInertia(m, hx, hy, I);
    const double L = i > 0 ? model.length(i - 1) : 0.0;
    Spatial v = i > 0 ? MotionToChild(d.c[i], d.s[i], L, d.velocity[i - 1]) : Spatial{};
    v.w += qd[i];
    d.velocity[i] = v;
    d.coriolis[i] = planar::CrossJointRate(v, qd[i]);
    d.velocity_bias[i] = CrossForce(v, d.inertia[i] * v);
    const double coulomb = theta[StandardIndex(i, StandardParam::kCoulomb)];
    d.friction[i] =
        theta[StandardIndex(i, StandardParam::kViscous)] * qd[i] +
        (coulomb != 0.0 ? coulomb * CoulombFactor(model.coulomb_shape(), qd[i] / vs) : 0.0);
  }
  d.abs_c = abs_c;
  d.abs_s = abs_s;
  // The controlled coordinates and their rates: the tip's velocity is the last link's joint
  // velocity plus ω × r to the tip, rotated into the base frame.
  const Spatial& v = d.velocity[n - 1];
  const double Ltip = model.length(n - 1);
  const double vx = v.x, vy = v.y + v.w * Ltip;
  const double tip_rate[3] = {abs_c * vx - abs_s * vy, abs_s * vx + abs_c * vy, rate};
  const double tip_value[3] = {tip_x, tip_y, angle};
  for (int r = 0; r < d.num_tip; ++r) {
    d.value[d.tip_target[r]] = tip_value[d.tip_rows[r]];
    d.rate[d.tip_target[r]] = tip_rate[d.tip_rows[r]];
  }
  for (int i = 0; i < n; ++i) {
    if (d.joint_target[i] >= 0) {
      d.value[d.joint_target[i]] = q[i];
      d.rate[d.joint_target[i]] = qd[i];
    }
  }

  // Inward, inertia only (shared by every pass): articulated inertias IA, U = IA s,
  // D = sᵀ IA s + J_M, and the inertia a free joint passes on, IA − U Uᵀ / D.
  for (int i = n - 1; i >= 0; --i) d.articulated[i] = d.inertia[i];
  for (int i = n - 1; i >= 0; --i) {
    Inertia& Ia = d.reduced[i];
    Ia = d.articulated[i];
    if (!(d.prescribed & (JointMask{1} << i))) {
      d.U[i] = planar::Column0(Ia);
      d.D[i] = d.U[i].w + theta[StandardIndex(i, StandardParam::kRotor)];
      d.inverse_D[i] = 1.0 / d.D[i];  // once: every pass divides by D
      Ia = planar::MinusOuter(Ia, d.U[i], d.inverse_D[i]);
    }
    if (i > 0) AddInertiaToParent(d.c[i], d.s[i], model.length(i - 1), Ia, d.articulated[i - 1]);
  }
  d.prepared = true;
  return d.status = RecursiveStatus::kOk;
}

RecursiveStatus FinishOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& a,
                                         RecursiveOperationalData* data) {
  RecursiveOperationalData& d = *data;
  PASSIVEARM_CHECK(d.prepared);
  const int n = model.dof();
  const auto& theta = model.theta();
  const int unknowns = d.unknowns, conditions = d.conditions;
  const int num_passive_conditions = d.num_passive_conditions;
  const int* passive_conditions = d.passive_conditions;
  const JointMask held = d.held;

  // One pass per column: 0 with velocities, gravity, friction and the prescribed
  // accelerations; j + 1 with unit torque on unknown j and nothing else; and, for the coupling
  // measure, one per condition with a unit tip force (or moment) or a unit acceleration of a
  // controlled passive joint, nothing else.
  const double Ltip = model.length(n - 1);
  const Vector2& g = model.gravity();
  auto run_pass = [&](int column, int torque_joint, int accel_joint, const Spatial* tip_force) {
    const bool base = column == 0;
    for (int i = 0; i < n; ++i) {
      d.bias[i] = base ? d.velocity_bias[i] : Spatial{};
    }
    if (tip_force) d.bias[n - 1] = d.bias[n - 1] - *tip_force;
    // A unit torque or acceleration on joint j leaves every link beyond it without bias.
    const int first = torque_joint >= 0 ? torque_joint : accel_joint >= 0 ? accel_joint : n - 1;
    for (int i = first; i >= 0; --i) {
      const JointMask bit = JointMask{1} << i;
      Spatial pa = d.bias[i];
      if (d.prescribed & bit) {
        const int k = d.joint_target[i];
        const double alpha = base && k >= 0 ? a[k] : (i == accel_joint ? 1.0 : 0.0);
        Spatial acc = base ? d.coriolis[i] : Spatial{};
        acc.w += alpha;
        pa = pa + d.articulated[i] * acc;
      } else {
        const double torque = i == torque_joint ? 1.0 : 0.0;
        d.u[i] = torque - (base ? d.friction[i] : 0.0) - pa.w;
        if (base) pa = pa + d.reduced[i] * d.coriolis[i];
        pa = pa + (d.u[i] * d.inverse_D[i]) * d.U[i];
      }
      if (i > 0)
        d.bias[i - 1] = d.bias[i - 1] + ForceToParent(d.c[i], d.s[i], model.length(i - 1), pa);
    }
    for (int i = first + 1; i < n; ++i) d.u[i] = 0.0;
    // Outward: accelerations, free joints' q̈, prescribed joints' torques.
    Spatial parent = base ? Spatial{0.0, -g.x(), -g.y()} : Spatial{};
    for (int i = 0; i < n; ++i) {
      const JointMask bit = JointMask{1} << i;
      Spatial acc = MotionToChild(d.c[i], d.s[i], i > 0 ? model.length(i - 1) : 0.0, parent);
      if (base) acc = acc + d.coriolis[i];
      double qdd;
      if (d.prescribed & bit) {
        const int k = d.joint_target[i];
        qdd = base && k >= 0 ? a[k] : (i == accel_joint ? 1.0 : 0.0);
        acc.w += qdd;
        const Spatial f = d.articulated[i] * acc + d.bias[i];
        d.pass_tau(i, column) = f.w + theta[StandardIndex(i, StandardParam::kRotor)] * qdd +
                                (base ? d.friction[i] : 0.0);
      } else {
        qdd = (d.u[i] - planar::Dot(d.U[i], acc)) * d.inverse_D[i];
        acc.w += qdd;
        d.pass_tau(i, column) = i == torque_joint ? 1.0 : 0.0;
      }
      d.pass_qdd(i, column) = qdd;
      d.accel[i] = acc;
      parent = acc;
    }
    // The tip's classical acceleration in the base frame: a_o + ω × v_o at the last joint,
    // plus α × r − ω² r to the tip, rotated by the last link's absolute angle.
    const Spatial& v = d.velocity[n - 1];
    const Spatial& acc = d.accel[n - 1];
    double ax = acc.x - (base ? v.w * v.y + v.w * v.w * Ltip : 0.0);
    double ay = acc.y + acc.w * Ltip + (base ? v.w * v.x : 0.0);
    // The base pass accelerates the base by −g (gravity for free): the tip's true
    // acceleration is g more than the recursion's.
    const double tip[3] = {d.abs_c * ax - d.abs_s * ay + (base ? g.x() : 0.0),
                           d.abs_s * ax + d.abs_c * ay + (base ? g.y() : 0.0), 0.0};
    double spin = 0.0;
    for (int i = 0; i < n; ++i) spin += d.pass_qdd(i, column);
    for (int r = 0; r < d.num_tip; ++r)
      d.pass_condition(r, column) = d.tip_rows[r] == 2 ? spin : tip[d.tip_rows[r]];
    for (int r = 0; r < num_passive_conditions; ++r)
      d.pass_condition(d.num_tip + r, column) = d.pass_tau(passive_conditions[r], column);
  };
  for (int pass = 0; pass <= unknowns; ++pass) {
    run_pass(pass, pass > 0 ? d.free_unknown[pass - 1] : -1, -1, nullptr);
  }

  // G u = target − base response.
  d.gain.resize(unknowns, unknowns);
  d.rhs.resize(unknowns);
  for (int r = 0; r < conditions; ++r) {
    const double target = r < d.num_tip ? a[d.tip_target[r]] : 0.0;
    d.rhs[r] = target - d.pass_condition(r, 0);
    for (int j = 0; j < unknowns; ++j) d.gain(r, j) = d.pass_condition(r, j + 1);
  }
  d.solution.resize(unknowns);
  if (unknowns > 0) {
    d.lu.Compute(d.gain);
    // Singular to working precision where |det G| is that small against the product of its
    // rows' lengths (the Hadamard ratio; 1 for orthogonal rows): a structural singularity
    // leaves a ratio near the rounding error rather than exactly 0.
    double rows = 1.0;
    for (int r = 0; r < unknowns; ++r) rows *= d.gain.row(r).norm();
    const double det = d.lu.determinant();
    if (!std::isfinite(det) || !(std::abs(det) > kSingularRatio * rows)) {
      return d.status = RecursiveStatus::kSingular;
    }
    d.lu.Solve(d.rhs, d.solution);
  }
  // The coupling measure |det G| / Π_r n_r, n_r the length of condition r's response to a
  // unit torque on every free joint (what a fully actuated arm could do), obtained by
  // reciprocity from one pass each: the free joints' q̈ under a unit tip force along the
  // coordinate (M_ff⁻¹ is symmetric), or under a unit acceleration of the controlled passive
  // joint (∂τ_p/∂τ_f = −(∂q̈_f/∂α_p)ᵀ). G's rows are parts of those responses, so the
  // measure is in [0, 1] (Hadamard), 0 exactly at a singularity, and independent of units.
  d.coupling_measure = unknowns == 0 ? 1.0 : std::abs(d.lu.determinant());
  for (int r = 0; r < conditions && d.measure; ++r) {
    const int column = unknowns + 1 + r;
    if (r < d.num_tip) {
      const int row = d.tip_rows[r];
      Spatial force{1.0, 0.0, 0.0};  // the tip angle: a unit moment
      if (row < 2) {
        // A unit base-frame force along x or y at the tip, in the last link's frame, about
        // its joint: (L F'_y, F'_x, F'_y).
        const double fx = row == 0 ? d.abs_c : d.abs_s, fy = row == 0 ? -d.abs_s : d.abs_c;
        force = Spatial{Ltip * fy, fx, fy};
      }
      run_pass(column, -1, -1, &force);
    } else {
      run_pass(column, -1, passive_conditions[r - d.num_tip], nullptr);
    }
    double length = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!(d.prescribed & (JointMask{1} << i)))
        length += d.pass_qdd(i, column) * d.pass_qdd(i, column);
    }
    d.coupling_measure /= std::sqrt(length);
  }
  if (!d.measure) d.coupling_measure = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < n; ++i) {
    double qdd = d.pass_qdd(i, 0), tau = d.pass_tau(i, 0);
    for (int j = 0; j < unknowns; ++j) {
      qdd += d.solution[j] * d.pass_qdd(i, j + 1);
      tau += d.solution[j] * d.pass_tau(i, j + 1);
    }
    d.qdd[i] = qdd;
    d.tau[i] = model.is_active(i) || (held & (JointMask{1} << i)) ? tau : 0.0;
  }
  return d.status = RecursiveStatus::kOk;
}

RecursiveStatus SolveOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& q,
                                        const Eigen::Ref<const Vector>& qd,
                                        const Eigen::Ref<const Vector>& a, JointMask held,
                                        RecursiveOperationalData* data) {
  const RecursiveStatus prepared = PrepareOperationalTorques(model, q, qd, held, data);
  return prepared == RecursiveStatus::kOk ? FinishOperationalTorques(model, a, data) : prepared;
}

}  // namespace passivearm
