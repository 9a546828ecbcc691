// The variance inflation of correlated residuals against closed forms: white noise (no
// correlation: 1), a first-order autoregression x_k = φ x_(k−1) + e_k, whose autocorrelation at
// lag k is φ^k (so the sum stops at the first φ^k < 0.05), pools averaged by their sizes, and
// many short series pooled into one estimate.
#include "residual_correlation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "passivearm/model/random.hpp"

namespace passivearm::identification {
namespace {

Eigen::VectorXd Autoregression(double phi, int length, Random& rng) {
  Eigen::VectorXd x(length);
  double previous = 0.0;
  for (int k = 0; k < length; ++k) x[k] = previous = phi * previous + rng.Normal();
  return x;
}

std::vector<int> Zeros(const Eigen::VectorXd& r) { return std::vector<int>(r.size(), 0); }

// 1 + 2 Σ φ^k over the lags before the first φ^k < 0.05.
double TruncatedSum(double phi) {
  double t = 1.0;
  for (double rho = phi; rho >= 0.05; rho *= phi) t += 2.0 * rho;
  return t;
}

TEST(CorrelationInflation, IsOneForWhiteNoise) {
  Random rng(3);
  const Eigen::VectorXd r = Autoregression(0.0, 100000, rng);
  EXPECT_NEAR(CorrelationInflation(r, Zeros(r), Zeros(r), 200), 1.0, 0.02);
}

TEST(CorrelationInflation, MatchesAnAutoregressionsSum) {
  Random rng(5);
  // (Not φ near 1: there the sample ρ_k crosses 0.05 at a lag that moves with the sample.)
  for (double phi : {0.5, 0.8}) {
    const Eigen::VectorXd r = Autoregression(phi, 400000, rng);
    const double expected = TruncatedSum(phi);  // 2.875, 8.56
    EXPECT_NEAR(CorrelationInflation(r, Zeros(r), Zeros(r), 200) / expected, 1.0, 0.05)
        << "phi " << phi;
  }
}

TEST(CorrelationInflation, AveragesSeriesByLengthAndKeepsThemApart) {
  Random rng(9);
  const Eigen::VectorXd white = Autoregression(0.0, 100000, rng);
  const Eigen::VectorXd ar = Autoregression(0.8, 300000, rng);
  // Interleaved: a series is the residuals that name it, in order, not their neighbours.
  Eigen::VectorXd r(400000);
  std::vector<int> series(400000);
  for (int k = 0, w = 0, a = 0; k < 400000; ++k) {
    const bool is_white = k % 4 == 0;
    r[k] = is_white ? white[w++] : ar[a++];
    series[k] = is_white ? 7 : 2;
  }
  const double expected = (1.0 * 100000 + TruncatedSum(0.8) * 300000) / 400000;
  EXPECT_NEAR(CorrelationInflation(r, series, series, 200) / expected, 1.0, 0.05);
  // The lag limit truncates the sum (φ = 0.95 needs 58 lags).
  const Eigen::VectorXd slow = Autoregression(0.95, 400000, rng);
  double t3 = 1.0;
  for (int k = 1; k <= 3; ++k) t3 += 2.0 * std::pow(0.95, k);
  EXPECT_NEAR(CorrelationInflation(slow, Zeros(slow), Zeros(slow), 3) / t3, 1.0, 0.05);
}

// 2000 series of 200 samples (an output-error fit's shooting windows): pooled, their estimate is
// the long series' (less the finite series' own bias, Σ 2 φ^k k / 200, 2% at φ = 0.8); each on
// its own, one series' ρ_k scatters by about 0.1 around the threshold, its sum stops at a lag
// that moves at random and the average is off (by 18% here). No lag crosses from one series
// into the next.
TEST(CorrelationInflation, PoolsShortSeries) {
  Random rng(13);
  const int count = 2000, length = 200;
  Eigen::VectorXd r(count * length);
  std::vector<int> series(r.size()), one_pool(r.size(), 0);
  for (int s = 0; s < count; ++s) {
    r.segment(s * length, length) = Autoregression(0.8, length, rng);
    for (int j = 0; j < length; ++j) series[s * length + j] = s;
  }
  const double expected = TruncatedSum(0.8);
  const double pooled = CorrelationInflation(r, series, one_pool, 200);
  EXPECT_NEAR(pooled / expected, 1.0, 0.05);
  EXPECT_LT(pooled, expected);  // the finite series' bias is downward
  EXPECT_GT(std::abs(CorrelationInflation(r, series, series, 200) / expected - 1.0), 0.1);
  // Series that alternate sign from one to the next: a lag across them would see it.
  Eigen::VectorXd flipped = r;
  for (int s = 1; s < count; s += 2) flipped.segment(s * length, length) *= -1.0;
  EXPECT_EQ(CorrelationInflation(flipped, series, one_pool, 200), pooled);
}

}  // namespace
}  // namespace passivearm::identification
