#include "passivearm/model/dynamics.hpp"

#include <cmath>

#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/link_states.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/planar_spatial.hpp"
#include "passivearm/model/small_lu.hpp"

namespace passivearm {
namespace {

struct LinkInertia {
  double m, mx, my, I;
};

LinkInertia LinkOf(const Model& model, int i) {
  const ParamVector& t = model.theta();
  return {t[StandardIndex(i, StandardParam::kMass)], t[StandardIndex(i, StandardParam::kMomentX)],
          t[StandardIndex(i, StandardParam::kMomentY)],
          t[StandardIndex(i, StandardParam::kInertia)]};
}

// Newton-Euler backward pass from a forward pass `s` (which fixes q, q̇, q̈ and gravity).
void NewtonEulerBackward(const Model& model, const LinkStates& s,
                         const Eigen::Ref<const Vector>& qdd, bool rotor, Vector& tau) {
  const int n = model.dof();
  tau.resize(n);
  Vector2 f = Vector2::Zero();  // force that link i exerts on link i+1
  double moment = 0.0;          // moment about joint i+1 that link i exerts on link i+1
  for (int i = n - 1; i >= 0; --i) {
    const LinkInertia li = LinkOf(model, i);
    const Vector2 e(s.cos_angle[i], s.sin_angle[i]), e_perp(-s.sin_angle[i], s.cos_angle[i]);
    const Vector2 h = li.mx * e + li.my * e_perp;  // first moment about joint i, world frame
    const Vector2 h_perp(-h.y(), h.x());
    const Vector2 a = s.origin_accel.col(i);
    const double w = s.rate[i], al = s.accel[i];
    const Vector2 F = li.m * a + al * h_perp - w * w * h;
    const double N = li.I * al + Cross2(h, a);
    const Vector2 d = s.origin.col(i + 1) - s.origin.col(i);
    moment = N + moment + Cross2(d, f);
    f = F + f;
    tau[i] = moment;
  }
  if (rotor) {
    for (int i = 0; i < n; ++i) {
      tau[i] += model.theta()[StandardIndex(i, StandardParam::kRotor)] * qdd[i];
    }
  }
}

void NewtonEuler(const Model& model, const Eigen::Ref<const Vector>& q,
                 const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
                 bool gravity, bool rotor, Vector& tau) {
  LinkStates s;
  ComputeLinkStates(model, q, qd, qdd, gravity, s);
  NewtonEulerBackward(model, s, qdd, rotor, tau);
}

// Composite rigid bodies from the joint origins and link directions of `s`.
void CompositeInertia(const Model& model, const LinkStates& s, Matrix& M) {
  const int n = model.dof();
  M.resize(n, n);
  // Composite body C_j = links j..n about joint j: mass, first moment (world), inertia.
  double mc = 0.0, ic = 0.0;
  Vector2 hc = Vector2::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const LinkInertia lj = LinkOf(model, j);
    const Vector2 e(s.cos_angle[j], s.sin_angle[j]), e_perp(-s.sin_angle[j], s.cos_angle[j]);
    const Vector2 d = s.origin.col(j + 1) - s.origin.col(j);
    ic = lj.I + ic + 2.0 * d.dot(hc) + mc * d.squaredNorm();
    hc = lj.mx * e + lj.my * e_perp + mc * d + hc;
    mc = lj.m + mc;
    // M_ij = I_Cj + (o_j - o_i) · h_Cj for i <= j.
    for (int i = 0; i <= j; ++i) {
      const double mij = ic + (s.origin.col(j) - s.origin.col(i)).dot(hc);
      M(i, j) = mij;
      M(j, i) = mij;
    }
    M(j, j) += model.theta()[StandardIndex(j, StandardParam::kRotor)];
  }
}

}  // namespace

void FrictionTorques(const Model& model, const Eigen::Ref<const Vector>& qd, Vector& f) {
  const int n = model.dof();
  f.resize(n);
  for (int i = 0; i < n; ++i) f[i] = JointFriction(model, i, qd[i]);
}

void InverseDynamics(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
                     Vector& tau) {
  NewtonEuler(model, q, qd, qdd, true, true, tau);
  Vector f;
  FrictionTorques(model, qd, f);
  tau += f;
}

void BiasForces(const Model& model, const Eigen::Ref<const Vector>& q,
                const Eigen::Ref<const Vector>& qd, Vector& b) {
  const Vector zero = Vector::Zero(model.dof());
  InverseDynamics(model, q, qd, zero, b);
}

void CoriolisCentrifugal(const Model& model, const Eigen::Ref<const Vector>& q,
                         const Eigen::Ref<const Vector>& qd, Vector& h) {
  const Vector zero = Vector::Zero(model.dof());
  NewtonEuler(model, q, qd, zero, false, false, h);
}

