#include "afm/behavior/Patterns.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/Random.hpp"
#include "afm/core/Units.hpp"

namespace afm::behavior {
namespace {

constexpr double kStep = 1.4;  // the kinematic point vehicle's move per control step, m

double dist(Point2 a, Point2 b) {
  return std::hypot(a.north - b.north, a.east - b.east);
}
double bearingOf(Point2 from, Point2 to) {
  return wrapTwoPi(std::atan2(to.east - from.east, to.north - from.north));
}
Point2 move(Point2 p, double heading, double d = kStep) {
  return {p.north + d * std::cos(heading), p.east + d * std::sin(heading)};
}
//! How far p lies outside the zone (0 inside).
double outside(const Zone& z, Point2 p) {
  const double dn = std::max({z.south - p.north, 0.0, p.north - z.north});
  const double de = std::max({z.west - p.east, 0.0, p.east - z.east});
  return std::hypot(dn, de);
}
Perception at(Point2 p, double t) {
  Perception per;
  per.timeS = t;
  per.north = p.north;
  per.east = p.east;
  return per;
}

// The thesis' search zone (figure 3-21).
const Zone kThesisZone{200, 1600, 200, 2000};

// ------------------------------------------------------------------------------------------ Path

TEST(Path, ArcLengthParametrisationOfAnLShape) {
  const Path path({{0, 0}, {0, 10}, {10, 10}});  // 10 m east, then 10 m north
  EXPECT_DOUBLE_EQ(path.length(), 20);
  const auto expectAt = [&](double s, double n, double e) {
    const Point2 p = path.at(s);
    EXPECT_DOUBLE_EQ(p.north, n) << "s = " << s;
    EXPECT_DOUBLE_EQ(p.east, e) << "s = " << s;
  };
  expectAt(0, 0, 0);
  expectAt(2.5, 0, 2.5);
  expectAt(10, 0, 10);
  expectAt(15, 5, 10);
  expectAt(20, 10, 10);
  expectAt(-3, 0, 0);    // clamped
  expectAt(99, 10, 10);  // clamped
}

TEST(Path, ProjectFindsTheNearestPointInTheWindow) {
  const Path path({{0, 0}, {0, 10}, {10, 10}});
  EXPECT_DOUBLE_EQ(path.project({3, 4}, 0, 20), 4);      // foot (0, 4) at 3 m beats (3, 10) at 6 m
  EXPECT_DOUBLE_EQ(path.project({3, 4}, 5, 20), 5);      // the window starts past the foot
  EXPECT_DOUBLE_EQ(path.project({3, 4}, 12, 20), 13);    // only the northward leg: foot (3, 10)
  EXPECT_DOUBLE_EQ(path.project({3, 4}, 0, 2), 2);       // the window ends before the foot
  EXPECT_DOUBLE_EQ(path.project({-5, 30}, 0, 20), 10);   // the corner
  EXPECT_DOUBLE_EQ(path.project({50, 50}, 0, 20), 20);   // beyond the end
  EXPECT_DOUBLE_EQ(path.project({50, 50}, -4, 99), 20);  // limits clamped to [0, length]
  EXPECT_DOUBLE_EQ(path.project({3, 4}, 7, 6), 7);       // to < from: just `from`
}

TEST(Path, ProjectPrefersTheEarliestOfEquallyNearPoints) {
  const Path u({{0, 0}, {0, 10}, {10, 10}, {10, 0}});  // east, north, west: a U round (5, 5)
  EXPECT_DOUBLE_EQ(u.project({5, 5}, 0, 30), 5);
  EXPECT_DOUBLE_EQ(u.project({5, 5}, 6, 30), 15);
  EXPECT_DOUBLE_EQ(u.project({5, 5}, 16, 30), 25);
}

TEST(Path, RepeatedPointsAndDegeneratePaths) {
  const Path dup({{0, 0}, {0, 0}, {0, 10}, {0, 10}, {10, 10}});
  EXPECT_DOUBLE_EQ(dup.length(), 20);
  EXPECT_DOUBLE_EQ(dup.at(5).east, 5);
  EXPECT_DOUBLE_EQ(dup.at(15).north, 5);
  EXPECT_DOUBLE_EQ(dup.project({3, 4}, 0, 20), 4);
  EXPECT_EQ(dup.segmentAt(0), 1u);   // the zero-length segment 0 is skipped
  EXPECT_EQ(dup.segmentAt(10), 3u);  // a vertex belongs to the segment it starts
  EXPECT_EQ(dup.segmentAt(20), 3u);  // the end: the last segment of positive length

  const Path empty;
  EXPECT_DOUBLE_EQ(empty.length(), 0);
  EXPECT_DOUBLE_EQ(empty.at(3).north, 0);
  EXPECT_DOUBLE_EQ(empty.project({1, 1}, 0, 1), 0);
  const Path one({{4, 7}});
  EXPECT_DOUBLE_EQ(one.length(), 0);
  EXPECT_DOUBLE_EQ(one.at(3).east, 7);
  EXPECT_DOUBLE_EQ(one.project({1, 1}, 0, 1), 0);
}

// ---------------------------------------------------------------------------------------- Spiral

//! The radii at which the path crosses the ray from c on bearing phi, ascending.
std::vector<double> rayCrossings(const Path& path, Point2 c, double phi) {
  const double un = std::cos(phi), ue = std::sin(phi);
  std::vector<double> radii;
  const auto& p = path.points();
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    // Signed distances of the ends from the ray's line; a sign change is a crossing.
    const double a = (p[i].north - c.north) * ue - (p[i].east - c.east) * un;
    const double b = (p[i + 1].north - c.north) * ue - (p[i + 1].east - c.east) * un;
    if (!(a < 0 && b >= 0) && !(a > 0 && b <= 0)) continue;
    const double f = a / (a - b);
    const Point2 x{p[i].north + f * (p[i + 1].north - p[i].north), p[i].east + f * (p[i + 1].east - p[i].east)};
    const double along = (x.north - c.north) * un + (x.east - c.east) * ue;
    if (along > 1e-9) radii.push_back(along);
  }
  std::sort(radii.begin(), radii.end());
  return radii;
}

TEST(Spiral, LapsAreTwoPiTimesTheIntervalApart) {
  const Point2 c{500, 800};
  const double b = 2.5;  // the thesis' search interval: laps 15.71 m apart
  const Path path = spiralPath(c, b, 120, 2.0);
  for (double phi : {0.0, 0.7, 1.9, 3.3, 4.4, 5.9}) {
    const std::vector<double> r = rayCrossings(path, c, phi);
    ASSERT_GE(r.size(), 6u) << phi;
    for (std::size_t i = 1; i < r.size(); ++i) {
      if (r[i - 1] < 2 * kPi * b) continue;  // the first lap's chords sag the most
      // A chord sags inside the curve by at most step²/(8 r) ≈ 0.03 m.
      EXPECT_NEAR(r[i] - r[i - 1], 2 * kPi * b, 0.04) << "bearing " << phi << ", lap " << i;
    }
  }
}

TEST(Spiral, StartsAtTheCentreWithEqualChordsAndEndsAtTheRadius) {
  const Point2 c{-30, 45};
  const double b = 2.5, step = 2.0, maxR = 100;
  const Path path = spiralPath(c, b, maxR, step);
  const auto& p = path.points();
  ASSERT_GT(p.size(), 100u);
  EXPECT_DOUBLE_EQ(p.front().north, c.north);
  EXPECT_DOUBLE_EQ(p.front().east, c.east);
  for (std::size_t i = 0; i + 2 < p.size(); ++i) EXPECT_NEAR(dist(p[i], p[i + 1]), step, 1e-9) << i;
  const double last = dist(p[p.size() - 2], p.back());
  EXPECT_GT(last, 0);
  EXPECT_LE(last, step + 1e-9);
  EXPECT_NEAR(dist(p.back(), c), maxR, 1e-9);
  // Every vertex lies on r = b·θ with θ its unwrapped bearing from the centre.
  double theta = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (i > 1) {
      theta += wrapPi(bearingOf(c, p[i]) - bearingOf(c, p[i - 1]));
    } else {
      theta = bearingOf(c, p[1]);
    }
    ASSERT_NEAR(dist(c, p[i]), b * theta, 1e-6) << i;
  }
  // Arc length of r = bθ out to θ: (b/2)(θ√(1+θ²) + asinh θ); chords are a little shorter.
  const double t = maxR / b;
  const double arc = b / 2 * (t * std::sqrt(1 + t * t) + std::asinh(t));
  EXPECT_LT(path.length(), arc);
  EXPECT_GT(path.length(), arc - 1.0);
}

