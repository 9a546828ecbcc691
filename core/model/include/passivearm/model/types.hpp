// Bounded-size Eigen types used throughout passivearm.
//
// Every vector and matrix in the hot path has a compile-time upper bound on its size, so Eigen
// stores it inline and never touches the heap: a control step, a dynamics call or an estimator
// update allocates nothing. kMaxJoints bounds n; the parameter vector has 7 entries per joint.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "passivearm/model/named_enum.hpp"

namespace passivearm {

inline constexpr int kMaxJoints = 8;
// A set of joints, bit i = joint i (e.g. the joints a brake holds: q̇_i = 0 and q̈_i = 0).
using JointMask = std::uint32_t;
inline constexpr int kParamsPerJoint = 7;  // m, mx, my, I (link) and JM, D, C (joint)
inline constexpr int kMaxParams = kParamsPerJoint * kMaxJoints;

using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;
using ParamVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
using RegressorMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxParams>;
using IndexList = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using Vector2 = Eigen::Vector2d;

// x − x: +0 for a finite x, NaN for ±∞ and NaN. A sum of such terms is 0 exactly when every
// value is finite, so one comparison tests them all (the hot loops' checks, fewer instructions
// than a test per value).
inline double FinitenessTerm(double x) { return x - x; }

// dst[0..n) = src[0..n) for the few entries of a joint or coordinate vector. An Eigen
// assignment, or a loop the compiler vectorises, sets up packets, remainders and overlap tests
// at every call, which for one or two entries (a two-joint arm's vectors, one controlled
// coordinate's) cost more than the copy: those sizes are written out. The sample loop makes
// about a dozen such copies a sample.
inline void CopyEntries(const double* src, int n, double* dst) {
  if (n == 2) {
    const double a = src[0], b = src[1];
    dst[0] = a;
    dst[1] = b;
  } else if (n == 1) {
    dst[0] = src[0];
  } else {
    for (int i = 0; i < n; ++i) dst[i] = src[i];
  }
}
inline void CopyEntries(const Vector& src, Vector& dst) {
  dst.resize(src.size());
  CopyEntries(src.data(), static_cast<int>(src.size()), dst.data());
}
// v = 0 at size n, one and two entries written out as above (setZero calls memset).
inline void ZeroEntries(int n, Vector& v) {
  v.resize(n);
  if (n == 2) {
    v[0] = 0.0;
    v[1] = 0.0;
  } else if (n == 1) {
    v[0] = 0.0;
  } else {
    v.setZero();
  }
}

// A measured state a step can use: q and q̇ both of size n, every entry finite.
inline bool IsUsableState(const Vector& q, const Vector& qd, int n) {
  if (q.size() != n || qd.size() != n) return false;
  double zero = 0.0;
  for (int i = 0; i < n; ++i) zero += FinitenessTerm(q[i]) + FinitenessTerm(qd[i]);
  return zero == 0.0;
}

// The regularised Coulomb friction C φ(q̇ / v_s) of a joint: kTanh φ(x) = tanh(x), smooth for the
// integrator; kAtan φ(x) = (2/π) atan(x), the form many labs fit (it reaches 99.5% of C only at
// |x| = 127, tanh at 3). Both are odd, rise from 0 to ±1 and have slope 1 at 0 (tanh) or 2/π
// (atan).
enum class CoulombShape { kTanh, kAtan };
constexpr std::array<NamedValue<CoulombShape>, 2> EnumNames(CoulombShape) {
  return {{{CoulombShape::kTanh, "tanh"}, {CoulombShape::kAtan, "atan"}}};
}

inline double CoulombFactor(CoulombShape shape, double x) {
  return shape == CoulombShape::kTanh ? std::tanh(x) : 0.63661977236758134308 * std::atan(x);
}

}  // namespace passivearm
