// Bounded-size Eigen types used throughout passivearm.
//
// Every vector and matrix in the hot path has a compile-time upper bound on its size, so Eigen
// stores it inline and never touches the heap: a control step, a dynamics call or an estimator
// update allocates nothing. kMaxJoints bounds n; the parameter vector has 7 entries per joint.
#pragma once

#include <Eigen/Core>
#include <cstdint>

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

}  // namespace passivearm