TEST(Spiral, TurnsClockwiseSeenFromAbove) {
  const Point2 c{0, 0};
  const Path path = spiralPath(c, 2.5, 60, 2.0);
  const auto& p = path.points();
  // The bearing from the centre grows at every vertex (north → east → south → west).
  for (std::size_t i = 2; i < p.size(); ++i) {
    const double turn = wrapPi(bearingOf(c, p[i]) - bearingOf(c, p[i - 1]));
    EXPECT_GT(turn, 0) << i;
  }
  // The first point after the centre lies on bearing step/b (its chord is r = b·θ = step).
  EXPECT_NEAR(bearingOf(c, p[1]), 2.0 / 2.5, 1e-12);
}

TEST(Spiral, RejectsParametersThatGiveNoPath) {
  EXPECT_THROW(spiralPath({0, 0}, 0, 100), SimulationError);
  EXPECT_THROW(spiralPath({0, 0}, 2.5, 100, 0), SimulationError);
  EXPECT_THROW(spiralPath({0, 0}, 2.5, -1), SimulationError);
  EXPECT_EQ(spiralPath({3, 4}, 2.5, 0).points().size(), 1u);
}

// ------------------------------------------------------------------------------------- Lawnmower

TEST(Lawnmower, ThesisZoneHas140EastWestLanes) {
  const Path path = lawnmowerPath(kThesisZone, 10, 0, {0, 0});
  const auto& p = path.points();
  ASSERT_EQ(p.size(), 280u);
  // 140 lanes of 1800 m and 139 legs of 10 m along the zone edge; every value is an
  // integer, so the sum is exact.
  EXPECT_EQ(path.length(), 140.0 * 1800 + 139.0 * 10);
  // Starts at the corner nearest (0, 0), the south-west one, on the first lane.
  EXPECT_EQ(p.front().north, 205);
  EXPECT_EQ(p.front().east, 200);
  for (std::size_t lane = 0; lane < 140; ++lane) {
    const Point2 a = p[2 * lane], b = p[2 * lane + 1];
    EXPECT_EQ(a.north, 205.0 + 10.0 * static_cast<double>(lane)) << lane;
    EXPECT_EQ(b.north, a.north) << lane;  // east-west
    // Boustrophedon: even lanes eastward, odd lanes westward.
    EXPECT_EQ(a.east, lane % 2 == 0 ? 200 : 2000) << lane;
    EXPECT_EQ(b.east, lane % 2 == 0 ? 2000 : 200) << lane;
    if (lane + 1 < 140) {
      EXPECT_EQ(p[2 * lane + 2].east, b.east) << lane;  // the leg runs along the edge
    }
  }
  EXPECT_EQ(p.back().north, 1595);  // the last lane 5 m inside the northern limit
  EXPECT_EQ(p.back().east, 200);
}

