// Eq. 14 as a user of a general dynamics library writes it, once the library has given M, b,
// the tip's x and y Jacobian rows and the tip's drift (J̇q̇ for x and y): the stacked n x n
// system [J_y; E_ψ; M_P] q̈ = [a − (J̇q̇)_y; a_ψ; −b_P], solved by Eigen's partial-pivoting LU
// (neither MuJoCo nor KDL has a general solver for it), and τ_A = (M q̈ + b)_A. Shared by the
// MuJoCo and the KDL peers of bench_controller (bench/mujoco_arm.hpp, kdl_law.hpp) and the
// peer test of the law (tests/core/control/peer_law_test.cpp).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace passivearm::testing {

// M row-major n x n, b n, jac_xy row-major 2 x n (rows x and y), drift_xy 2. `controlled`:
// -1 for x, -2 for y, -3 for the tip's angle θ = Σ q_j (its row all ones, no drift), j >= 0
// for joint j's angle, one per active joint; `a` their commanded accelerations. Writes the
// active joints' torques, in joint order, to `tau`.
inline void StackedLawTorques(int n, const std::vector<bool>& active,
                              const std::vector<int>& controlled, const double* M, const double* b,
                              const double* jac_xy, const double* drift_xy, const double* a,
                              double* tau) {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8> A(n, n);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1> rhs(n);
  A.setZero();
  int row = 0;
  for (int k = 0; k < static_cast<int>(controlled.size()); ++k, ++row) {
    const int c = controlled[k];
    if (c >= 0) {
      A(row, c) = 1.0;
      rhs[row] = a[k];
    } else if (c == -3) {
      A.row(row).setOnes();
      rhs[row] = a[k];
    } else {
      const int axis = c == -1 ? 0 : 1;
      for (int j = 0; j < n; ++j) A(row, j) = jac_xy[axis * n + j];
      rhs[row] = a[k] - drift_xy[axis];
    }
  }
  for (int i = 0; i < n; ++i) {
    if (active[i]) continue;
    for (int j = 0; j < n; ++j) A(row, j) = M[i * n + j];
    rhs[row++] = -b[i];
  }
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1> qdd = A.partialPivLu().solve(rhs);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    if (!active[i]) continue;
    double t = b[i];
    for (int j = 0; j < n; ++j) t += M[i * n + j] * qdd[j];
    tau[k++] = t;
  }
}

}  // namespace passivearm::testing
