#include "afm/core/Numbers.hpp"

#include <gtest/gtest.h>

namespace afm {
namespace {

TEST(Numbers, ParsesPlainDecimals) {
  EXPECT_EQ(parseDouble("3.25"), 3.25);
  EXPECT_EQ(parseDouble("-0.5"), -0.5);
  EXPECT_EQ(parseDouble("1e3"), 1000.0);
}

TEST(Numbers, RejectsDecimalCommaAndTrailingText) {
  EXPECT_FALSE(parseDouble("3,25").has_value());
  EXPECT_FALSE(parseDouble("3.25m").has_value());
  EXPECT_FALSE(parseDouble("").has_value());
}

TEST(Numbers, RoundsReportFiguresToTheNearestDecimal) {
  EXPECT_EQ(roundDecimals(2199.9400000000023, 3), 2199.94);
  EXPECT_EQ(roundDecimals(-0.0004, 3), -0.0);
}

}  // namespace
}  // namespace afm
