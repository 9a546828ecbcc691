// FastSinCos against the long-double library functions (an independent, more precise oracle).
#include "passivearm/model/fast_sincos.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "passivearm/model/random.hpp"

namespace passivearm {
namespace {

// |approximation − exact| in units of the last place of the exact value rounded to double.
double UlpError(double approximation, long double exact) {
  const double rounded = static_cast<double>(exact);
  const double ulp = std::nextafter(std::abs(rounded), 2.0) - std::abs(rounded);
  return static_cast<double>(std::abs(static_cast<long double>(approximation) - exact)) / ulp;
}

TEST(FastSinCos, WithinTwoUlpOfTheExactValues) {
  Random rng(17);
  for (double range : {1.0, 8.0, 100.0, 9.9e4}) {
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
      const double x = rng.Uniform(-range, range);
      double s, c;
      FastSinCos(x, &s, &c);
      const long double lx = x;
      worst = std::max({worst, UlpError(s, std::sin(lx)), UlpError(c, std::cos(lx))});
    }
    EXPECT_LE(worst, 2.0) << "|x| < " << range;
  }
}

TEST(FastSinCos, ExactWhereTheValuesAreAndAtEveryQuadrant) {
  double s, c;
  FastSinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  // Near each multiple of π/2 the signs and the swap of sin and cos follow the quadrant.
  for (int k = -8; k <= 8; ++k) {
    const double x = k * M_PI / 2 + 0.1;
    FastSinCos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 4e-16) << k;
    EXPECT_NEAR(c, std::cos(x), 4e-16) << k;
  }
}

TEST(FastSinCos, LargeAndNonFiniteAnglesGoToTheLibrary) {
  double s, c;
  FastSinCos(1e7 + 0.3, &s, &c);
  EXPECT_EQ(s, std::sin(1e7 + 0.3));
  EXPECT_EQ(c, std::cos(1e7 + 0.3));
  FastSinCos(std::numeric_limits<double>::quiet_NaN(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  FastSinCos(std::numeric_limits<double>::infinity(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace passivearm
