#include "passivearm/model/articulated_dynamics.hpp"

#include <array>
#include <utility>

#include "passivearm/model/error.hpp"
#include "passivearm/model/fast_sincos.hpp"
#include "passivearm/model/parameters.hpp"
#include "passivearm/model/two_link_dynamics.hpp"

namespace passivearm {
namespace {

// The recursion for a chain of N joints: N known when compiling, so that its loops unroll
// (at n = 2, 650 instructions a call with the dispatch, 707 with loops of run-time length;
// two-joint chains now take the closed form, two_link_dynamics.hpp).
template <int N>
bool Recursion(const Model& model, const double* q, const double* qd, const double* tau,
               JointMask held, JointMask rotor_off, ArticulatedData* data) {
  using planar::Inertia;
  using planar::Spatial;
  ArticulatedData& d = *data;
  constexpr int n = N;
  const double* theta = model.theta().data();
  const Vector2& g = model.gravity();
  const bool gravity = model.has_gravity();

  // Link frames first. Link 1's frame matters only for gravity: without it the recursion is
  // invariant to q_1, and its sine and cosine are not computed. Inline (FastSinCos), not the
  // library's sincos, which was the plant's costliest call after this function.
  d.c[0] = 1.0;
  d.s[0] = 0.0;
  for (int i = gravity ? 0 : 1; i < n; ++i) FastSinCos(q[i], &d.s[i], &d.c[i]);

  // Outward: velocities, velocity-product terms, the links' own inertias and bias forces.
  Spatial v;
  for (int i = 0; i < n; ++i) {
    const int o = StandardIndex(i, StandardParam::kMass);
    d.articulated[i] = planar::LinkInertia(theta[o], theta[o + 1], theta[o + 2], theta[o + 3]);
    v = i > 0 ? planar::MotionToChild(d.c[i], d.s[i], model.length(i - 1), v) : Spatial{};
    v.w += qd[i];
    d.velocity[i] = v;
    d.coriolis[i] = planar::CrossJointRate(v, qd[i]);
    d.bias[i] = planar::CrossForce(v, d.articulated[i] * v);
  }

  // Inward: articulated inertias and biases. A held joint is a weld: it passes its whole
  // articulated body on (its q̇ is 0, so it adds no velocity-product term).
  // What link i + 1 passes on, in link i's frame, carried in registers.
  Inertia child_inertia;
  Spatial child_bias;
  for (int i = n - 1; i >= 0; --i) {
    const bool last = i == n - 1;
    const Inertia Ia = last ? d.articulated[i] : d.articulated[i] + child_inertia;
    d.articulated[i] = Ia;
    Spatial pa = last ? d.bias[i] : d.bias[i] + child_bias;
    d.bias[i] = pa;
    Inertia passed = Ia;
    if (!(held & (JointMask{1} << i))) {
      d.U[i] = planar::Column0(Ia);
      d.D[i] =
          Ia.a00 + ((rotor_off >> i) & 1 ? 0.0 : theta[StandardIndex(i, StandardParam::kRotor)]);
      if (!(d.D[i] > 0.0)) {
        for (int j = 0; j < n; ++j) d.qdd[j] = 0.0;
        return false;
      }
      d.inverse_D[i] = 1.0 / d.D[i];
      d.u[i] = tau[i] - pa.w;
      passed = planar::MinusOuter(Ia, d.U[i], d.inverse_D[i]);
      pa = pa + passed * d.coriolis[i] + (d.u[i] * d.inverse_D[i]) * d.U[i];
    }
    if (i > 0) {
      const double L = model.length(i - 1);
      child_inertia = planar::InertiaToParent(d.c[i], d.s[i], L, passed);
      child_bias = planar::ForceToParent(d.c[i], d.s[i], L, pa);
    }
  }

  // Outward: accelerations (the base accelerates by −g, gravity for free), q̈ of free joints,
  // the hold's torque on held ones.
  Spatial acc{0.0, -g.x(), -g.y()};
  for (int i = 0; i < n; ++i) {
    acc = planar::MotionToChild(d.c[i], d.s[i], i > 0 ? model.length(i - 1) : 0.0, acc) +
          d.coriolis[i];
    if (held & (JointMask{1} << i)) {
      d.holding[i] = (d.articulated[i] * acc + d.bias[i]).w - tau[i];
      d.qdd[i] = 0.0;
    } else {
      const double qdd = (d.u[i] - planar::Dot(d.U[i], acc)) * d.inverse_D[i];
      acc.w += qdd;
      d.qdd[i] = qdd;
      d.holding[i] = 0.0;
    }
    d.accel[i] = acc;
  }
  return true;
}

bool TwoLinks(const Model& model, const double* q, const double* qd, const double* tau,
              JointMask held, JointMask rotor_off, ArticulatedData* data) {
  return TwoLinkForwardDynamics(model, q, qd, tau, held, rotor_off, data->qdd.data(),
                                data->holding.data());
}

// Recursion<1> … Recursion<kMaxJoints>, indexed by n − 1, with the closed form at n = 2.
using RecursionFunction = bool (*)(const Model&, const double*, const double*, const double*,
                                   JointMask, JointMask, ArticulatedData*);
template <int N>
constexpr RecursionFunction RecursionFor() {
  if constexpr (N == 2) {
    return &TwoLinks;
  } else {
    return &Recursion<N>;
  }
}
template <int... I>
constexpr std::array<RecursionFunction, sizeof...(I)> RecursionTable(
    std::integer_sequence<int, I...>) {
  return {RecursionFor<I + 1>()...};
}
constexpr auto kRecursions = RecursionTable(std::make_integer_sequence<int, kMaxJoints>());

}  // namespace

bool ArticulatedForwardDynamics(const Model& model, const Eigen::Ref<const Vector>& q,
                                const Eigen::Ref<const Vector>& qd,
                                const Eigen::Ref<const Vector>& tau, JointMask held,
                                JointMask rotor_off, ArticulatedData* data) {
  const int n = model.dof();
  PASSIVEARM_CHECK(n >= 1 && n <= kMaxJoints);
  data->qdd.resize(n);
  data->holding.resize(n);
  return kRecursions[n - 1](model, q.data(), qd.data(), tau.data(), held, rotor_off, data);
}

}  // namespace passivearm