TEST(Lawnmower, StartsAtTheCornerNearestTheStart) {
  struct Case {
    Point2 start;
    double firstNorth, firstEast, secondEast;
  };
  for (const Case& c :
       {Case{{0, 0}, 205, 200, 2000}, Case{{0, 5000}, 205, 2000, 200}, Case{{1700, 2100}, 1595, 2000, 200},
        Case{{1500, 300}, 1595, 200, 2000}, Case{{900, 1100}, 205, 200, 2000} /* the centre: ties go south-west */}) {
    const Path path = lawnmowerPath(kThesisZone, 10, 0, c.start);
    const auto& p = path.points();
    ASSERT_EQ(p.size(), 280u);
    EXPECT_EQ(p[0].north, c.firstNorth);
    EXPECT_EQ(p[0].east, c.firstEast);
    EXPECT_EQ(p[1].north, c.firstNorth);
    EXPECT_EQ(p[1].east, c.secondEast);
    EXPECT_EQ(p[2].north, c.firstNorth == 205 ? 215 : 1585);  // lanes march away from the corner
    EXPECT_EQ(path.length(), 140.0 * 1800 + 139.0 * 10);
  }
}

TEST(Lawnmower, AxisOneForcesNorthSouthLanes) {
  const Path path = lawnmowerPath(kThesisZone, 10, 1, {0, 0});
  const auto& p = path.points();
  ASSERT_EQ(p.size(), 360u);  // 180 lanes across the 1800 m width
  EXPECT_EQ(path.length(), 180.0 * 1400 + 179.0 * 10);
  for (std::size_t lane = 0; lane < 180; ++lane) {
    EXPECT_EQ(p[2 * lane].east, 205.0 + 10.0 * static_cast<double>(lane));
    EXPECT_EQ(p[2 * lane + 1].east, p[2 * lane].east);
    EXPECT_EQ(p[2 * lane].north, lane % 2 == 0 ? 200 : 1600);
  }
  // Axis 2 forces east-west lanes, the long axis here anyway.
  EXPECT_EQ(lawnmowerPath(kThesisZone, 10, 2, {0, 0}).points().size(), 280u);
  // The long axis of a tall zone is north-south.
  const Path tall = lawnmowerPath(Zone{0, 300, 0, 100}, 20, 0, {0, 0});
  EXPECT_EQ(tall.points().size(), 10u);
  EXPECT_EQ(tall.points()[0].east, 10);
  EXPECT_EQ(tall.points()[1].east, 10);
  EXPECT_EQ(tall.points()[1].north, 300);
}

