// Rebuilding the mapped isobath: edgels between pings, their spatial chaining, and marching
// squares over cell mean depths, on inputs whose crossings are known exactly.
#include "afm/analysis/ContourRecon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace afm::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(FindEdgels, InterpolatesTimeAndPositionBetweenTheTwoPings) {
  // Eastward at 1 m/s over a bottom deepening 0.5 m per metre: 6 m at t = 0, 7 m at t = 2.
  std::vector<PingSample> p;
  for (int i = 0; i <= 6; ++i) p.push_back({1.0 * i, 10.0, 100.0 + i, 6.0 + 0.5 * i});
  p.push_back({7.0, 10.0, 107.0, 6.5});  // and back up past the level
  const auto e = findEdgels(p, 7.2, 5.0);
  ASSERT_EQ(e.size(), 2U);
  EXPECT_NEAR(e[0].t, 2.4, 1e-12);
  EXPECT_NEAR(e[0].east, 102.4, 1e-12);
  EXPECT_DOUBLE_EQ(e[0].north, 10.0);
  EXPECT_EQ(e[0].ping, 2U);
  EXPECT_TRUE(e[0].deepening);
  EXPECT_EQ(e[1].ping, 6U);
  EXPECT_FALSE(e[1].deepening);
  EXPECT_NEAR(e[1].east, 106.0 + 1.8 / 2.5, 1e-12);
}

TEST(FindEdgels, ADepthAtTheLevelCountsDeepAndFarPairsGiveNone) {
  const std::vector<PingSample> p = {{0, 0, 0, 6.0}, {1, 0, 1, 7.0}, {2, 0, 2, 7.5}, {3, 0, 50, 6.0}};
  const auto e = findEdgels(p, 7.0, 10.0);
  ASSERT_EQ(e.size(), 1U);  // 6 → 7 crosses at the second ping; 7.5 → 6 is 48 m apart
  EXPECT_DOUBLE_EQ(e[0].east, 1.0);
}

// A wall crossed in a blind band: shoal (4 m) returns up to east 10, none from 11 to 29, deep
// (14 m) returns from east 30 on; the filter is a window of 5 returns, so its first depths
// after the gap still average the shoal ones and cross 7 m only at east 31.
std::vector<PingSample> wallAcrossAGap(double gapEndEast) {
  std::vector<double> window;
  std::vector<PingSample> p;
  auto add = [&](double east, double raw, bool afterGap) {
    window.push_back(raw);
    if (window.size() > 5) window.erase(window.begin());
    double sum = 0;
    for (double v : window) sum += v;
    p.push_back({east, 0.0, east, sum / static_cast<double>(window.size()), raw, afterGap});
  };
  for (int i = 0; i <= 10; ++i) add(i, 4.0, false);
  for (int i = 0; i <= 8; ++i) add(gapEndEast + i, 14.0, i == 0);
  p[11].gapM = gapEndEast - 1 - 10;  // the last ping without a return, at gapEndEast - 1
  return p;
}

TEST(FindEdgels, AGapOfNoReturnsIsBridgedFromTheLastFilteredDepthToTheFirstReturn) {
  const auto p = wallAcrossAGap(30);
  // The crossing lies between east 10 (4 m, filtered) and east 30 (14 m, this return alone):
  // 0.3 of the way. The window's own crossing (6 → 8 m between east 30 and 31) is its lag
  // and gives none.
  const auto e = findEdgels(p, 7.0, 15.0);
  ASSERT_EQ(e.size(), 1U);
  EXPECT_NEAR(e[0].east, 16.0, 1e-9);
  EXPECT_TRUE(e[0].deepening);
  EXPECT_EQ(e[0].ping, 10U);
  // Without the raw depths (samples from elsewhere than pings.csv), the filtered depths alone.
  auto filteredOnly = p;
  for (auto& s : filteredOnly) s.afterGap = false;
  const auto f = findEdgels(filteredOnly, 7.0, 15.0);
  ASSERT_EQ(f.size(), 1U);
  EXPECT_GT(f[0].east, 30.0);
}

TEST(FindEdgels, AGapLongerThanTwiceThePairLimitGivesNoCrossingNorTheWindowsLag) {
  // Pings without a return up to 19 m from the last return: bridged at a pair limit of 10 m,
  // not at 9 m; the lagging crossing is skipped either way.
  EXPECT_EQ(findEdgels(wallAcrossAGap(30), 7.0, 10.0).size(), 1U);
  EXPECT_TRUE(findEdgels(wallAcrossAGap(30), 7.0, 9.0).empty());
}

