#include "passivearm/model/singularity_measure.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace passivearm {

double CouplingMeasure(const Matrix& A, const Matrix& B, const Matrix& AB) {
  const int m = static_cast<int>(AB.rows()), c = static_cast<int>(AB.cols());
  if (m == 0) return 1.0;
  if (c < m) return 0.0;  // fewer columns than rows: rank below m
  // Scale each row of A (a passive joint) and each column of B (a compensating coordinate) to
  // unit length: the measure then does not depend on the units of any of them.
  Matrix scaled(m, c);
  for (int a = 0; a < m; ++a) {
    const double ra = A.row(a).norm();
    for (int k = 0; k < c; ++k) {
      const double s = ra * B.col(k).norm();
      if (!(s > 0.0) || !std::isfinite(s)) return 0.0;
      scaled(a, k) = AB(a, k) / s;
    }
  }
  double smin;
  if (m == 1 && c == 1) {
    smin = std::abs(scaled(0, 0));
  } else if (m == 1) {
    smin = scaled.row(0).norm();
  } else {
    Eigen::JacobiSVD<Matrix> svd(scaled);
    smin = svd.singularValues()[m - 1];
  }
  return std::isfinite(smin) ? smin : 0.0;
}

double HadamardRatio(const Matrix& J, double det_j) {
  double prod = 1.0;
  for (int k = 0; k < J.rows(); ++k) prod *= J.row(k).norm();
  if (!(prod > 0.0)) return 0.0;
  const double m = std::abs(det_j) / prod;
  return std::isfinite(m) ? m : 0.0;
}

}  // namespace passivearm
