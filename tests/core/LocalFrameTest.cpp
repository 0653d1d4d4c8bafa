#include "afm/core/LocalFrame.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace afm {
namespace {

TEST(LocalFrame, PointAndZoneStartAtTheOrigin) {
  const Point2 p;
  EXPECT_EQ(p.north, 0);
  EXPECT_EQ(p.east, 0);
  const Zone z;
  EXPECT_EQ(z.south, 0);
  EXPECT_EQ(z.north, 0);
  EXPECT_EQ(z.west, 0);
  EXPECT_EQ(z.east, 0);
  // A zone of one point contains it.
  EXPECT_TRUE(z.contains(0, 0));
  EXPECT_FALSE(z.contains(1e-9, 0));
}

TEST(LocalFrame, ZoneIsWrittenSouthNorthWestEast) {
  // The order of a mission's south_lim, north_lim, west_lim, east_lim.
  const Zone z{200, 1600, 300, 2000};
  EXPECT_EQ(z.south, 200);
  EXPECT_EQ(z.north, 1600);
  EXPECT_EQ(z.west, 300);
  EXPECT_EQ(z.east, 2000);
  const Point2 p{12.5, -3};
  EXPECT_EQ(p.north, 12.5);
  EXPECT_EQ(p.east, -3);
}

TEST(LocalFrame, ZoneContainsItsInsideAndEdges) {
  const Zone z{200, 1600, 300, 2000};
  EXPECT_TRUE(z.contains(900, 1000));
  for (double n : {200.0, 1600.0}) {
    for (double e : {300.0, 2000.0}) EXPECT_TRUE(z.contains(n, e)) << n << ", " << e;  // corners
  }
  EXPECT_TRUE(z.contains(200, 1000));  // south edge
  EXPECT_TRUE(z.contains(900, 2000));  // east edge
  EXPECT_FALSE(z.contains(199.999, 1000));
  EXPECT_FALSE(z.contains(1600.001, 1000));
  EXPECT_FALSE(z.contains(900, 299.999));
  EXPECT_FALSE(z.contains(900, 2000.001));
  // North and east are not swapped: (north 250, east 1800) is inside, (1800, 250) is not.
  EXPECT_TRUE(z.contains(250, 1800));
  EXPECT_FALSE(z.contains(1800, 250));
  EXPECT_FALSE(z.contains(std::nan(""), 1000));
}

TEST(LocalFrame, AnInvertedZoneContainsNothing) {
  const Zone z{10, 0, 0, 10};
  EXPECT_FALSE(z.contains(5, 5));
  EXPECT_FALSE(z.contains(0, 0));
  EXPECT_FALSE(z.contains(10, 10));
}

TEST(LocalFrame, ZoneCentreIsTheMidpointOfItsLimits) {
  const Point2 c = Zone{200, 1600, 300, 2000}.centre();
  EXPECT_DOUBLE_EQ(c.north, 900);
  EXPECT_DOUBLE_EQ(c.east, 1150);
  const Point2 d = Zone{-100, -50, -30, 10}.centre();
  EXPECT_DOUBLE_EQ(d.north, -75);
  EXPECT_DOUBLE_EQ(d.east, -10);
}

TEST(LocalFrame, FarthestCornerFromAPoint) {
  const Zone z{0, 300, 0, 400};
  // From the centre every corner is half the diagonal away: 250 m.
  EXPECT_DOUBLE_EQ(z.farthestCornerFrom(z.centre()), 250);
  // From a corner, the opposite one: the whole diagonal.
  EXPECT_DOUBLE_EQ(z.farthestCornerFrom({0, 0}), 500);
  EXPECT_DOUBLE_EQ(z.farthestCornerFrom({300, 400}), 500);
  // From inside, off centre: the corner (300, 400) from (30, 40) is 270 by 360, 450 m.
  EXPECT_DOUBLE_EQ(z.farthestCornerFrom({30, 40}), 450);
  // From outside, south-west of the zone: the north-east corner, 600 by 800, 1000 m.
  EXPECT_DOUBLE_EQ(z.farthestCornerFrom({-300, -400}), 1000);
  // A search about c out to that radius covers the zone: every corner is within it.
  const Point2 c{-20, 170};
  const double r = z.farthestCornerFrom(c);
  for (double n : {z.south, z.north}) {
    for (double e : {z.west, z.east}) EXPECT_LE(std::hypot(n - c.north, e - c.east), r);
  }
  EXPECT_DOUBLE_EQ(r, std::hypot(320, 230));
}

}  // namespace
}  // namespace afm