TEST(Lawnmower, UnevenZoneKeepsTheLastLaneInside) {
  // 1401 m across at 10 m: 141 lanes, the last moved in to 5 m from the northern limit.
  const Zone z{0, 1401, 0, 2000};
  const Path path = lawnmowerPath(z, 10, 0, {0, 0});
  const auto& p = path.points();
  ASSERT_EQ(p.size(), 282u);
  EXPECT_EQ(p[278].north, 1395);
  EXPECT_EQ(p[280].north, 1396);
  for (const Point2& q : p) EXPECT_TRUE(z.contains(q.north, q.east));
  EXPECT_DOUBLE_EQ(path.length(), 141.0 * 2000 + 1391);
  // Narrower than a lane: one lane down the middle.
  const Path narrow = lawnmowerPath(Zone{0, 6, 0, 100}, 10, 0, {0, 0});
  ASSERT_EQ(narrow.points().size(), 2u);
  EXPECT_EQ(narrow.points()[0].north, 3);
  EXPECT_EQ(narrow.length(), 100);
}

TEST(Lawnmower, RejectsParametersThatGiveNoPath) {
  EXPECT_THROW(lawnmowerPath(kThesisZone, 0, 0, {0, 0}), SimulationError);
  EXPECT_THROW(lawnmowerPath(kThesisZone, 10, 3, {0, 0}), SimulationError);
  EXPECT_THROW(lawnmowerPath(Zone{10, 0, 0, 10}, 10, 0, {0, 0}), SimulationError);
}

// ---------------------------------------------------------------------------------- Expanding box

TEST(ExpandingBox, LegsGrowEveryOtherTurnClockwise) {
  const Point2 c{100, -50};
  const Path path = expandingBoxPath(c, 10, 30);
  const auto& p = path.points();
  const std::vector<double> expected{10, 10, 20, 20, 30, 30, 40, 40, 50, 50, 60, 60};
  ASSERT_EQ(p.size(), expected.size() + 1);
  EXPECT_EQ(p[0].north, c.north);
  EXPECT_EQ(p[0].east, c.east);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(dist(p[i], p[i + 1]), expected[i], 1e-12) << "leg " << i;
    // First leg north, then each a quarter turn clockwise of the one before.
    EXPECT_NEAR(wrapPi(bearingOf(p[i], p[i + 1]) - static_cast<double>(i % 4) * kPi / 2), 0, 1e-12) << i;
    EXPECT_LE(std::abs(p[i + 1].north - c.north), 30);
    EXPECT_LE(std::abs(p[i + 1].east - c.east), 30);
  }
  EXPECT_NEAR(path.length(), 420, 1e-9);
  // The next leg (70 m north from (−30, −30)) would leave the ±30 m box.
  EXPECT_NEAR(p.back().north - c.north, -30, 1e-12);
  EXPECT_NEAR(p.back().east - c.east, -30, 1e-12);
  EXPECT_EQ(expandingBoxPath(c, 10, 9.9).points().size(), 1u);
  EXPECT_EQ(expandingBoxPath(c, 10, 10).points().size(), 5u);
  EXPECT_THROW(expandingBoxPath(c, 0, 10), SimulationError);
}

