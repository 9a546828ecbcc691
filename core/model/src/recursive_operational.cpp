#include "passivearm/model/recursive_operational.hpp"

#include <cmath>
#include <limits>

#include "passivearm/model/error.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {
namespace {

using Vector3 = RecursiveOperationalData::Vector3;
constexpr double kSingularRatio = 1e-12;
using Matrix3 = RecursiveOperationalData::Matrix3;

// Planar spatial vectors (ω, v_x, v_y) in a link frame whose origin is the link's joint.
// X_i maps the parent's motion to link i's: ω' = ω, v' = R(q_i)ᵀ (v + ω × r), r = (L, 0) the
// joint's position in the parent frame (ω × r = (0, ω L)). Its transpose maps link i's forces
// to the parent's.
Vector3 MotionToChild(double c, double s, double L, const Vector3& m) {
  const double vx = m[1], vy = m[2] + m[0] * L;
  return Vector3(m[0], c * vx + s * vy, -s * vx + c * vy);
}

Vector3 ForceToParent(double c, double s, double L, const Vector3& f) {
  const double fx = c * f[1] - s * f[2], fy = s * f[1] + c * f[2];
  return Vector3(f[0] + L * fy, fx, fy);
}

// Xᵀ I X for the same transform and a symmetric I: X = diag(1, Rᵀ) B with B = [1 0; r⊥ 1],
// r⊥ = (0, L), so rotate the linear block and the coupling column by R, then shift by r⊥:
// about 30 flops instead of two 3 x 3 products.
void AddInertiaToParent(double c, double s, double L, const Matrix3& I, Matrix3& parent) {
  const double a01 = c * I(0, 1) - s * I(0, 2), a02 = s * I(0, 1) + c * I(0, 2);
  const double cc = c * c, ss = s * s, cs = c * s;
  const double a11 = cc * I(1, 1) - 2.0 * cs * I(1, 2) + ss * I(2, 2);
  const double a22 = ss * I(1, 1) + 2.0 * cs * I(1, 2) + cc * I(2, 2);
  const double a12 = cs * (I(1, 1) - I(2, 2)) + (cc - ss) * I(1, 2);
  const double b01 = a01 + L * a12, b02 = a02 + L * a22;
  parent(0, 0) += I(0, 0) + 2.0 * L * a02 + L * L * a22;
  parent(0, 1) += b01;
  parent(1, 0) += b01;
  parent(0, 2) += b02;
  parent(2, 0) += b02;
  parent(1, 1) += a11;
  parent(1, 2) += a12;
  parent(2, 1) += a12;
  parent(2, 2) += a22;
}

// v ×* f and v ×_m (s q̇), s = (1, 0, 0).
Vector3 CrossForce(const Vector3& v, const Vector3& f) {
  return Vector3(v[1] * f[2] - v[2] * f[1], -v[0] * f[2], v[0] * f[1]);
}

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
  rhs.setZero(n);
  solution.setZero(n);
}

