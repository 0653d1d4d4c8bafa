#include "afm/mapping/PingMapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace afm::mapping {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! Pings every metre along north = 5 from east = −5 to 104 over a bottom 5 + 0.05·east
//! deep: the 7 m contour is at east = 40, the border of cells 3 and 4 of the first row.
std::vector<PingSample> alongARow() {
  std::vector<PingSample> pings;
  for (int e = -5; e <= 104; ++e) {
    const double d = 5 + 0.05 * (e + 0.5);
    pings.push_back({static_cast<double>(e + 5), 5.0, e + 0.5, d, d});
  }
  return pings;
}

DetectParams contourAt7() {
  DetectParams p;
  p.type = DetectType::Contour;
  p.threshM = 7.0;
  return p;
}

TEST(PingMapper, MapsTheCrossingCellAndVisitsOnlyInsideTheZone) {
  const PingMap m = mapPings(alongARow(), Zone{0, 20, 0, 100}, 10, contourAt7());
  EXPECT_EQ(m.maps.spec().rows, 2);
  EXPECT_EQ(m.maps.spec().cols, 10);
  // The filtered depth crosses 7 m between the pings at east 39.5 and 40.5: cell (0, 4).
  ASSERT_EQ(m.maps.featureCellCount(), 1U);
  EXPECT_TRUE(m.maps.isFeature({0, 4}));
  ASSERT_EQ(m.hits.size(), 1U);
  EXPECT_DOUBLE_EQ(m.hits[0][0], 45.0);  // the ping at east 40.5
  EXPECT_DOUBLE_EQ(m.hits[0][1], 1.0);
  for (int c = 0; c < 10; ++c)
    EXPECT_EQ(m.maps.visits({0, c}), 10) << c;  // the pings at east < 0 or > 100 visit nothing
  EXPECT_EQ(m.maps.visits({1, 0}), 0);
}

TEST(PingMapper, APingWithoutAReturnFeedsNothing) {
  auto pings = alongARow();
  for (auto& p : pings) {
    if (p.east > 35 && p.east < 45) p.rawDepthM = kNaN;  // the crossing falls in a dropout
  }
  const PingMap m = mapPings(pings, Zone{0, 20, 0, 100}, 10, contourAt7());
  // The detector sees 6.775 m at east 34.5 and then 7.275 m at east 45.5: a crossing,
  // reported at the first ping past it, in cell (0, 4).
  ASSERT_EQ(m.maps.featureCellCount(), 1U);
  EXPECT_TRUE(m.maps.isFeature({0, 4}));
  EXPECT_EQ(m.maps.visits({0, 4}), 10);  // a dropout still visits its cell
  EXPECT_EQ(m.maps.depthCount({0, 4}), 5);
}

TEST(PingMapper, RegionModeMarksEveryCellPastTheThreshold) {
  DetectParams p = contourAt7();
  p.type = DetectType::Depth;
  p.follow = FollowMode::Region;
  const PingMap m = mapPings(alongARow(), Zone{0, 20, 0, 100}, 10, p);
  EXPECT_EQ(m.maps.featureCellCount(), 6U);  // cells 4..9 (east 40-100) are deeper than 7 m
  EXPECT_FALSE(m.maps.isFeature({0, 3}));
  EXPECT_TRUE(m.maps.isFeature({0, 9}));
}

}  // namespace
}  // namespace afm::mapping