// ---------------------------------------------------------------------------------- Wagon wheel

TEST(WagonWheel, OutAndBackAlongEachSpokeClockwiseFromNorth) {
  const Point2 c{10, 20};
  const Path path = wagonWheelPath(c, 100, 8);
  const auto& p = path.points();
  ASSERT_EQ(p.size(), 17u);
  EXPECT_NEAR(path.length(), 1600, 1e-9);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(p[2 * k].north, c.north);
    EXPECT_EQ(p[2 * k].east, c.east);
    EXPECT_NEAR(dist(c, p[2 * k + 1]), 100, 1e-9);
    EXPECT_NEAR(wrapPi(bearingOf(c, p[2 * k + 1]) - static_cast<double>(k) * kPi / 4), 0, 1e-12) << k;
  }
  EXPECT_EQ(p.back().north, c.north);
  EXPECT_NEAR(p[1].north, 110, 1e-12);  // the first spoke due north
  EXPECT_NEAR(p[1].east, 20, 1e-12);
  EXPECT_NEAR(p[3].east, 20 + 100 / std::sqrt(2.0), 1e-9);  // the second north-east
  EXPECT_THROW(wagonWheelPath(c, 100, 0), SimulationError);
}

// ------------------------------------------------------------------------------ Segment clipping

TEST(ClipSegmentToZone, KeepsThePartInsideInTheSegmentsOrder) {
  const Zone z{0, 100, 0, 200};
  // Inside: unchanged.
  Path p = clipSegmentToZone({10, 20}, {90, 180}, z);
  ASSERT_EQ(p.points().size(), 2u);
  EXPECT_DOUBLE_EQ(p.points()[0].north, 10);
  EXPECT_DOUBLE_EQ(p.points()[1].east, 180);
  // Leaving through the east edge: cut there, the start kept.
  p = clipSegmentToZone({50, 150}, {50, 250}, z);
  ASSERT_EQ(p.points().size(), 2u);
  EXPECT_DOUBLE_EQ(p.points()[0].east, 150);
  EXPECT_DOUBLE_EQ(p.points()[1].east, 200);
  // Across the zone from outside to outside, diagonally: both ends cut, in order.
  p = clipSegmentToZone({-50, -50}, {150, 150}, z);
  ASSERT_EQ(p.points().size(), 2u);
  EXPECT_NEAR(p.points()[0].north, 0, 1e-12);
  EXPECT_NEAR(p.points()[0].east, 0, 1e-12);
  EXPECT_NEAR(p.points()[1].north, 100, 1e-12);
  EXPECT_NEAR(p.points()[1].east, 100, 1e-12);
  // Beside the zone, or along the line of an edge but beyond it: nothing.
  EXPECT_TRUE(clipSegmentToZone({110, 0}, {150, 200}, z).points().empty());
  EXPECT_TRUE(clipSegmentToZone({0, 210}, {0, 300}, z).points().empty());
  EXPECT_TRUE(clipSegmentToZone({-10, 300}, {120, 210}, z).points().empty());
  // Along an edge: kept (the edges belong to the zone).
  p = clipSegmentToZone({0, -20}, {0, 50}, z);
  ASSERT_EQ(p.points().size(), 2u);
  EXPECT_DOUBLE_EQ(p.points()[0].east, 0);
  EXPECT_DOUBLE_EQ(p.points()[1].east, 50);
}

// ---------------------------------------------------------------------------------- PathFollower

