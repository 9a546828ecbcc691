#include "passivearm/model/momentum_regressor.hpp"

#include <cmath>

#include "passivearm/model/error.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {

void MomentumRegressor(const Model& model, const Eigen::Ref<const Vector>& q,
                       const Eigen::Ref<const Vector>& qd, RegressorMatrix& Yp,
                       RegressorMatrix& Yw) {
  const int n = model.dof();
  PASSIVEARM_CHECK(q.size() == n && qd.size() == n);
  Yp.setZero(n, model.num_params());
  Yw.setZero(n, model.num_params());
  // Absolute angles, rates, unit vectors e_i = (cos φ_i, sin φ_i), e⊥_i = (−sin φ_i, cos φ_i).
  Eigen::Matrix<double, 2, kMaxJoints> e, ep;
  Eigen::Matrix<double, kMaxJoints, 1> omega;
  double phi = 0.0, w = 0.0;
  for (int i = 0; i < n; ++i) {
    phi += q[i];
    w += qd[i];
    omega[i] = w;
    e.col(i) << std::cos(phi), std::sin(phi);
    ep.col(i) << -std::sin(phi), std::cos(phi);
  }
  const Vector2 g = model.gravity();
  Vector2 v = Vector2::Zero();  // velocity of joint i's origin
  for (int i = 0; i < n; ++i) {
    const int m = StandardIndex(i, StandardParam::kMass);
    const int mx = StandardIndex(i, StandardParam::kMomentX);
    const int my = StandardIndex(i, StandardParam::kMomentY);
    const int inertia = StandardIndex(i, StandardParam::kInertia);
    const double vp = v.dot(ep.col(i)), ve = v.dot(e.col(i));
    // A = ∂v_i/∂q̇_k = Σ_{k≤j<i} L_j e⊥_j and B = ∂v_i/∂q_k = −Σ_{k≤j<i} L_j ω_j e_j, built from
    // k = i downwards (the sums over j in [k, i) grow as k decreases).
    Vector2 A = Vector2::Zero(), B = Vector2::Zero();
    for (int k = i; k >= 0; --k) {
      if (k < i) {
        A += model.length(k) * ep.col(k);
        B -= model.length(k) * omega[k] * e.col(k);
      }
      // Momentum row k: ∂/∂q̇_k of the energy coefficients (ω_i depends on q̇_k for k ≤ i).
      Yp(k, m) = v.dot(A);
      Yp(k, mx) = vp + omega[i] * A.dot(ep.col(i));
      Yp(k, my) = -(ve + omega[i] * A.dot(e.col(i)));
      Yp(k, inertia) = omega[i];
      // −∂T/∂q_k (φ_i depends on q_k for k ≤ i: ∂e_i = e⊥_i, ∂e⊥_i = −e_i).
      Yw(k, m) -= v.dot(B);
      Yw(k, mx) -= omega[i] * (B.dot(ep.col(i)) - ve);
      Yw(k, my) += omega[i] * (B.dot(e.col(i)) + vp);
      // Gravity: ∂U/∂q_k with U = −g · (m_i r_i + mx_i e_i + my_i e⊥_i), ∂r_i/∂q_k = A.
      Yw(k, m) -= g.dot(A);
      Yw(k, mx) -= g.dot(ep.col(i));
      Yw(k, my) += g.dot(e.col(i));
    }
    // Rotor and friction act on joint i's own row.
    Yp(i, StandardIndex(i, StandardParam::kRotor)) = qd[i];
    Yw(i, StandardIndex(i, StandardParam::kViscous)) = qd[i];
    Yw(i, StandardIndex(i, StandardParam::kCoulomb)) =
        CoulombFactor(model.coulomb_shape(), qd[i] / model.coulomb_smoothing_velocity());
    v += model.length(i) * omega[i] * ep.col(i);
  }
}

}  // namespace passivearm
