// The summary statistics of a sweep: Student's t quantile and the per-combination summary.
#include "afm/sweep/Stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace afm::sweep {
namespace {

TEST(Stats, TQuantileMatchesPublishedValues) {
  // R's qt(0.975, df).
  EXPECT_NEAR(tQuantile975(1), 12.7062, 1e-4);
  EXPECT_NEAR(tQuantile975(4), 2.7764, 1e-4);
  EXPECT_NEAR(tQuantile975(19), 2.0930, 1e-4);
  EXPECT_NEAR(tQuantile975(30), 2.0423, 1e-4);
  EXPECT_NEAR(tQuantile975(31), 2.0395, 1e-4);
  EXPECT_NEAR(tQuantile975(40), 2.0211, 1e-4);
  EXPECT_NEAR(tQuantile975(60), 2.0003, 1e-4);
  EXPECT_NEAR(tQuantile975(120), 1.9799, 1e-4);
  EXPECT_NEAR(tQuantile975(100000), 1.95998, 1e-4);
  // Decreasing in df, from the table into the series.
  for (std::size_t df = 1; df < 200; ++df) EXPECT_GT(tQuantile975(df), tQuantile975(df + 1)) << df;
}

TEST(Stats, SummaryOfFiveValues) {
  const Summary s = summarize({4, 1, 3, 2, 10});
  EXPECT_EQ(s.n, 5U);
  EXPECT_DOUBLE_EQ(s.mean, 4);
  EXPECT_DOUBLE_EQ(s.median, 3);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 10);
  ASSERT_TRUE(s.sd && s.ciLow && s.ciHigh);
  EXPECT_NEAR(*s.sd, std::sqrt(12.5), 1e-12);  // squares of deviations 0 9 1 4 36 over 4
  const double half = 2.776445105 * std::sqrt(12.5) / std::sqrt(5.0);
  EXPECT_NEAR(*s.ciLow, 4 - half, 1e-8);
  EXPECT_NEAR(*s.ciHigh, 4 + half, 1e-8);
}

TEST(Stats, EvenCountMedianAndSingleValue) {
  EXPECT_DOUBLE_EQ(summarize({1, 2, 3, 7}).median, 2.5);
  const Summary one = summarize({0.25});
  EXPECT_EQ(one.n, 1U);
  EXPECT_DOUBLE_EQ(one.mean, 0.25);
  EXPECT_FALSE(one.sd.has_value());
  EXPECT_FALSE(one.ciLow.has_value());
  EXPECT_EQ(summarize({}).n, 0U);
}

}  // namespace
}  // namespace afm::sweep