TEST(FindEdgels, AGapWithTheSameSideOnBothEndsChangesNothing) {
  // Shoal before and after the gap: the filtered depths' own crossing later still counts.
  std::vector<PingSample> p = {
      {0, 0, 0, 5.0, 5.0, false}, {1, 0, 1, 5.0, 5.0, false}, {5, 0, 5, 5.5, 6.0, true}, {6, 0, 6, 8.0, 10.5, false}};
  const auto e = findEdgels(p, 7.0, 10.0);
  ASSERT_EQ(e.size(), 1U);
  EXPECT_NEAR(e[0].east, 5.6, 1e-9);
}

TEST(PingSamples, AGapKeepsHowFarItsFarthestPingLayFromTheSampleBefore) {
  PingSamples s;
  s.add(0, 0, 0, 5, 5, true);
  s.add(1, 0, 4, kNaN, kNaN, false);        // no return, 4 m on
  s.add(2, 3, 4, kNaN, kNaN, false);        // 5 m from the sample
  s.add(3, kNaN, kNaN, kNaN, kNaN, false);  // no position: does not count
  s.add(4, 0, 2, 6, 6, true);
  s.add(5, 0, 3, 6, 6, true);
  ASSERT_EQ(s.samples().size(), 3U);
  EXPECT_TRUE(s.samples()[1].afterGap);
  EXPECT_DOUBLE_EQ(s.samples()[1].gapM, 5.0);
  EXPECT_FALSE(s.samples()[2].afterGap);
  EXPECT_DOUBLE_EQ(s.samples()[2].gapM, 0.0);
}

std::vector<Edgel> ringEdgels(double r, int n, unsigned seed) {
  std::vector<Edgel> e;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    Edgel x;
    x.north = r * std::sin(a);
    x.east = r * std::cos(a);
    e.push_back(x);
  }
  // Times in a shuffled order: chaining must follow space, not time.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  for (int i = 0; i < n; ++i) e[order[i]].t = i;
  return e;
}

TEST(ChainEdgels, ARingOfEdgelsInShuffledTimeOrderBecomesOneClosedLine) {
  const auto e = ringEdgels(50, 60, 3);  // 5.2 m apart
  std::size_t isolated = 99;
  const auto lines = chainEdgels(e, 8.0, &isolated);
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(isolated, 0U);
  EXPECT_TRUE(lines[0].closed);
  EXPECT_EQ(lines[0].edgels, 60U);
  ASSERT_EQ(lines[0].points.size(), 61U);
  const double chord = 2 * 50 * std::sin(std::numbers::pi / 60);
  EXPECT_NEAR(lines[0].lengthM, 60 * chord, 1e-9);
}

TEST(ChainEdgels, AGapLongerThanTheLinkDistanceBreaksTheLine) {
  std::vector<Edgel> e;
  for (int i = 0; i < 10; ++i) e.push_back({static_cast<double>(i), 0, 2.0 * i, 0, true});  // east 0..18
  for (int i = 0; i < 10; ++i) e.push_back({10.0 + i, 0, 40.0 + 2.0 * i, 0, true});         // east 40..58
  e.push_back({30, 500, 500, 0, true});                                                     // alone
  std::size_t isolated = 0;
  const auto lines = chainEdgels(e, 5.0, &isolated);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(isolated, 1U);
  EXPECT_FALSE(lines[0].closed);
  EXPECT_EQ(lines[0].edgels, 10U);
  EXPECT_DOUBLE_EQ(lines[0].lengthM, 18.0);
  EXPECT_DOUBLE_EQ(lines[1].lengthM, 18.0);
  EXPECT_EQ(chainEdgels(e, 25.0).size(), 1U);  // now the 22 m gap is bridged
}

TEST(ChainEdgels, CrossingsUpToTheTrackersChordApartAreOneLineAtTheDefaultLink) {
  // Contour tracking across a wall too steep for returns crosses it straight and loops back:
  // its crossings lie 30 to 40 m apart along the contour. At the default link of 10 m cells
  // (40 m, the tracker's chord) they make one line; at three cells (30 m) none is joined.
  EXPECT_DOUBLE_EQ(defaultEdgelLinkM(10.0), 40.0);
  EXPECT_DOUBLE_EQ(defaultEdgelLinkM(5.0), 40.0);
  EXPECT_DOUBLE_EQ(defaultEdgelLinkM(20.0), 60.0);  // three cells when they are larger
  EXPECT_DOUBLE_EQ(defaultEdgelLinkM(std::nullopt), 40.0);
  std::vector<Edgel> e;
  for (int i = 0; i < 8; ++i) e.push_back({static_cast<double>(i), (i % 2) * 3.0, 37.0 * i, 0, i % 2 == 0});
  std::size_t isolated = 99;
  const auto lines = chainEdgels(e, defaultEdgelLinkM(10.0), &isolated);
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0].edgels, 8U);
  EXPECT_EQ(isolated, 0U);
  EXPECT_TRUE(chainEdgels(e, 30.0, &isolated).empty());
  EXPECT_EQ(isolated, 8U);
}