TEST(PathFollower, HeadsForTheCarrot) {
  PathFollower f(Path({{0, 0}, {0, 100}}), 10);  // a lane due east
  EXPECT_NEAR(f.heading(0, 0), kPi / 2, 1e-12);
  EXPECT_NEAR(f.progressM(), 0, 1e-12);
  EXPECT_NEAR(f.heading(-10, 5), kPi / 4, 1e-12);  // 10 m south of the lane: carrot (0, 15)
  EXPECT_NEAR(f.progressM(), 5, 1e-12);
  EXPECT_NEAR(f.heading(10, 5), 3 * kPi / 4, 1e-12);  // north of it: south-east
  // Forward only: a vehicle back at the start still steers for the carrot ahead.
  EXPECT_NEAR(f.heading(0, 0), kPi / 2, 1e-12);
  EXPECT_NEAR(f.progressM(), 5, 1e-12);
  // The window is [s, s + 2·lookahead]: a vehicle far ahead pulls s on by 20 m only.
  f.heading(0, 90);
  EXPECT_NEAR(f.progressM(), 25, 1e-12);
  EXPECT_FALSE(f.done());
  // A vehicle on the carrot flies the path's direction; headings are in [0, 2π).
  PathFollower west(Path({{0, 0}, {0, -10}}), 10);
  EXPECT_NEAR(west.heading(0, -10), 3 * kPi / 2, 1e-12);
  EXPECT_TRUE(west.done());
  EXPECT_THROW(PathFollower(Path({{0, 0}, {0, 1}}), 0), SimulationError);
}

TEST(PathFollower, FliesTheThesisLawnmowerOnItsLanes) {
  const Path path = lawnmowerPath(kThesisZone, 10, 0, {150, 150});
  PathFollower f(path, 8);
  Point2 v{150, 150};  // launched off the south-west corner
  double maxCrossTrack = 0;
  double lastProgress = 0;
  std::size_t checked = 0;
  int steps = 0;
  const int maxSteps = static_cast<int>(path.length() / kStep) + 2000;
  for (; steps < maxSteps && !f.done(); ++steps) {
    const double h = f.heading(v.north, v.east);
    ASSERT_GE(h, 0);
    ASSERT_LT(h, 2 * kPi);
    ASSERT_GE(f.progressM(), lastProgress);
    lastProgress = f.progressM();
    v = move(v, h);
    // On a lane (an even segment), at least 30 m from its ends: within 1 m of the lane.
    const std::size_t seg = path.segmentAt(f.progressM());
    if (seg % 2 != 0) continue;
    const Point2 a = path.points()[seg], b = path.points()[seg + 1];
    if (std::min(std::abs(v.east - a.east), std::abs(v.east - b.east)) < 30 || steps < 100) continue;
    maxCrossTrack = std::max(maxCrossTrack, std::abs(v.north - a.north));
    ++checked;
  }
  EXPECT_TRUE(f.done()) << "after " << steps << " steps";
  EXPECT_LT(steps, maxSteps);
  EXPECT_GT(checked, 150000u);
  EXPECT_LT(maxCrossTrack, 1.0);
  EXPECT_LE(dist(v, path.points().back()), 8 + kStep);
  EXPECT_NEAR(f.progressM(), path.length(), 8 + kStep);
}

// ------------------------------------------------------------------------------- PatternBehavior

TEST(PatternBehavior, ReportsPatternDoneOnceAndThenLetsGo) {
  const Path path = lawnmowerPath(Zone{0, 40, 0, 100}, 10, 0, {0, 0});
  PatternBehavior b("lawnmower", 3, path, 8, false);
  EXPECT_EQ(b.name(), "lawnmower");
  EXPECT_EQ(b.priority(), 3);
  EXPECT_EQ(b.state(), "leg 1");
  std::vector<Event> events;
  Point2 v{5, 0};
  int asked = 0, doneAt = -1;
  for (int i = 0; i < 1000; ++i) {
    const Request r = b.step(at(v, 0.5 * i), events);
    EXPECT_FALSE(r.depthM.has_value());
    EXPECT_FALSE(r.speedMps.has_value());
    if (!r.headingRad) continue;
    ++asked;
    v = move(v, *r.headingRad);
    if (doneAt < 0 && !events.empty()) {
      doneAt = i;
      EXPECT_LE(dist(v, path.points().back()), 8 + kStep);
    }
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "pattern_done");
  EXPECT_EQ(events[0].behavior, "lawnmower");
  EXPECT_DOUBLE_EQ(events[0].timeS, 0.5 * doneAt);
  EXPECT_EQ(asked, doneAt + 1);  // heading asked up to and including the step it finished
  // 430 m of path, less the cut corners and the last look-ahead.
  EXPECT_GT(asked, 380 / 1.4);
  EXPECT_EQ(b.state(), "done");
}

