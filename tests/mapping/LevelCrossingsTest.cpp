// The one finder of level crossings that trench_finder's tracking and the judge share: its
// rules on inputs whose crossings are known exactly.
#include "afm/mapping/LevelCrossings.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace afm::mapping {
namespace {

CrossingParams at7(double hysteresisM = 0, double maxPairM = 100, double maxBridgeM = 20) {
  CrossingParams p;
  p.levelM = 7;
  p.hysteresisM = hysteresisM;
  p.maxPairM = maxPairM;
  p.maxBridgeM = maxBridgeM;
  return p;
}

// Eastward, one ping a metre (and a second), each ping's own depth also its filtered one.
std::vector<Crossing> along(LevelCrossings& f, const std::vector<double>& depths) {
  std::vector<Crossing> out;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const double x = static_cast<double>(i);
    f.sample({x, 0, x, depths[i], depths[i], 0.1 * x});
    if (f.crossing()) out.push_back(*f.crossing());
  }
  return out;
}

TEST(LevelCrossings, ADepthAtTheLevelIsDeep) {
  EXPECT_TRUE(deepOf(7.0, 7.0));
  EXPECT_FALSE(deepOf(6.999, 7.0));
  // A sample exactly at the level is the crossing: shoal to it, not from it onwards.
  LevelCrossings f(at7());
  const auto c = along(f, {6, 7, 8, 9});
  ASSERT_EQ(c.size(), 1U);
  EXPECT_DOUBLE_EQ(c[0].east, 1.0);
  EXPECT_TRUE(c[0].toDeep);
}

TEST(LevelCrossings, InterpolatesTimeAndPositionAndKeepsTheSamplesOwn) {
  LevelCrossings f(at7());
  const auto c = along(f, {6, 6.5, 7.5, 8, 6});
  ASSERT_EQ(c.size(), 2U);
  EXPECT_DOUBLE_EQ(c[0].east, 1.5);
  EXPECT_DOUBLE_EQ(c[0].t, 1.5);
  EXPECT_DOUBLE_EQ(c[0].sampleT, 2.0);         // seen at the second ping of the pair
  EXPECT_DOUBLE_EQ(c[0].headingRad, 0.1 * 2);  // carried from that ping
  EXPECT_EQ(c[0].sample, 1U);                  // the pair's first sample
  EXPECT_FALSE(c[1].toDeep);
  EXPECT_DOUBLE_EQ(c[1].east, 3.5);
}

TEST(LevelCrossings, PairsFartherApartThanTheLimitGiveNone) {
  LevelCrossings f(at7(0, 5));
  f.sample({0, 0, 0, 6, 6});
  f.sample({1, 0, 10, 8, 8});  // 10 m on: no crossing
  EXPECT_FALSE(f.crossing());
  f.sample({2, 0, 11, 6, 6});
  ASSERT_TRUE(f.crossing());
  EXPECT_DOUBLE_EQ(f.crossing()->east, 10.5);
}

TEST(LevelCrossings, HysteresisTakesTheChatterOnceHalfwayBetweenItsFirstAndLastCrossing) {
  LevelCrossings f(at7(0.5));
  // 6 → 7.1 (crossed at 0.909), back to 6.9, to 7.2, then clear at 8: one crossing, taken at 8,
  // halfway between the first (east 0.909...) and the last (east 2.333...).
  const auto c = along(f, {6, 7.1, 6.9, 7.2, 8});
  ASSERT_EQ(c.size(), 1U);
  EXPECT_NEAR(c[0].east, 0.5 * (1.0 / 1.1 + (2 + 0.1 / 0.3)), 1e-12);
  EXPECT_DOUBLE_EQ(c[0].sampleT, 3.0);  // the last crossing's ping
  EXPECT_TRUE(c[0].toDeep);
  // Into the dead band and back out on the same side is no crossing.
  LevelCrossings g(at7(0.5));
  EXPECT_TRUE(along(g, {6, 7.2, 6.8, 7.3, 6}).empty());
}

