// The finiteness test of the hot loops, the usable-state check, small copies and zeros (types.hpp).
#include "passivearm/model/types.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace passivearm {
namespace {

TEST(Types, FinitenessTermIsZeroExactlyForFiniteValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double x : {0.0, -0.0, 1.0, -3.5, 1e308, -1e308, std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min(), -4.9e-324}) {
    EXPECT_EQ(FinitenessTerm(x), 0.0) << x;
    EXPECT_FALSE(std::signbit(FinitenessTerm(x))) << x;  // +0: a sum of them stays 0
  }
  for (double x : {inf, -inf, nan}) EXPECT_TRUE(std::isnan(FinitenessTerm(x))) << x;
}

TEST(Types, IsUsableStateNeedsTheSizeAndEveryEntryFinite) {
  const double inf = std::numeric_limits<double>::infinity();
  Vector q(3), qd(3);
  q << 0.3, -1e308, 1e308;  // the values' own sum would overflow; the test's does not
  qd << 0.0, -0.0, std::numeric_limits<double>::max();
  EXPECT_TRUE(IsUsableState(q, qd, 3));
  EXPECT_FALSE(IsUsableState(q, qd, 2));
  EXPECT_FALSE(IsUsableState(q, Vector::Zero(2), 3));
  for (int i = 0; i < 3; ++i) {
    for (double bad : {inf, -inf, std::nan("")}) {
      Vector q_bad = q, qd_bad = qd;
      q_bad[i] = bad;
      EXPECT_FALSE(IsUsableState(q_bad, qd, 3)) << i << " " << bad;
      qd_bad[i] = bad;
      EXPECT_FALSE(IsUsableState(q, qd_bad, 3)) << i << " " << bad;
    }
  }
  // +∞ and −∞ in two entries: their terms are NaN, not a cancelling pair.
  Vector both = q;
  both[0] = inf;
  both[1] = -inf;
  EXPECT_FALSE(IsUsableState(both, qd, 3));
}

TEST(Types, CopyEntriesCopiesEverySizeBitForBitAndNothingMore) {
  for (int n = 0; n <= kMaxJoints; ++n) {
    double src[kMaxJoints + 1], dst[kMaxJoints + 1];
    for (int i = 0; i <= kMaxJoints; ++i) {
      src[i] = i % 3 == 0 ? -0.0 : (i % 3 == 1 ? std::nan("") : 1.0 / (i + 1));
      dst[i] = 42.0;
    }
    CopyEntries(src, n, dst);
    EXPECT_EQ(std::memcmp(src, dst, n * sizeof(double)), 0) << n;
    for (int i = n; i <= kMaxJoints; ++i) EXPECT_EQ(dst[i], 42.0) << n << " " << i;
    Vector from = Vector::LinSpaced(n, 1.0, 2.0), to = Vector::Zero(kMaxJoints - n);
    CopyEntries(from, to);
    ASSERT_EQ(to.size(), n);
    for (int i = 0; i < n; ++i) EXPECT_EQ(to[i], from[i]);
  }
}

TEST(Types, ZeroEntriesSizesAndZerosEverySize) {
  for (int n = 0; n <= kMaxJoints; ++n) {
    Vector v = Vector::Constant(kMaxJoints - n, std::nan(""));
    ZeroEntries(n, v);
    ASSERT_EQ(v.size(), n);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(v[i], 0.0) << n;
      EXPECT_FALSE(std::signbit(v[i])) << n;
    }
  }
}

}  // namespace
}  // namespace passivearm
