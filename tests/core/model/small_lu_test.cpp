// SmallLu against Eigen's LU on random matrices of every size it serves.
#include "passivearm/model/small_lu.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "random_chain.hpp"

namespace passivearm {
namespace {

TEST(SmallLu, MatchesEigenDeterminantSolveAndInverse) {
  Random rng(51);
  for (int n = 1; n <= kMaxJoints; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      Matrix A(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) A(i, j) = rng.Uniform(-1.0, 1.0);
      }
      const Eigen::MatrixXd Ad = A;
      const Vector b = testing::RandomVector(rng, n, 1.0);
      SmallLu lu;
      lu.Compute(A);
      EXPECT_NEAR(lu.determinant(), Ad.determinant(), 1e-12);
      Vector x;
      lu.Solve(b, x);
      EXPECT_LT((A * x - b).cwiseAbs().maxCoeff(), 1e-9);
      Matrix inv;
      lu.Inverse(inv);
      EXPECT_LT((Eigen::MatrixXd(inv) - Ad.inverse()).cwiseAbs().maxCoeff(),
                1e-8 * (1 + Ad.inverse().norm()));
    }
  }
}

TEST(SmallLu, SingularMatrixHasZeroDeterminant) {
  Matrix A(3, 3);
  A << 1, 2, 3, 2, 4, 6, 0, 1, 1;
  SmallLu lu;
  lu.Compute(A);
  EXPECT_EQ(lu.determinant(), 0.0);
}

}  // namespace
}  // namespace passivearm