mapping::GridSpec grid(int rows, int cols) {
  mapping::GridSpec g;
  g.southM = 100;
  g.westM = -50;
  g.cellM = 10;
  g.rows = rows;
  g.cols = cols;
  return g;
}

TEST(GridIsolines, APlaneGivesOneStraightLineWithTheDeepSideOnItsRight) {
  // depth = 5 + 0.1·(east + 50): centres at east −45, −35, …; 7 m at east = −30.
  const auto g = grid(5, 6);
  std::vector<double> d(g.cellCount());
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) d[g.index({r, c})] = 5 + 0.1 * (g.centre({r, c}).east + 50);
  const auto lines = gridIsolines(g, d, 7.0);
  ASSERT_EQ(lines.size(), 1U);
  const auto& l = lines[0];
  EXPECT_FALSE(l.closed);
  ASSERT_EQ(l.points.size(), 5U);
  EXPECT_EQ(l.edgels, 5U);
  for (const auto& p : l.points) EXPECT_NEAR(p.east, -30.0, 1e-12);
  // Deeper to the east: walking north keeps it on the right.
  EXPECT_DOUBLE_EQ(l.points.front().north, 105.0);
  EXPECT_DOUBLE_EQ(l.points.back().north, 145.0);
  EXPECT_NEAR(l.lengthM, 40.0, 1e-12);
}

TEST(GridIsolines, AnUnvisitedCellBreaksTheLineAroundIt) {
  const auto g = grid(5, 6);
  std::vector<double> d(g.cellCount());
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) d[g.index({r, c})] = 5 + 0.1 * (g.centre({r, c}).east + 50);
  d[g.index({2, 1})] = kNaN;  // the squares of rows 1–2 and 2–3 next to it give nothing
  const auto lines = gridIsolines(g, d, 7.0);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_NEAR(lines[0].lengthM, 10.0, 1e-12);
  EXPECT_NEAR(lines[1].lengthM, 10.0, 1e-12);
}

TEST(GridIsolines, ADeepCellAmongShallowOnesIsAClockwiseRing) {
  const auto g = grid(3, 3);
  std::vector<double> d(g.cellCount(), 6.0);
  d[g.index({1, 1})] = 8.0;
  const auto lines = gridIsolines(g, d, 7.0);
  ASSERT_EQ(lines.size(), 1U);
  const auto& l = lines[0];
  EXPECT_TRUE(l.closed);
  ASSERT_EQ(l.points.size(), 5U);
  EXPECT_EQ(l.edgels, 4U);
  double area2 = 0;  // twice the signed area in (east, north): negative when clockwise
  for (std::size_t i = 1; i < l.points.size(); ++i)
    area2 += l.points[i - 1].east * l.points[i].north - l.points[i].east * l.points[i - 1].north;
  EXPECT_LT(area2, 0);
  const auto c = g.centre({1, 1});
  for (const auto& p : l.points) EXPECT_NEAR(std::hypot(p.north - c.north, p.east - c.east), 5.0, 1e-12);
}

TEST(GridIsolines, SaddlesFollowTheMeanOfTheFourCorners) {
  const auto g = grid(2, 2);
  // SW and NE deep, SE and NW shallow.
  std::vector<double> deepMean = {8.5, 6.0, 6.0, 8.5};  // mean 7.25: the deep corners join
  auto lines = gridIsolines(g, deepMean, 7.0);
  ASSERT_EQ(lines.size(), 2U);
  // Each line cuts off one shallow corner (SE at east 5/north 105, NW at −45/115... of the grid).
  const auto se = g.centre({0, 1}), nw = g.centre({1, 0});
  auto nearCorner = [](const ReconLine& l, const Point2& p) {
    return std::hypot(l.points[0].north - p.north, l.points[0].east - p.east) < 10;
  };
  EXPECT_TRUE((nearCorner(lines[0], se) && nearCorner(lines[1], nw)) ||
              (nearCorner(lines[0], nw) && nearCorner(lines[1], se)));
  std::vector<double> shallowMean = {7.5, 5.0, 5.0, 7.5};  // mean 6.25: the deep corners are cut off
  lines = gridIsolines(g, shallowMean, 7.0);
  ASSERT_EQ(lines.size(), 2U);
  const auto sw = g.centre({0, 0}), ne = g.centre({1, 1});
  EXPECT_TRUE((nearCorner(lines[0], sw) && nearCorner(lines[1], ne)) ||
              (nearCorner(lines[0], ne) && nearCorner(lines[1], sw)));
}

}  // namespace
}  // namespace afm::analysis