TEST(LevelCrossings, AShortGapIsBridgedFromTheLastFilteredDepthToTheFirstReturn) {
  LevelCrossings f(at7());
  f.sample({0, 0, 0, 4, 4});
  for (int x = 1; x < 10; ++x) EXPECT_EQ(f.noReturn(0, x), x == 1);  // true only as it begins
  EXPECT_TRUE(f.bridging());
  // The return at east 10 reads 14 m, its filtered depth still 5 m: crossed 0.3 of the way.
  EXPECT_EQ(f.sample({10, 0, 10, 14, 5}), LevelCrossings::Result::GapCrossing);
  ASSERT_TRUE(f.crossing());
  EXPECT_DOUBLE_EQ(f.crossing()->east, 3.0);
  EXPECT_TRUE(f.crossing()->toDeep);
  // The filter's own crossing, its lag, is skipped until it is on the deep side.
  EXPECT_EQ(f.sample({11, 0, 11, 14, 6}), LevelCrossings::Result::Settling);
  EXPECT_EQ(f.sample({12, 0, 12, 14, 8}), LevelCrossings::Result::Depth);
  EXPECT_FALSE(f.crossing());
  f.sample({13, 0, 13, 5, 6});
  EXPECT_TRUE(f.crossing());  // and crossings are sought again
}

TEST(LevelCrossings, AGapBeyondTheBridgeGivesNoCrossingNorTheWindowsLag) {
  LevelCrossings f(at7());
  f.sample({0, 0, 0, 4, 4});
  for (int x = 1; x <= 25; ++x) f.noReturn(0, x);  // beyond 20 m from the last return
  EXPECT_FALSE(f.bridging());
  EXPECT_EQ(f.sample({26, 0, 26, 14, 5}), LevelCrossings::Result::Settling);
  EXPECT_FALSE(f.crossing());
  EXPECT_EQ(f.sample({27, 0, 27, 14, 9}), LevelCrossings::Result::Depth);
  EXPECT_FALSE(f.crossing());
}

TEST(LevelCrossings, AGapEndingOnTheSameSideChangesNothing) {
  LevelCrossings f(at7());
  f.sample({0, 0, 0, 5, 5});
  f.noReturn(0, 1);
  EXPECT_EQ(f.sample({2, 0, 2, 6, 5.5}), LevelCrossings::Result::Depth);
  EXPECT_FALSE(f.crossing());
  f.sample({3, 0, 3, 10, 8.5});
  ASSERT_TRUE(f.crossing());
  EXPECT_DOUBLE_EQ(f.crossing()->east, 2.5);
}

TEST(LevelCrossings, AfterACrossingInAGapTheNextSampleStartsAfresh) {
  LevelCrossings f(at7());
  f.sample({0, 0, 0, 4, 4});
  f.noReturn(0, 1);
  EXPECT_EQ(f.sample({2, 0, 2, 10, 8}), LevelCrossings::Result::GapCrossing);
  EXPECT_DOUBLE_EQ(f.crossing()->east, 2.0 * 3.0 / 6.0);
  EXPECT_FALSE(f.previousDepth());
  EXPECT_EQ(f.sample({3, 0, 3, 10, 9}), LevelCrossings::Result::Depth);  // settled already
  EXPECT_FALSE(f.crossing());
  f.sample({4, 0, 4, 5, 6});  // and back across: crossings are sought again
  ASSERT_TRUE(f.crossing());
  EXPECT_NEAR(f.crossing()->east, 3 + 2.0 / 3.0, 1e-12);
  EXPECT_FALSE(f.crossing()->toDeep);
}

TEST(LevelCrossings, AfterALongGapASteeringFinderTakesTheFiltersLateCrossing) {
  auto p = at7();
  p.settleAfterLongGap = false;
  LevelCrossings f(p);
  f.sample({0, 0, 0, 4, 4});
  for (int x = 1; x <= 25; ++x) f.noReturn(0, x);
  EXPECT_FALSE(f.bridging());
  EXPECT_FALSE(f.previousDepth());  // the chain starts afresh at the next return
  EXPECT_EQ(f.sample({26, 0, 26, 14, 5}), LevelCrossings::Result::Depth);
  EXPECT_FALSE(f.crossing());
  f.sample({27, 0, 27, 14, 9});
  ASSERT_TRUE(f.crossing());
  EXPECT_DOUBLE_EQ(f.crossing()->east, 26.5);
}

}  // namespace
}  // namespace afm::mapping