TEST(PatternBehavior, RepeatStartsAgainAndReportsEachTime) {
  // A closed 40 m square flown over and over: one pattern_done a lap.
  const Path square({{0, 0}, {0, 10}, {-10, 10}, {-10, 0}, {0, 0}});
  PatternBehavior b("box", 1, square, 3, true);
  std::vector<Event> events;
  Point2 v{0, 0};
  std::vector<int> doneSteps;
  std::vector<std::string> states;
  for (int i = 0; i < 400; ++i) {
    const std::size_t before = events.size();
    const Request r = b.step(at(v, i), events);
    ASSERT_TRUE(r.headingRad.has_value()) << i;
    if (events.size() > before) doneSteps.push_back(i);
    states.push_back(b.state());
    v = move(v, *r.headingRad);
  }
  // 400 steps of 1.4 m is 560 m: about 14 laps, each of about 40 m less the cut corners.
  ASSERT_GE(doneSteps.size(), 12u);
  for (const Event& e : events) EXPECT_EQ(e.kind, "pattern_done");
  for (std::size_t i = 1; i < doneSteps.size(); ++i) {
    EXPECT_GE(doneSteps[i] - doneSteps[i - 1], 20) << i;  // a lap at a time
    EXPECT_LE(doneSteps[i] - doneSteps[i - 1], 30) << i;
  }
  EXPECT_EQ(std::count(states.begin(), states.end(), "done"), 0);
  EXPECT_GT(std::count(states.begin(), states.end(), "leg 3"), 0);
}

// ------------------------------------------------------------------------------ ReactiveBehavior

struct ReactiveRun {
  std::vector<Point2> track;
  std::vector<Event> events;
  double maxOutside = 0;
  int turnsOutside = 0;
};

//! Flies the reactive search with a kinematic point vehicle of 1.4 m a step that turns
//! at once (maxTurnRad 0) or by at most maxTurnRad a step.
ReactiveRun flyReactive(std::uint64_t seed, const Zone& zone, Point2 start, int steps, double maxTurnRad = 0) {
  ReactiveBehavior b("reactive", 2, zone, RandomStream::derive(seed, "reactive"));
  ReactiveRun run;
  Point2 v = start;
  double held = -1;
  double psi = 0;  // the vehicle's heading
  for (int i = 0; i < steps; ++i) {
    const std::size_t before = run.events.size();
    const Request r = b.step(at(v, i), run.events);
    EXPECT_TRUE(r.headingRad.has_value());
    EXPECT_FALSE(r.depthM.has_value());
    EXPECT_FALSE(r.speedMps.has_value());
    const double h = *r.headingRad;
    EXPECT_GE(h, 0);
    EXPECT_LT(h, 2 * kPi);
    const bool inside = zone.contains(v.north, v.east);
    EXPECT_EQ(b.state(), inside ? "straight" : "turning back");
    if (h != held) {
      // A new heading comes with one event: at launch, or outside within ±60° of the centre.
      EXPECT_EQ(run.events.size(), before + 1) << i;
      if (held >= 0) {
        EXPECT_FALSE(inside) << i;
        EXPECT_LE(std::abs(wrapPi(h - bearingOf(v, zone.centre()))), degToRad(60) + 1e-12) << i;
        ++run.turnsOutside;
      }
    } else {
      EXPECT_EQ(run.events.size(), before) << i;
    }
    held = h;
    if (maxTurnRad > 0 && i > 0) {
      psi = wrapTwoPi(psi + std::clamp(wrapPi(h - psi), -maxTurnRad, maxTurnRad));
    } else {
      psi = h;
    }
    v = move(v, psi);
    run.track.push_back(v);
    run.maxOutside = std::max(run.maxOutside, outside(zone, v));
  }
  return run;
}

TEST(ReactiveBehavior, StaysWithinAStepOfTheZone) {
  // A long narrow zone: beside its long edges a bearing 60° off the centre's misses it.
  const Zone zone{0, 150, 0, 600};
  const ReactiveRun run = flyReactive(42, zone, {75, 300}, 10000);
  // 14 km of straight legs across a zone at most 620 m across: many bounces.
  EXPECT_GT(run.turnsOutside, 25);
  // The point vehicle is detected outside one 1.4 m step after crossing the edge and then
  // flies a ray into the zone, so it never gets farther out.
  EXPECT_LE(run.maxOutside, kStep + 1e-9);
  for (const Event& e : run.events) {
    EXPECT_EQ(e.kind, "state");
    EXPECT_EQ(e.behavior, "reactive");
  }
}

