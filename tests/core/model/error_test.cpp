// The message helpers of the three kinds of error (error.hpp).
#include "passivearm/model/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace passivearm {
namespace {

TEST(NumberText, ShowsTheNumberAsTyped) {
  EXPECT_EQ(NumberText(-3.0), "-3");
  EXPECT_EQ(NumberText(0.05), "0.05");
  EXPECT_EQ(NumberText(1e-7), "1e-07");  // std::to_string gave "0.000000"
  EXPECT_EQ(NumberText(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(NumberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(NumberText(std::nan("")), "nan");
}

TEST(NumberText, RoundsComputedValuesToTheDigitsAsked) {
  EXPECT_EQ(NumberText(0.018810762507935053, 6), "0.0188108");
  EXPECT_EQ(NumberText(2.1720000000000002, 6), "2.172");
  EXPECT_EQ(NumberText(1234567.0, 3), "1.23e+06");
  EXPECT_EQ(NumberText(0.1 + 0.2, 40), "0.30000000000000004");  // at most 17 digits
}

TEST(NumberText, ReadsBackAsTheSameDouble) {
  for (double v : {1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.002, 1.0 - 1e-16, 5e-324}) {
    EXPECT_EQ(std::strtod(NumberText(v).c_str(), nullptr), v) << NumberText(v);
  }
}

TEST(InvalidInput, NamesTheFieldOnceAndKeepsTheMessageApart) {
  try {
    ThrowExpected("pole", "a finite value > 0", -1.5);
    FAIL() << "did not throw";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "pole: expected a finite value > 0, got -1.5");
    EXPECT_EQ(e.field(), "pole");
    EXPECT_EQ(e.message(), "expected a finite value > 0, got -1.5");
  }
}

}  // namespace
}  // namespace passivearm