void GravityTorques(const Model& model, const Eigen::Ref<const Vector>& q, Vector& g) {
  const Vector zero = Vector::Zero(model.dof());
  NewtonEuler(model, q, zero, zero, true, false, g);
}

void InertiaMatrix(const Model& model, const Eigen::Ref<const Vector>& q, Matrix& M) {
  const Vector zero = Vector::Zero(model.dof());
  LinkStates s;
  ComputeLinkStates(model, q, zero, zero, false, s);
  CompositeInertia(model, s, M);
}

void InertiaAndBias(const Model& model, const Eigen::Ref<const Vector>& q,
                    const Eigen::Ref<const Vector>& qd, LinkStates& s, Matrix& M, Vector& b) {
  const Vector zero = Vector::Zero(model.dof());
  ComputeLinkStates(model, q, qd, zero, true, s);
  CompositeInertia(model, s, M);
  NewtonEulerBackward(model, s, zero, false, b);
  Vector f;
  FrictionTorques(model, qd, f);
  b += f;
}

bool SolveFreeAccelerations(const Matrix& M, const Vector& b, const Eigen::Ref<const Vector>& u,
                            JointMask locked, Vector& qdd) {
  const int n = static_cast<int>(M.rows());
  int free_joints[kMaxJoints];
  int nf = 0;
  for (int i = 0; i < n; ++i) {
    if (!(locked & (JointMask{1} << i))) free_joints[nf++] = i;
  }
  SmallLu lu;
  if (nf == n) {  // nothing locked: the whole system, without gathering it
    lu.Compute(M);
    if (lu.determinant() == 0.0) return false;
    const Vector rhs = u - b;
    lu.Solve(rhs, qdd);
    return true;
  }
  qdd.setZero(n);
  if (nf == 0) return true;
  Matrix Mff(nf, nf);
  Vector rhs(nf), x;
  for (int a = 0; a < nf; ++a) {
    rhs[a] = u[free_joints[a]] - b[free_joints[a]];
    for (int c = 0; c < nf; ++c) Mff(a, c) = M(free_joints[a], free_joints[c]);
  }
  lu.Compute(Mff);
  if (lu.determinant() == 0.0) return false;
  lu.Solve(rhs, x);
  for (int a = 0; a < nf; ++a) qdd[free_joints[a]] = x[a];
  return true;
}

void ForwardDynamics(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& u,
                     JointMask locked, Vector& qdd, Vector* brake_torque) {
  const int n = model.dof();
  Matrix M;
  Vector b;
  LinkStates s;
  InertiaAndBias(model, q, qd, s, M, b);
  SolveFreeAccelerations(M, b, u, locked, qdd);
  if (brake_torque) {
    brake_torque->setZero(n);
    if (locked) {
      const Vector residual = M * qdd + b - u;
      for (int i = 0; i < n; ++i) {
        if (locked & (JointMask{1} << i)) (*brake_torque)[i] = residual[i];
      }
    }
  }
}

double KineticEnergy(const Model& model, const Eigen::Ref<const Vector>& q,
                     const Eigen::Ref<const Vector>& qd) {
  // One outward pass over the links' velocities in their own frames (those of
  // articulated_dynamics): T = ½ Σ_i (v_iᵀ I_i v_i + J_M,i q̇_i²). O(n) and no M: the plant
  // records T every sample, where forming M took 3.7 times this pass's instructions.
  const int n = model.dof();
  const double* theta = model.theta().data();
  planar::Spatial v;
  double twice = 0.0;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      double s, c;
      FastSinCos(q[i], &s, &c);
      v = planar::MotionToChild(c, s, model.length(i - 1), v);
    }
    v.w += qd[i];
    const int o = StandardIndex(i, StandardParam::kMass);
    const planar::Inertia link =
        planar::LinkInertia(theta[o], theta[o + 1], theta[o + 2], theta[o + 3]);
    const double rotor = theta[StandardIndex(i, StandardParam::kRotor)];
    twice += planar::Dot(v, link * v) + rotor * qd[i] * qd[i];
  }
  return 0.5 * twice;
}

double PotentialEnergy(const Model& model, const Eigen::Ref<const Vector>& q) {
  const int n = model.dof();
  const Vector zero = Vector::Zero(n);
  LinkStates s;
  ComputeLinkStates(model, q, zero, zero, false, s);
  double v = 0.0;
  for (int i = 0; i < n; ++i) {
    const LinkInertia li = LinkOf(model, i);
    const Vector2 e(s.cos_angle[i], s.sin_angle[i]), e_perp(-s.sin_angle[i], s.cos_angle[i]);
    const Vector2 first_moment = li.m * Vector2(s.origin.col(i)) + li.mx * e + li.my * e_perp;
    v -= first_moment.dot(model.gravity());
  }
  return v;
}

}  // namespace passivearm
