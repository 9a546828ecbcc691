#include "passivearm/model/link_states.hpp"

#include <cmath>

#include "passivearm/model/fast_sincos.hpp"

namespace passivearm {

void ComputeLinkStates(const Model& model, const Eigen::Ref<const Vector>& q,
                       const Eigen::Ref<const Vector>& qd, const Eigen::Ref<const Vector>& qdd,
                       bool include_gravity, LinkStates& s) {
  const int n = model.dof();
  s.angle.resize(n);
  s.rate.resize(n);
  s.accel.resize(n);
  s.cos_angle.resize(n);
  s.sin_angle.resize(n);
  s.origin.resize(2, n + 1);
  s.origin_accel.resize(2, n + 1);
  double th = 0.0, w = 0.0, al = 0.0;
  Vector2 o = Vector2::Zero();
  Vector2 a = include_gravity ? Vector2(-model.gravity()) : Vector2::Zero();
  for (int i = 0; i < n; ++i) {
    th += q[i];
    w += qd[i];
    al += qdd[i];
    double c, sn;
    FastSinCos(th, &sn, &c);  // inline, and half the library's cost (fast_sincos.hpp)
    s.angle[i] = th;
    s.rate[i] = w;
    s.accel[i] = al;
    s.cos_angle[i] = c;
    s.sin_angle[i] = sn;
    s.origin.col(i) = o;
    s.origin_accel.col(i) = a;
    const double L = model.length(i);
    const Vector2 e(c, sn), e_perp(-sn, c);
    o += L * e;
    a += L * (al * e_perp - w * w * e);
  }
  s.origin.col(n) = o;
  s.origin_accel.col(n) = a;
}

}  // namespace passivearm
