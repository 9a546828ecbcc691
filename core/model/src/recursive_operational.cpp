#include "passivearm/model/recursive_operational.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "passivearm/model/error.hpp"
#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/two_link_dynamics.hpp"

namespace passivearm {
namespace {

using planar::CrossForce;
using planar::ForceToParent;
using planar::Inertia;
using planar::MotionToChild;
using planar::Spatial;
constexpr double kSingularRatio = 1e-12;

// The tip's classical acceleration in the base frame from the last link's spatial
// acceleration `acc`: a_o + ω × v_o at the last joint, plus α × r − ω² r to the tip, rotated by
// the last link's absolute angle. With `velocity` (the base pass) the velocity terms count;
// without (unit passes) they do not.
void TipAcceleration(const RecursiveOperationalData& d, double Ltip, const Spatial& acc,
                     const Spatial* velocity, double* ax_out, double* ay_out) {
  double ax = acc.x, ay = acc.y + acc.w * Ltip;
  if (velocity) {
    ax -= velocity->w * velocity->y + velocity->w * velocity->w * Ltip;
    ay += velocity->w * velocity->x;
  }
  *ax_out = d.abs_c * ax - d.abs_s * ay;
  *ay_out = d.abs_s * ax + d.abs_c * ay;
}

// Column `column` of the conditions from the tip's acceleration and the passes' torques.
void WriteConditions(RecursiveOperationalData& d, int column, double ax, double ay, double spin) {
  const double tip[3] = {ax, ay, spin};
  for (int r = 0; r < d.num_tip; ++r) d.pass_condition(r, column) = tip[d.tip_rows[r]];
  for (int r = 0; r < d.num_passive_conditions; ++r)
    d.pass_condition(d.num_tip + r, column) = d.pass_tau(d.passive_conditions[r], column);
}

// The input of a pass without velocities or gravity: torques (n entries, nullptr for none) or
// a unit torque on `torque_joint`, a unit acceleration of `accel_joint` (−1 for none) or a
// force at the tip, and nothing else. (No default member values: an array of them is then not
// zeroed per call.)
struct UnitInput {
  const double* torque;
  int torque_joint, accel_joint;
  Spatial tip_force;

