#include "passivearm/model/regressor.hpp"

#include <cmath>

#include "passivearm/model/link_states.hpp"
#include "passivearm/model/parameters.hpp"

namespace passivearm {

void Regressor(const Model& model, const Eigen::Ref<const Vector>& q,
               const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
               RegressorMatrix& Y) {
  const int n = model.dof();
  LinkStates s;
  ComputeLinkStates(model, q, qd, qdd, true, s);
  Y.setZero(n, kParamsPerJoint * n);
  // Link j's wrench (F_j, N_j about o_j) is linear in its four inertial parameters; joint i <= j
  // feels N_j + (o_j - o_i) x F_j.
  for (int j = 0; j < n; ++j) {
    const Vector2 e(s.cos_angle[j], s.sin_angle[j]), e_perp(-s.sin_angle[j], s.cos_angle[j]);
    const Vector2 a = s.origin_accel.col(j);
    const double w2 = s.rate[j] * s.rate[j], al = s.accel[j];
    const Vector2 f_mx = al * e_perp - w2 * e;   // F per unit mx
    const Vector2 f_my = -al * e - w2 * e_perp;  // F per unit my
    const double n_mx = Cross2(e, a), n_my = Cross2(e_perp, a);
    for (int i = 0; i <= j; ++i) {
      const Vector2 r = s.origin.col(j) - s.origin.col(i);
      Y(i, StandardIndex(j, StandardParam::kMass)) = Cross2(r, a);
      Y(i, StandardIndex(j, StandardParam::kMomentX)) = n_mx + Cross2(r, f_mx);
      Y(i, StandardIndex(j, StandardParam::kMomentY)) = n_my + Cross2(r, f_my);
      Y(i, StandardIndex(j, StandardParam::kInertia)) = al;
    }
  }
  const double vs = model.coulomb_smoothing_velocity();
  for (int i = 0; i < n; ++i) {
    Y(i, StandardIndex(i, StandardParam::kRotor)) = qdd[i];
    Y(i, StandardIndex(i, StandardParam::kViscous)) = qd[i];
    Y(i, StandardIndex(i, StandardParam::kCoulomb)) =
        CoulombFactor(model.coulomb_shape(), qd[i] / vs);
  }
}

}  // namespace passivearm