TEST(ReactiveBehavior, AVehicleThatTurnsSlowlyStaysWithinATurningMargin) {
  // 10° a step at 1.4 m a step: a turning radius of 8 m. Turning round outside the zone
  // takes the vehicle up to about a turning diameter out; the held heading is drawn again
  // when its ray from the vehicle's new position misses the zone.
  const Zone zone{0, 150, 0, 600};
  const double radius = kStep / degToRad(10);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ReactiveRun run = flyReactive(seed, zone, {75, 300}, 10000, degToRad(10));
    EXPECT_GT(run.turnsOutside, 25) << seed;
    EXPECT_LE(run.maxOutside, 2 * radius + kStep) << seed;
  }
}

TEST(ReactiveBehavior, DrawsAgainWhenTheHeldHeadingMissesTheZone) {
  const Zone zone{0, 100, 0, 100};
  ReactiveBehavior b("reactive", 2, zone, RandomStream(3));
  std::vector<Event> events;
  ASSERT_TRUE(b.step(at({50, 50}, 0), events).headingRad.has_value());  // launched inside
  const double h1 = *b.step(at({50, 110}, 1), events).headingRad;       // out over the east edge
  EXPECT_EQ(b.state(), "turning back");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_LE(std::abs(wrapPi(h1 - bearingOf({50, 110}, zone.centre()))), degToRad(60));
  // Still outside on the same side: the ray still reaches the zone, the heading holds.
  EXPECT_EQ(*b.step(at({50, 105}, 2), events).headingRad, h1);
  EXPECT_EQ(events.size(), 2u);
  // Carried round to the west side, the westward-ish heading leads away: a new one.
  const Point2 west{50, -20};
  const double h2 = *b.step(at(west, 3), events).headingRad;
  ASSERT_EQ(events.size(), 3u);
  EXPECT_NE(h2, h1);
  EXPECT_LE(std::abs(wrapPi(h2 - bearingOf(west, zone.centre()))), degToRad(60));
  EXPECT_EQ(events.back().kind, "state");
}

TEST(ReactiveBehavior, IsDeterministicForASeed) {
  const Zone zone{-100, 100, -100, 100};
  const ReactiveRun a = flyReactive(7, zone, {0, 0}, 3000);
  const ReactiveRun b = flyReactive(7, zone, {0, 0}, 3000);
  const ReactiveRun c = flyReactive(8, zone, {0, 0}, 3000);
  ASSERT_EQ(a.track.size(), b.track.size());
  for (std::size_t i = 0; i < a.track.size(); ++i) {
    ASSERT_EQ(a.track[i].north, b.track[i].north) << i;
    ASSERT_EQ(a.track[i].east, b.track[i].east) << i;
  }
  EXPECT_EQ(a.events.size(), b.events.size());
  EXPECT_NE(a.track.back().north, c.track.back().north);
  EXPECT_LE(a.maxOutside, kStep + 1e-9);
  EXPECT_LE(c.maxOutside, kStep + 1e-9);
}

TEST(ReactiveBehavior, LaunchedOutsideTurnsBackAtOnce) {
  const Zone zone{0, 100, 0, 100};
  ReactiveBehavior b("reactive", 2, zone, RandomStream(1));
  std::vector<Event> events;
  Point2 v{-50, 300};  // south-east of the zone
  const Request r = b.step(at(v, 0), events);
  ASSERT_TRUE(r.headingRad.has_value());
  EXPECT_EQ(b.state(), "turning back");
  ASSERT_EQ(events.size(), 1u);
  const double h = *r.headingRad;
  EXPECT_LE(std::abs(wrapPi(h - bearingOf(v, zone.centre()))), degToRad(60));
  // Held until inside, which a straight run on it reaches.
  int i = 1;
  for (; i < 500 && !zone.contains(v.north, v.east); ++i) {
    v = move(v, h);
    EXPECT_EQ(*b.step(at(v, i), events).headingRad, h);
  }
  EXPECT_TRUE(zone.contains(v.north, v.east));
  EXPECT_EQ(b.state(), "straight");
  EXPECT_EQ(events.size(), 1u);
}

}  // namespace
}  // namespace afm::behavior