  double TorqueOn(int i) const { return torque ? torque[i] : i == torque_joint ? 1.0 : 0.0; }
};

// One link of each pass, inward (the force `carry` from the child in, the link's out) and
// outward (the parent's acceleration `carry` in, the link's out). Pass 0, the base, has the
// velocities, gravity (the base accelerating by −g), friction and the prescribed
// accelerations `a`; the unit passes have only their input.
inline void BaseInward(int i, const Eigen::Ref<const Vector>& a, Spatial& carry,
                       RecursiveOperationalData& d) {
  Spatial pa = d.velocity_bias[i] + carry;
  d.bias[i] = pa;
  if (d.prescribed & (JointMask{1} << i)) {
    const int k = d.joint_target[i];
    Spatial acc = d.coriolis[i];
    acc.w += k >= 0 ? a[k] : 0.0;
    pa = pa + d.articulated[i] * acc;
  } else {
    d.u[i] = -d.friction[i] - pa.w;
    pa = pa + d.reduced[i] * d.coriolis[i] + (d.u[i] * d.inverse_D[i]) * d.U[i];
  }
  if (i > 0) carry = ForceToParent(d.c[i], d.s[i], d.parent_length[i], pa);
}

inline void BaseOutward(int i, const Eigen::Ref<const Vector>& a, Spatial& carry, double& spin,
                        RecursiveOperationalData& d) {
  Spatial acc = MotionToChild(d.c[i], d.s[i], d.parent_length[i], carry) + d.coriolis[i];
  double qdd;
  if (d.prescribed & (JointMask{1} << i)) {
    const int k = d.joint_target[i];
    qdd = k >= 0 ? a[k] : 0.0;
    acc.w += qdd;
    const Spatial f = d.articulated[i] * acc + d.bias[i];
    d.pass_tau(i, 0) = f.w + d.rotor[i] * qdd + d.friction[i];
  } else {
    qdd = (d.u[i] - planar::Dot(d.U[i], acc)) * d.inverse_D[i];
    acc.w += qdd;
    d.pass_tau(i, 0) = 0.0;
  }
  d.pass_qdd(i, 0) = qdd;
  spin += qdd;
  carry = acc;
}

inline void UnitInward(int i, int slot, const UnitInput& in, Spatial& carry,
                       RecursiveOperationalData& d) {
  Spatial pa = carry;
  d.unit_bias[i][slot] = pa;
  if (d.prescribed & (JointMask{1} << i)) {
    if (i == in.accel_joint) pa = pa + planar::Column0(d.articulated[i]);
  } else {
    const double u = in.TorqueOn(i) - pa.w;
    d.unit_u[i][slot] = u;
    pa = pa + (u * d.inverse_D[i]) * d.U[i];
  }
  if (i > 0) carry = ForceToParent(d.c[i], d.s[i], d.parent_length[i], pa);
}

inline void UnitOutward(int i, int slot, int column, const UnitInput& in, Spatial& carry,
                        double& spin, RecursiveOperationalData& d) {
  Spatial acc = MotionToChild(d.c[i], d.s[i], d.parent_length[i], carry);
  double qdd;
  if (d.prescribed & (JointMask{1} << i)) {
    qdd = i == in.accel_joint ? 1.0 : 0.0;
    acc.w += qdd;
    const Spatial f = d.articulated[i] * acc + d.unit_bias[i][slot];
    d.pass_tau(i, column) = f.w + d.rotor[i] * qdd;
  } else {
    qdd = (d.unit_u[i][slot] - planar::Dot(d.U[i], acc)) * d.inverse_D[i];
    acc.w += qdd;
    d.pass_tau(i, column) = in.TorqueOn(i);
  }
  d.pass_qdd(i, column) = qdd;
  spin += qdd;
  carry = acc;
}

// C unit passes, columns column .. column + C − 1, and with kBase the base pass (column 0), side
// by side: each pass is one long chain of dependent operations, and interleaved the processor
// overlaps them. Without the base, no input acts beyond joint `last`, so the links past it
// carry no bias.
template <int C, bool kBase>
void RunPasses(const Model& model, const Eigen::Ref<const Vector>& a, int column, int last,
               const UnitInput* in, RecursiveOperationalData& d) {
  static_assert(C >= 0 && C <= RecursiveOperationalData::kMaxInterleaved);
  const int n = model.dof();
  if (kBase) last = n - 1;
  for (int i = last + 1; i < n; ++i) {
    for (int c = 0; c < C; ++c) {
      d.unit_bias[i][c] = Spatial{};
      d.unit_u[i][c] = 0.0;
    }
  }
  const Vector2& g = model.gravity();
  Spatial base{};
  Spatial carry[C > 0 ? C : 1];
  double spin[C > 0 ? C : 1], base_spin = 0.0;
  for (int c = 0; c < C; ++c) carry[c] = Spatial{} - in[c].tip_force;
  for (int i = last; i >= 0; --i) {
    if (kBase) BaseInward(i, a, base, d);
    for (int c = 0; c < C; ++c) UnitInward(i, c, in[c], carry[c], d);
  }
  base = Spatial{0.0, -g.x(), -g.y()};
  for (int c = 0; c < C; ++c) {
    carry[c] = Spatial{};
    spin[c] = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    if (kBase) BaseOutward(i, a, base, base_spin, d);
    for (int c = 0; c < C; ++c) UnitOutward(i, c, column + c, in[c], carry[c], spin[c], d);
  }
  const double Ltip = model.length(n - 1);
  double ax, ay;
  if (kBase) {
    // The tip's true acceleration is g more than the recursion's.
    TipAcceleration(d, Ltip, base, &d.velocity[n - 1], &ax, &ay);
    WriteConditions(d, 0, ax + g.x(), ay + g.y(), base_spin);
  }
  for (int c = 0; c < C; ++c) {
    TipAcceleration(d, Ltip, carry[c], nullptr, &ax, &ay);
    WriteConditions(d, column + c, ax, ay, spin[c]);
  }
}

// The base pass and `count` unit passes (columns 1 .. count), the base with the first ones.
void RunAllPasses(const Model& model, const Eigen::Ref<const Vector>& a, int count,
                  const UnitInput* in, RecursiveOperationalData& d) {
  const int n = model.dof();
  switch (std::min(count, 3)) {
    case 0:
      RunPasses<0, true>(model, a, 1, n - 1, in, d);
      return;
    case 1:
      RunPasses<1, true>(model, a, 1, n - 1, in, d);
      break;
    case 2:
      RunPasses<2, true>(model, a, 1, n - 1, in, d);
      break;
    default:
      RunPasses<3, true>(model, a, 1, n - 1, in, d);
      break;
  }
  for (int r = 3; r < count;) {
    const int left = count - r;
    if (left >= 3) {
      RunPasses<3, false>(model, a, r + 1, n - 1, in + r, d);
      r += 3;
    } else if (left == 2) {
      RunPasses<2, false>(model, a, r + 1, n - 1, in + r, d);
      r += 2;
    } else {
      RunPasses<1, false>(model, a, r + 1, n - 1, in + r, d);
      r += 1;
    }
  }
}

// The closed form at n = 2. Preparation: the tip's value, rate, Jacobian rows and J̇q̇ for
// x = L1 c1 + L2 c12, y = L1 s1 + L2 s12 and the angle q1 + q2, and M and b = h + g + friction
// (two_link_dynamics.hpp).
void PrepareTwoLinks(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd, RecursiveOperationalData& d) {
  FastSinCos(q[0], &d.s[0], &d.c[0]);
  FastSinCos(q[1], &d.s[1], &d.c[1]);
  const double s1 = d.s[0], c1 = d.c[0], s2 = d.s[1], c2 = d.c[1];
  const double c12 = c1 * c2 - s1 * s2, s12 = s1 * c2 + c1 * s2;
  d.abs_c = c12;
  d.abs_s = s12;
  const double L1 = model.length(0), L2 = model.length(1);
  const double w1 = qd[0], w12 = qd[0] + qd[1];
  double(&J)[3][2] = d.two_jacobian;
  J[0][0] = -(L1 * s1 + L2 * s12);
  J[0][1] = -L2 * s12;
  J[1][0] = L1 * c1 + L2 * c12;
  J[1][1] = L2 * c12;
  J[2][0] = J[2][1] = 1.0;
  d.two_drift[0] = -(L1 * c1 * w1 * w1 + L2 * c12 * w12 * w12);
  d.two_drift[1] = -(L1 * s1 * w1 * w1 + L2 * s12 * w12 * w12);
  d.two_drift[2] = 0.0;
  const double tip_value[3] = {L1 * c1 + L2 * c12, L1 * s1 + L2 * s12, q[0] + q[1]};
  for (int r = 0; r < d.num_tip; ++r) {
    const int row = d.tip_rows[r];
    d.value[d.tip_target[r]] = tip_value[row];
    d.rate[d.tip_target[r]] = J[row][0] * qd[0] + J[row][1] * qd[1];
  }
  for (int i = 0; i < 2; ++i) {
    if (d.joint_target[i] >= 0) {
      d.value[d.joint_target[i]] = q[i];
      d.rate[d.joint_target[i]] = qd[i];
    }
  }
  TwoLinkInertiaAndFullBias(model, model.has_gravity(), s1, c1, s2, c2, qd.data(), d.two_m,
                            d.two_b);
}

// The closed form's solve: the free joints F (neither held nor with a controlled angle) obey
// M_FF q̈_F = τ_F − b_F − M_FP q̈_P; each condition r (a tip coordinate's row c_r = J_r, or a
// controlled passive joint's torque, c_r = M_p) responds to torques on F by w_r = c_rF M_FF⁻¹,
// so G = w at the unknown torques, and n_r = ‖w_r‖ (the recursion's measure, by reciprocity).
RecursiveStatus FinishTwoLinks(const Model& model, const Eigen::Ref<const Vector>& a,
                               RecursiveOperationalData& d) {
  const double* M = d.two_m;
  const auto m = [M](int i, int j) { return M[i + j]; };  // m11, m12 = m21, m22
  double qdd[2] = {0.0, 0.0};
  int free_joints[2], nf = 0, slot[2] = {-1, -1};  // slot: joint -> index in free_joints
  for (int i = 0; i < 2; ++i) {
    if (d.prescribed & (JointMask{1} << i)) {
      const int k = d.joint_target[i];
      qdd[i] = k >= 0 ? a[k] : 0.0;
    } else {
      slot[i] = nf;
      free_joints[nf++] = i;
    }
  }
  double inv[2][2] = {};  // M_FF⁻¹
  if (nf == 1) {
    inv[0][0] = 1.0 / m(free_joints[0], free_joints[0]);
  } else if (nf == 2) {
    const double det = M[0] * M[2] - M[1] * M[1];
    inv[0][0] = M[2] / det;
    inv[0][1] = inv[1][0] = -M[1] / det;
    inv[1][1] = M[0] / det;
  }
  double force[2] = {};
  for (int f = 0; f < nf; ++f) {
    const int i = free_joints[f];
    force[f] = -d.two_b[i];
    for (int j = 0; j < 2; ++j) {
      if (slot[j] < 0) force[f] -= m(i, j) * qdd[j];
    }
  }
  for (int f = 0; f < nf; ++f) {
    double x = 0.0;
    for (int g = 0; g < nf; ++g) x += inv[f][g] * force[g];
    qdd[free_joints[f]] = x;
  }
  const int k = d.conditions;
  double w[2][2] = {};
  d.gain.resize(k, k);
  d.rhs.resize(k);
  d.solution.resize(k);
  for (int r = 0; r < k; ++r) {
    double c[2], offset, target = 0.0;
    if (r < d.num_tip) {
      const int row = d.tip_rows[r];
      c[0] = d.two_jacobian[row][0];
      c[1] = d.two_jacobian[row][1];
      offset = d.two_drift[row];
      target = a[d.tip_target[r]];
    } else {
      const int p = d.passive_conditions[r - d.num_tip];
      c[0] = m(p, 0);
      c[1] = m(p, 1);
      offset = d.two_b[p];
    }
    d.rhs[r] = target - (c[0] * qdd[0] + c[1] * qdd[1] + offset);
    for (int g = 0; g < nf; ++g) {
      for (int f = 0; f < nf; ++f) w[r][g] += c[free_joints[f]] * inv[f][g];
    }
    for (int j = 0; j < k; ++j) d.gain(r, j) = w[r][slot[d.free_unknown[j]]];
  }
  const double det = k == 0   ? 1.0
                     : k == 1 ? d.gain(0, 0)
                              : d.gain(0, 0) * d.gain(1, 1) - d.gain(0, 1) * d.gain(1, 0);
  d.gain_determinant = det;
  double u[2] = {};  // the unknown torques, by slot
  if (k > 0) {
    double rows = 1.0;
    for (int r = 0; r < k; ++r) rows *= d.gain.row(r).norm();
    if (!std::isfinite(det) || !(std::abs(det) > kSingularRatio * rows)) {
      return d.status = RecursiveStatus::kSingular;
    }
    if (k == 1) {
      d.solution[0] = d.rhs[0] / det;
    } else {
      d.solution[0] = (d.rhs[0] * d.gain(1, 1) - d.gain(0, 1) * d.rhs[1]) / det;
      d.solution[1] = (d.gain(0, 0) * d.rhs[1] - d.gain(1, 0) * d.rhs[0]) / det;
    }
    for (int j = 0; j < k; ++j) u[slot[d.free_unknown[j]]] = d.solution[j];
  }
  if (d.measure) {
    double measure = std::abs(det);
    for (int r = 0; r < k; ++r) measure /= std::sqrt(w[r][0] * w[r][0] + w[r][1] * w[r][1]);
    d.coupling_measure = measure;
  } else {
    d.coupling_measure = std::numeric_limits<double>::quiet_NaN();
  }
  for (int f = 0; f < nf; ++f) {
    for (int g = 0; g < nf; ++g) qdd[free_joints[f]] += inv[f][g] * u[g];
  }
  for (int i = 0; i < 2; ++i) {
    d.qdd[i] = qdd[i];
    // A free joint's torque is its input (u, or 0 on a free passive one); a prescribed one's
    // is what its motion takes, (M q̈ + b)_i: the law's, or the brake's holding torque.
    const double tau = slot[i] >= 0 ? u[slot[i]] : m(i, 0) * qdd[0] + m(i, 1) * qdd[1] + d.two_b[i];
    d.tau[i] = model.is_active(i) || (d.held & (JointMask{1} << i)) ? tau : 0.0;
  }
  return d.status = RecursiveStatus::kOk;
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
  if (n == 2 && d.closed_form) {
    PrepareTwoLinks(model, q, qd, d);
    d.prepared = true;
    return d.status = RecursiveStatus::kOk;
  }

  // Outward: link inertias, velocities and the velocity-product terms; the absolute angle's
  // sine and cosine by angle addition, and with them the tip's position.
  for (int i = 0; i < n; ++i) FastSinCos(q[i], &d.s[i], &d.c[i]);
  double abs_c = 1.0, abs_s = 0.0, angle = 0.0, rate = 0.0, tip_x = 0.0, tip_y = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ci = abs_c * d.c[i] - abs_s * d.s[i];
    abs_s = abs_s * d.c[i] + abs_c * d.s[i];
    abs_c = ci;
    angle += q[i];
    rate += qd[i];
    tip_x += model.length(i) * abs_c;
    tip_y += model.length(i) * abs_s;
    d.parent_length[i] = i > 0 ? model.length(i - 1) : 0.0;
    d.rotor[i] = theta[StandardIndex(i, StandardParam::kRotor)];
    const int o = StandardIndex(i, StandardParam::kMass);
    const double m = theta[o], hx = theta[o + 1], hy = theta[o + 2], I = theta[o + 3];
    d.inertia[i] = planar::LinkInertia(m, hx, hy, I);
    Spatial v =
        i > 0 ? MotionToChild(d.c[i], d.s[i], d.parent_length[i], d.velocity[i - 1]) : Spatial{};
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
  Inertia child;  // what link i + 1 passes on, in link i's frame
  for (int i = n - 1; i >= 0; --i) {
    Inertia Ia = i == n - 1 ? d.inertia[i] : d.inertia[i] + child;
    d.articulated[i] = Ia;
    if (!(d.prescribed & (JointMask{1} << i))) {
      d.U[i] = planar::Column0(Ia);
      d.D[i] = d.U[i].w + d.rotor[i];
      d.inverse_D[i] = 1.0 / d.D[i];  // once: every pass divides by D
      Ia = planar::MinusOuter(Ia, d.U[i], d.inverse_D[i]);
    }
    d.reduced[i] = Ia;
    if (i > 0) child = planar::InertiaToParent(d.c[i], d.s[i], d.parent_length[i], Ia);
  }
  d.prepared = true;
  return d.status = RecursiveStatus::kOk;
}

RecursiveStatus FinishOperationalTorques(const Model& model, const Eigen::Ref<const Vector>& a,
                                         RecursiveOperationalData* data) {
  RecursiveOperationalData& d = *data;
  PASSIVEARM_CHECK(d.prepared);
  const int n = model.dof();
  if (n == 2 && d.closed_form) return FinishTwoLinks(model, a, d);
  const int unknowns = d.unknowns, conditions = d.conditions;
  const JointMask held = d.held;

  // Pass 0 has the velocities, gravity and a; the response to the unknown torques u takes k
  // more. With the coupling measure: one pass per condition r with a unit tip force (or moment)
  // along it or a unit acceleration of its controlled passive joint, which gives G by
  // reciprocity (below), then one pass with the solved u. Without: one pass per unknown with a
  // unit torque on it, which gives G directly and the answer by superposition.
  UnitInput in[RecursiveOperationalData::kMaxUnknowns];
  const int final_column = conditions + 1;
  if (d.measure) {
    for (int r = 0; r < conditions; ++r) {
      in[r] = UnitInput{nullptr, -1, -1, {}};
      if (r >= d.num_tip) {
        in[r].accel_joint = d.passive_conditions[r - d.num_tip];
      } else if (d.tip_rows[r] == 2) {
        in[r].tip_force = Spatial{1.0, 0.0, 0.0};  // a unit moment
      } else {
        // A unit base-frame force along x or y at the tip, in the last link's frame, about
        // its joint: (L F'_y, F'_x, F'_y).
        const int row = d.tip_rows[r];
        const double fx = row == 0 ? d.abs_c : d.abs_s, fy = row == 0 ? -d.abs_s : d.abs_c;
        in[r].tip_force = Spatial{model.length(n - 1) * fy, fx, fy};
      }
    }
    RunAllPasses(model, a, conditions, in, d);
  } else {
    for (int j = 0; j < unknowns; ++j) in[j] = UnitInput{nullptr, d.free_unknown[j], -1, {}};
    RunAllPasses(model, a, unknowns, in, d);
  }

  // G u = target − base response. By reciprocity (M_ff⁻¹ is symmetric for the free joints f
  // with the prescribed ones held), a tip coordinate's response to a unit torque on joint j is
  // q̈_j under a unit tip force along it, and a controlled passive joint's torque response is
  // ∂τ_p/∂τ_j = −∂q̈_j/∂α_p.
  d.gain.resize(unknowns, unknowns);
  d.rhs.resize(unknowns);
  for (int r = 0; r < conditions; ++r) {
    const double target = r < d.num_tip ? a[d.tip_target[r]] : 0.0;
    d.rhs[r] = target - d.pass_condition(r, 0);
    const double sign = r < d.num_tip ? 1.0 : -1.0;
    for (int j = 0; j < unknowns; ++j) {
      d.gain(r, j) =
          d.measure ? sign * d.pass_qdd(d.free_unknown[j], r + 1) : d.pass_condition(r, j + 1);
    }
  }
  d.solution.resize(unknowns);
  d.gain_determinant = 1.0;
  if (unknowns > 0) {
    d.lu.Compute(d.gain);
    // Singular to working precision where |det G| is that small against the product of its
    // rows' lengths (the Hadamard ratio; 1 for orthogonal rows): a structural singularity
    // leaves a ratio near the rounding error rather than exactly 0.
    double rows = 1.0;
    for (int r = 0; r < unknowns; ++r) rows *= d.gain.row(r).norm();
    const double det = d.lu.determinant();
    d.gain_determinant = det;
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
    const int column = r + 1;
    double length = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!(d.prescribed & (JointMask{1} << i)))
        length += d.pass_qdd(i, column) * d.pass_qdd(i, column);
    }
    d.coupling_measure /= std::sqrt(length);
  }
  if (!d.measure) d.coupling_measure = std::numeric_limits<double>::quiet_NaN();
  if (d.measure && unknowns > 0) {
    int last = 0;
    for (int j = 0; j < unknowns; ++j) {
      d.unit_torque[d.free_unknown[j]] = d.solution[j];
      last = std::max(last, d.free_unknown[j]);
    }
    const UnitInput solved{d.unit_torque, -1, -1, {}};
    RunPasses<1, false>(model, a, final_column, last, &solved, d);
    for (int j = 0; j < unknowns; ++j) d.unit_torque[d.free_unknown[j]] = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    double qdd = d.pass_qdd(i, 0), tau = d.pass_tau(i, 0);
    if (d.measure) {
      if (unknowns > 0) {
        qdd += d.pass_qdd(i, final_column);
        tau += d.pass_tau(i, final_column);
      }
    } else {
      for (int j = 0; j < unknowns; ++j) {
        qdd += d.solution[j] * d.pass_qdd(i, j + 1);
        tau += d.solution[j] * d.pass_tau(i, j + 1);
      }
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