RecursiveStatus SolveOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& q,
                                        const Eigen::Ref<const Vector>& qd,
                                        const Eigen::Ref<const Vector>& a, JointMask held,
                                        RecursiveOperationalData* data) {
  RecursiveOperationalData& d = *data;
  const int n = model.dof();
  const auto& theta = model.theta();
  const double vs = model.coulomb_smoothing_velocity();

  // Which joints are prescribed, which carry an unknown torque, which conditions remain.
  d.prescribed = held;
  int unknowns = 0, conditions = d.num_tip;
  int passive_conditions[kMaxJoints], num_passive_conditions = 0;
  for (int i = 0; i < n; ++i) {
    const JointMask bit = JointMask{1} << i;
    if (d.joint_target[i] >= 0) {
      if (held & bit) return d.status = RecursiveStatus::kOverconstrained;
      d.prescribed |= bit;
      if (!model.is_active(i)) passive_conditions[num_passive_conditions++] = i;
    } else if (model.is_active(i) && !(held & bit)) {
      d.free_unknown[unknowns++] = i;
    }
  }
  conditions += num_passive_conditions;
  if (conditions != unknowns) return d.status = RecursiveStatus::kOverconstrained;
  d.unknowns = unknowns;

  // Outward: link inertias, velocities and the velocity-product terms.
  double angle = 0.0;
  for (int i = 0; i < n; ++i) {
    d.c[i] = std::cos(q[i]);
    d.s[i] = std::sin(q[i]);
    angle += q[i];
    const int o = StandardIndex(i, StandardParam::kMass);
    const double m = theta[o], hx = theta[o + 1], hy = theta[o + 2], I = theta[o + 3];
    d.inertia[i] << I, -hy, hx, -hy, m, 0.0, hx, 0.0, m;
    const double L = i > 0 ? model.length(i - 1) : 0.0;
    Vector3 v = i > 0 ? MotionToChild(d.c[i], d.s[i], L, d.velocity[i - 1]) : Vector3::Zero();
    v[0] += qd[i];
    d.velocity[i] = v;
    d.coriolis[i] = Vector3(0.0, v[2] * qd[i], -v[1] * qd[i]);
    const double coulomb = theta[StandardIndex(i, StandardParam::kCoulomb)];
    d.friction[i] =
        theta[StandardIndex(i, StandardParam::kViscous)] * qd[i] +
        (coulomb != 0.0 ? coulomb * CoulombFactor(model.coulomb_shape(), qd[i] / vs) : 0.0);
  }
  d.abs_c = std::cos(angle);
  d.abs_s = std::sin(angle);

  // Inward, inertia only (shared by every pass): articulated inertias IA, U = IA s,
  // D = sᵀ IA s + J_M, and the inertia a free joint passes on, IA − U Uᵀ / D.
  for (int i = n - 1; i >= 0; --i) d.articulated[i] = d.inertia[i];
  for (int i = n - 1; i >= 0; --i) {
    Matrix3& Ia = d.reduced[i];
    Ia = d.articulated[i];
    if (!(d.prescribed & (JointMask{1} << i))) {
      d.U[i] = Ia.col(0);
      d.D[i] = d.U[i][0] + theta[StandardIndex(i, StandardParam::kRotor)];
      Ia.noalias() -= d.U[i] * (d.U[i].transpose() / d.D[i]);
    }
    if (i > 0) AddInertiaToParent(d.c[i], d.s[i], model.length(i - 1), Ia, d.articulated[i - 1]);
  }

  // One pass per column: 0 with velocities, gravity, friction and the prescribed
  // accelerations; j + 1 with unit torque on unknown j and nothing else; and, for the coupling
  // measure, one per condition with a unit tip force (or moment) or a unit acceleration of a
  // controlled passive joint, nothing else.
  const double Ltip = model.length(n - 1);
  const Vector2& g = model.gravity();
  auto run_pass = [&](int column, int torque_joint, int accel_joint, const Vector3* tip_force) {
    const bool base = column == 0;
    for (int i = 0; i < n; ++i) {
      d.bias[i] = base ? CrossForce(d.velocity[i], d.inertia[i] * d.velocity[i]) : Vector3::Zero();
    }
    if (tip_force) d.bias[n - 1] -= *tip_force;
    // A unit torque or acceleration on joint j leaves every link beyond it without bias.
    const int first = torque_joint >= 0 ? torque_joint : accel_joint >= 0 ? accel_joint : n - 1;
    for (int i = first; i >= 0; --i) {
      const JointMask bit = JointMask{1} << i;
      Vector3 pa = d.bias[i];
      if (d.prescribed & bit) {
        const int k = d.joint_target[i];
        const double alpha = base && k >= 0 ? a[k] : (i == accel_joint ? 1.0 : 0.0);
        Vector3 acc = base ? d.coriolis[i] : Vector3::Zero();
        acc[0] += alpha;
        pa += d.articulated[i] * acc;
      } else {
        const double torque = i == torque_joint ? 1.0 : 0.0;
        d.u[i] = torque - (base ? d.friction[i] : 0.0) - pa[0];
        if (base) pa.noalias() += d.reduced[i] * d.coriolis[i];
        pa += d.U[i] * (d.u[i] / d.D[i]);
      }
      if (i > 0) d.bias[i - 1] += ForceToParent(d.c[i], d.s[i], model.length(i - 1), pa);
    }
    for (int i = first + 1; i < n; ++i) d.u[i] = 0.0;
    // Outward: accelerations, free joints' q̈, prescribed joints' torques.
    Vector3 parent = base ? Vector3(0.0, -g.x(), -g.y()) : Vector3::Zero();
    for (int i = 0; i < n; ++i) {
      const JointMask bit = JointMask{1} << i;
      Vector3 acc = i > 0 ? MotionToChild(d.c[i], d.s[i], model.length(i - 1), parent)
                          : MotionToChild(d.c[i], d.s[i], 0.0, parent);
      if (base) acc += d.coriolis[i];
      double qdd;
      if (d.prescribed & bit) {
        const int k = d.joint_target[i];
        qdd = base && k >= 0 ? a[k] : (i == accel_joint ? 1.0 : 0.0);
        acc[0] += qdd;
        const Vector3 f = d.articulated[i] * acc + d.bias[i];
        d.pass_tau(i, column) = f[0] + theta[StandardIndex(i, StandardParam::kRotor)] * qdd +
                                (base ? d.friction[i] : 0.0);
      } else {
        qdd = (d.u[i] - d.U[i].dot(acc)) / d.D[i];
        acc[0] += qdd;
        d.pass_tau(i, column) = i == torque_joint ? 1.0 : 0.0;
      }
      d.pass_qdd(i, column) = qdd;
      d.accel[i] = acc;
      parent = acc;
    }
    // The tip's classical acceleration in the base frame: a_o + ω × v_o at the last joint,
    // plus α × r − ω² r to the tip, rotated by the last link's absolute angle.
    const Vector3& v = d.velocity[n - 1];
    const Vector3& acc = d.accel[n - 1];
    double ax = acc[1] - (base ? v[0] * v[2] + v[0] * v[0] * Ltip : 0.0);
    double ay = acc[2] + acc[0] * Ltip + (base ? v[0] * v[1] : 0.0);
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
      Vector3 force(1.0, 0.0, 0.0);  // the tip angle: a unit moment
      if (row < 2) {
        // A unit base-frame force along x or y at the tip, in the last link's frame, about
        // its joint: (L F'_y, F'_x, F'_y).
        const double fx = row == 0 ? d.abs_c : d.abs_s, fy = row == 0 ? -d.abs_s : d.abs_c;
        force = Vector3(Ltip * fy, fx, fy);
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

}  // namespace passivearm
