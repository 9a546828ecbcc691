// The unit-free measures against closed forms.
#include "passivearm/model/singularity_measure.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

namespace passivearm {
namespace {

TEST(HadamardRatio, OneForOrthogonalRowsWhateverTheirLength) {
  Matrix J(2, 2);
  J << 0.0, 3.0, -0.2, 0.0;
  EXPECT_NEAR(HadamardRatio(J, J.determinant()), 1.0, 1e-15);
}

TEST(HadamardRatio, SineOfTheAngleBetweenTwoRows) {
  for (double angle : {0.1, 0.7, 1.5}) {
    Matrix J(2, 2);
    J << 2.0, 0.0, 0.5 * std::cos(angle), 0.5 * std::sin(angle);
    EXPECT_NEAR(HadamardRatio(J, J.determinant()), std::sin(angle), 1e-15) << angle;
  }
}

TEST(HadamardRatio, ZeroForAZeroRowOrAnInfiniteDeterminant) {
  Matrix J = Matrix::Zero(2, 2);
  J(0, 0) = 1.0;
  EXPECT_EQ(HadamardRatio(J, 0.0), 0.0);
  J(1, 1) = 1.0;
  EXPECT_EQ(HadamardRatio(J, INFINITY), 0.0);
}

// For one passive row and one controlled column, the measure is |cos| of the angle between
// the row of A and the column of B.
TEST(CouplingMeasure, CosineOfTheAngleForOneRowAndOneColumn) {
  Matrix A(1, 2), B(2, 1);
  A << 3.0, 0.0;
  B << 0.4 * std::cos(0.3), 0.4 * std::sin(0.3);
  EXPECT_NEAR(CouplingMeasure(A, B, A * B), std::cos(0.3), 1e-15);
}

}  // namespace
}  // namespace passivearm
