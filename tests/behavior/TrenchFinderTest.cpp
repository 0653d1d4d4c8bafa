#include "afm/behavior/TrenchFinder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace afm::behavior {
namespace {

TEST(TrenchFinder, DefaultSearchStartIsThatOfFigure3_21) {
  // East-west zone (1800 m wide, 1400 m tall): halfway between the north and south
  // limits, and as far from the western end.
  const Point2 ew = defaultSearchStart(Zone{200, 1600, 200, 2000});
  EXPECT_DOUBLE_EQ(ew.north, 900);
  EXPECT_DOUBLE_EQ(ew.east, 900);
  // North-south zone: halfway between west and east, as far from the southern end.
  const Point2 ns = defaultSearchStart(Zone{0, 1000, 0, 400});
  EXPECT_DOUBLE_EQ(ns.north, 200);
  EXPECT_DOUBLE_EQ(ns.east, 200);
}

//! Drives the behavior with a kinematic vehicle over an analytic bottom whose 7 m contour
//! is the line east = 505 (deeper to the east), through the middle of column 20, pinging at every step.
struct Sortie {
  TrenchFinder tf;
  double north, east, heading = 0;
  std::vector<Event> events;
  Sortie(TrenchFinderParams p, double n, double e) : tf(2, std::move(p), RandomStream(3)), north(n), east(e) {}
  void fly(int steps) {
    for (int k = 0; k < steps; ++k) {
      Perception pr;
      pr.timeS = k * 0.2;
      pr.north = north;
      pr.east = east;
      pr.headingRad = heading;
      pr.newPing = true;
      const double depth = 7.0 + (east - 505.0) * 0.05;
      pr.bottomDepthM = depth;
      pr.rawBottomDepthM = depth;
      const Request r = tf.step(pr, events);
      if (r.headingRad) heading = *r.headingRad;
      north += 0.28 * std::cos(heading);  // 1.4 m/s at 5 Hz
      east += 0.28 * std::sin(heading);
    }
  }
};

TrenchFinderParams contourParams() {
  TrenchFinderParams p;
  p.zone = Zone{0, 400, 300, 700};
  p.cellM = 10;
  p.detect.type = mapping::DetectType::Contour;
  p.detect.threshM = 7.0;
  p.searchStart = Point2{200, 450};
  p.searchIntervalM = 5;
  return p;
}

TEST(TrenchFinder, FindsAndFollowsAStraightContour) {
  Sortie run(contourParams(), 200, 350);
  run.fly(20000);  // 4000 s
  const auto& maps = run.tf.maps();
  // Every feature cell lies in the contour's column (east 500-510) or, for crossings
  // reported at the first ping past the line, just beside it.
  ASSERT_GT(maps.featureCellCount(), 0U);
  int onLine = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      if (!maps.isFeature({r, c})) continue;
      EXPECT_TRUE(c >= 19 && c <= 21) << "feature cell at column " << c;
      if (c == 20) ++onLine;
    }
  }
  // The contour crosses all 40 rows of the zone. A cell the vehicle passes without
  // crossing the contour there is visited and never a candidate again, so some rows are
  // missed (thesis §3.7: candidates are unvisited cells); most are found.
  int rowsFound = 0;
  for (int r = 0; r < maps.spec().rows; ++r) rowsFound += maps.isFeature({r, 20}) ? 1 : 0;
  EXPECT_GE(rowsFound, 24);
  bool followed = false, waypoint = false;
  for (const auto& e : run.events) {
    followed = followed || e.detail.find("-> follow") != std::string::npos;
    waypoint = waypoint || e.detail.find("-> waypoint") != std::string::npos;
  }
  EXPECT_TRUE(followed);
  EXPECT_TRUE(waypoint);
  EXPECT_FALSE(run.tf.hits().empty());
}

TEST(TrenchFinder, StartsByTransitToTheSearchStart) {
  Sortie run(contourParams(), 50, 320);
  run.fly(2);
  ASSERT_GE(run.events.size(), 2U);
  EXPECT_EQ(run.events[1].detail, "delay -> transit: to the search start (200.0, 450.0)");
  EXPECT_EQ(run.tf.state(), "transit");
}

}  // namespace
}  // namespace afm::behavior
