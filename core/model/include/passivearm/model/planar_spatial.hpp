// Planar spatial algebra for the articulated-body recursions (articulated_dynamics,
// recursive_operational), in plain scalars: with small Eigen vectors kept between recursion
// steps the same forward dynamics took twice as long (stalls where SSE packets stored to memory
// are read back as scalars).
//
// A spatial vector is (ω, v_x, v_y) in a link frame whose origin is the link's joint; X_i maps
// the parent's motion to link i's: ω' = ω, v' = R(q_i)ᵀ (v + ω × r), r = (L, 0) the joint's
// position in the parent frame (ω × r = (0, ω L)). Its transpose maps link i's forces to the
// parent's. A spatial inertia is symmetric 3 x 3: a00 rotational, (a01, a02) the coupling,
// (a11, a12, a22) the linear block.
#pragma once

#include <cmath>

namespace passivearm::planar {

struct Spatial {
  double w = 0.0, x = 0.0, y = 0.0;
};

struct Inertia {
  double a00 = 0.0, a01 = 0.0, a02 = 0.0, a11 = 0.0, a12 = 0.0, a22 = 0.0;
};

// sin and cos of one angle in one call where the C library has it (half the cost of two).
inline void SinCos(double x, double* s, double* c) {
#if defined(__GLIBC__)
  ::sincos(x, s, c);
#else
  *s = std::sin(x);
  *c = std::cos(x);
#endif
}

inline Spatial operator+(const Spatial& a, const Spatial& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y};
}
inline Spatial operator-(const Spatial& a, const Spatial& b) {
  return {a.w - b.w, a.x - b.x, a.y - b.y};
}
inline Spatial operator*(double k, const Spatial& a) { return {k * a.w, k * a.x, k * a.y}; }
inline double Dot(const Spatial& a, const Spatial& b) { return a.w * b.w + a.x * b.x + a.y * b.y; }

inline Spatial operator*(const Inertia& I, const Spatial& v) {
  return {I.a00 * v.w + I.a01 * v.x + I.a02 * v.y, I.a01 * v.w + I.a11 * v.x + I.a12 * v.y,
          I.a02 * v.w + I.a12 * v.x + I.a22 * v.y};
}

// The first column of I (I s for the joint axis s = (1, 0, 0)).
inline Spatial Column0(const Inertia& I) { return {I.a00, I.a01, I.a02}; }

// I − U Uᵀ / D, from 1 / D (a division costs as much as the rest).
inline Inertia MinusOuter(const Inertia& I, const Spatial& U, double inverse_D) {
  const double kw = U.w * inverse_D, kx = U.x * inverse_D, ky = U.y * inverse_D;
  return {I.a00 - kw * U.w, I.a01 - kw * U.x, I.a02 - kw * U.y,
          I.a11 - kx * U.x, I.a12 - kx * U.y, I.a22 - ky * U.y};
}

// A link's spatial inertia about its joint from the standard parameters m, m x_c, m y_c, I
// (I about the joint).
inline Inertia LinkInertia(double m, double hx, double hy, double I) {
  return {I, -hy, hx, m, 0.0, m};
}

inline Spatial MotionToChild(double c, double s, double L, const Spatial& m) {
  const double vx = m.x, vy = m.y + m.w * L;
  return {m.w, c * vx + s * vy, -s * vx + c * vy};
}

inline Spatial ForceToParent(double c, double s, double L, const Spatial& f) {
  const double fx = c * f.x - s * f.y, fy = s * f.x + c * f.y;
  return {f.w + L * fy, fx, fy};
}

inline Inertia operator+(const Inertia& a, const Inertia& b) {
  return {a.a00 + b.a00, a.a01 + b.a01, a.a02 + b.a02, a.a11 + b.a11, a.a12 + b.a12, a.a22 + b.a22};
}

// Xᵀ I X, a child's inertia in its parent's frame, for the same transform: X = diag(1, Rᵀ) B
// with B = [1 0; r⊥ 1], r⊥ = (0, L), so rotate the linear block and the coupling column by R,
// then shift by r⊥ (about 30 flops instead of two 3 x 3 products). Returned rather than added
// in place: the recursions carry it in registers to the parent, where a store and a reload
// would sit on their longest chain of dependent operations.
inline Inertia InertiaToParent(double c, double s, double L, const Inertia& I) {
  const double a01 = c * I.a01 - s * I.a02, a02 = s * I.a01 + c * I.a02;
  const double cc = c * c, ss = s * s, cs = c * s;
  const double a11 = cc * I.a11 - 2.0 * cs * I.a12 + ss * I.a22;
  const double a22 = ss * I.a11 + 2.0 * cs * I.a12 + cc * I.a22;
  const double a12 = cs * (I.a11 - I.a22) + (cc - ss) * I.a12;
  return {I.a00 + 2.0 * L * a02 + L * L * a22, a01 + L * a12, a02 + L * a22, a11, a12, a22};
}

// v ×* f, the force cross product.
inline Spatial CrossForce(const Spatial& v, const Spatial& f) {
  return {v.x * f.y - v.y * f.x, -v.w * f.y, v.w * f.x};
}

// v ×_m (s q̇), s = (1, 0, 0): the velocity-product acceleration of a joint turning at q̇.
inline Spatial CrossJointRate(const Spatial& v, double qd) { return {0.0, v.y * qd, -v.x * qd}; }

}  // namespace passivearm::planar
