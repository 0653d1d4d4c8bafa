#include "afm/behavior/TrenchFinder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "afm/core/Units.hpp"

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

TEST(TrenchFinder, ALargeUnmappedRegionIsSampledInTwoLapsBeforeItIsCombed) {
  // A search out to 150 m (a quarter of a region 600 m in radius) laps at 75 m, not at the
  // 50 m seek spacing; a small one keeps the seek spacing.
  EXPECT_DOUBLE_EQ(seekSpacing(50, 150), 75);
  EXPECT_DOUBLE_EQ(seekSpacing(50, 60), 50);
  EXPECT_DOUBLE_EQ(seekSpacing(50, 0), 50);
}

//! Drives the behavior with a kinematic vehicle over an analytic bottom whose 7 m contour
//! is the line east = 505 (deeper to the east), through the middle of column 20, pinging at every step.
//! With maxTurnRadPerStep set, the heading turns at most that much a step (a vehicle with
//! a turning circle); otherwise it follows the request at once. `depthAt` replaces the plane.
struct Sortie {
  TrenchFinder tf;
  double north, east, heading = 0;
  std::vector<Event> events;
  double maxTurnRadPerStep = 10;
  std::function<double(double, double)> depthAt = [](double, double e) { return 7.0 + (e - 505.0) * 0.05; };
  //! Whether the sonar has a return here; without one the filtered depth holds its last value.
  std::function<bool(double, double)> returns = [](double, double) { return true; };
  std::optional<double> filtered;
  double t = 0;
  Sortie(TrenchFinderParams p, double n, double e) : tf(2, std::move(p), RandomStream(3)), north(n), east(e) {}
  void fly(int steps) {
    for (int k = 0; k < steps; ++k) {
      Perception pr;
      pr.timeS = t;
      pr.north = north;
      pr.east = east;
      pr.headingRad = heading;
      pr.newPing = true;
      if (returns(north, east)) {
        const double depth = depthAt(north, east);
        pr.rawBottomDepthM = depth;
        filtered = depth;
      }
      pr.bottomDepthM = filtered;
      const Request r = tf.step(pr, events);
      if (r.headingRad) {
        const double turn = std::remainder(*r.headingRad - heading, 2 * kPi);
        heading += std::clamp(turn, -maxTurnRadPerStep, maxTurnRadPerStep);
      }
      north += 0.28 * std::cos(heading);  // 1.4 m/s at 5 Hz
      east += 0.28 * std::sin(heading);
      t += 0.2;
    }
  }
  [[nodiscard]] bool saw(const std::string& text) const {
    return std::any_of(events.begin(), events.end(),
                       [&](const Event& e) { return e.detail.find(text) != std::string::npos; });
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

//! A wall from 4 m to 10 m whose 7 m contour is the line east = 505 (column 20), rising
//! `slopePerM` a metre east, too steep to echo within `blindHalfWidthM` of the contour; the
//! vehicle turns at most 1.4° a step.
void overAWall(Sortie& run, double slopePerM, double blindHalfWidthM) {
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [slopePerM](double, double e) { return std::clamp(7.0 + (e - 505.0) * slopePerM, 4.0, 10.0); };
  run.returns = [blindHalfWidthM](double, double e) { return std::abs(e - 505.0) > blindHalfWidthM; };
}

TEST(TrenchFinder, FindsAndFollowsAStraightContourCellByCell) {
  TrenchFinderParams params = contourParams();
  params.contourTracking = false;  // the thesis' follow: candidate cells one by one
  Sortie run(params, 200, 350);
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

TEST(TrenchFinder, TracksAStraightContourThroughEveryCellItCrosses) {
  // A vehicle that turns at 7°/s (a 11 m turning circle at 1.4 m/s) crossing back and
  // forth: the crossings and the chords between them mark the rows of column 20 and
  // nothing else (the chords stay within the buffer of the line, well inside the column).
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;  // the spiral about the search start meets the line across
  Sortie run(params, 200, 350);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.fly(10000);  // 2000 s
  const auto& maps = run.tf.maps();
  int rowsFound = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      if (maps.isFeature({r, c})) {
        EXPECT_EQ(c, 20) << "feature cell at row " << r << ", column " << c;
      }
    }
    rowsFound += maps.isFeature({r, 20}) ? 1 : 0;
  }
  // A crossing counts once the depth is track_hysteresis past the level, so the last one
  // before the zone's edge may come after the vehicle has left the zone: the edge row may
  // be missed.
  EXPECT_GE(rowsFound, 39);
  EXPECT_TRUE(run.saw("tracking the contour from"));
  // The line leaves the zone at both ends: the run reaches one edge, goes back to where it
  // began and follows the line the other way.
  EXPECT_TRUE(run.saw("to follow the contour the other way"));
}

TEST(TrenchFinder, TracksAContourInsideTheBlindBandOfASteepWall) {
  // A wall from 4 m to 10 m across east 495-515 (the 7 m contour at east 505, column 20)
  // too steep to echo: no return anywhere on it. Each crossing of the band is placed
  // between the returns on either side of it, so the contour is tracked through the band,
  // and its cells, not those where the sonar reads again, are mapped.
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  Sortie run(params, 200, 350);
  overAWall(run, 0.3, 10.0);
  run.fly(10000);  // 2000 s
  const auto& maps = run.tf.maps();
  int rowsFound = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      if (maps.isFeature({r, c})) {
        EXPECT_EQ(c, 20) << "feature cell at row " << r << ", column " << c;
      }
    }
    rowsFound += maps.isFeature({r, 20}) ? 1 : 0;
  }
  EXPECT_GE(rowsFound, 36);
  EXPECT_TRUE(run.saw("tracking the contour from"));
}

TEST(TrenchFinder, KeepsTrackingWhileInsideAWideBlindBand) {
  // A wall whose blind band is 36 m wide (east 487-523): crossed at the tracking angle it
  // takes some 50 m of track, which with the turn back on either side is more than the
  // distance after which a contour with no crossing counts as lost. Inside the band the
  // crossing is still to come, so the tracker holds on until the band ends (up to 90 m
  // from the last crossing): a run goes along the wall to the zone's edge, and its
  // crossings are placed on the contour.
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  Sortie run(params, 200, 350);
  overAWall(run, 0.2, 18.0);
  run.fly(10000);  // 2000 s
  EXPECT_TRUE(run.saw("tracking the contour from"));
  EXPECT_TRUE(run.saw("to follow the contour the other way"));
  const auto& maps = run.tf.maps();
  int cells = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      if (!maps.isFeature({r, c})) continue;
      ++cells;
      EXPECT_EQ(c, 20) << "feature cell at row " << r << ", column " << c;
    }
  }
  EXPECT_GE(cells, 10);
}

TEST(TrenchFinder, AContourAlongTheZonesEdgeIsTrackedOnWhenATurnCarriesTheVehicleOut) {
  // The 7 m line runs north-south at east 698, 2 m inside the zone's eastern edge. Each
  // turn back from the deep (east) side carries the vehicle across the edge; the line
  // itself goes on inside the zone, so the run goes on along it instead of ending there
  // and going back to where it began.
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  params.searchStart = Point2{200, 640};
  Sortie run(params, 200, 600);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [](double, double e) { return 7.0 + (e - 698.0) * 0.05; };
  run.fly(5000);  // 1000 s
  const auto& maps = run.tf.maps();
  int rowsFound = 0;
  for (int r = 0; r < maps.spec().rows; ++r) rowsFound += maps.isFeature({r, 39}) ? 1 : 0;
  EXPECT_TRUE(run.saw("tracking the contour from"));
  EXPECT_GE(rowsFound, 30) << "of 40 rows";
  EXPECT_TRUE(run.saw("left the zone"));  // the turns did carry it out
}

TEST(TrenchFinder, HysteresisKeepsTrackingAGentleNoisyContour) {
  // A slope of 1 % with 3 cm of bottom roughness a metre across: within 3 m of the 7 m
  // line the depth crosses the level back and forth. Counted once the depth is 5 cm clear
  // of the level, the crossings are the line's. Counted at once, the chatter's crossings
  // are made nearly along the line, so they do not turn the deep side about either
  // (ContourTracker.ACrossingNearlyAlongTheTangentLeavesTheDeepSideAsItWas): the line is
  // held both ways.
  int rows[2] = {0, 0};
  for (const int k : {0, 1}) {
    TrenchFinderParams params = contourParams();
    params.zoneSweep = false;
    params.hysteresisM = k == 0 ? 0.0 : 0.05;
    Sortie run(params, 200, 350);
    run.maxTurnRadPerStep = degToRad(1.4);
    run.depthAt = [](double n, double e) { return 7.0 + 0.01 * (e - 505.0) + 0.03 * std::sin(5.0 * (n + 0.7 * e)); };
    run.fly(10000);  // 2000 s
    for (int r = 0; r < run.tf.maps().spec().rows; ++r) rows[k] += run.tf.maps().isFeature({r, 20}) ? 1 : 0;
  }
  EXPECT_GE(rows[1], 38) << "of 40 rows, with the hysteresis";
  EXPECT_GE(rows[0], 38) << "of 40 rows, without it";
}

TEST(TrenchFinder, StopsTrackingAClosedContourOnceAroundAndSeeksElsewhere) {
  // A pit: depth 7 m on the circle of radius 80 m about (200, 500), deeper inside.
  TrenchFinderParams params = contourParams();
  params.searchStart = Point2{200, 560};
  params.zoneSweep = false;  // the searches of the largest unmapped regions
  Sortie run(params, 200, 640);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [](double n, double e) { return 7.0 - 0.05 * (std::hypot(n - 200, e - 500) - 80); };
  run.fly(15000);  // 3000 s
  const auto& maps = run.tf.maps();
  int onCircle = 0, found = 0, offCircle = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      // The cell's nearest and farthest points from the centre bracket the radius when the circle crosses it.
      const double s0 = r * 10.0, w0 = 300 + c * 10.0;
      const double dn = std::max({s0 - 200, 0.0, 200 - (s0 + 10)}), de = std::max({w0 - 500, 0.0, 500 - (w0 + 10)});
      const double nearest = std::hypot(dn, de);
      const double farthest = std::hypot(std::max(std::abs(s0 - 200), std::abs(s0 + 10 - 200)),
                                         std::max(std::abs(w0 - 500), std::abs(w0 + 10 - 500)));
      const bool crossed = nearest < 80 && farthest > 80;
      onCircle += crossed ? 1 : 0;
      if (!maps.isFeature({r, c})) continue;
      if (crossed) {
        ++found;
      } else {
        // A cell the circle misses is marked only within the chord buffer (1 m) and the
        // sagitta of the longest chord (40 m across a circle of 80 m: 2.5 m) of it.
        EXPECT_LT(std::min(std::abs(nearest - 80), std::abs(farthest - 80)), 1.0 + 2.5) << "row " << r << ", col " << c;
        ++offCircle;
      }
    }
  }
  EXPECT_GE(found, onCircle * 95 / 100) << found << " of " << onCircle;
  EXPECT_LE(offCircle, onCircle / 3);
  EXPECT_TRUE(run.saw("the contour ahead is mapped already"));
  EXPECT_TRUE(run.saw("to the largest unmapped region"));
}

TEST(TrenchFinder, AHoleLeftInATrackedContourIsSoughtBeforeNewRegions) {
  // The straight contour of the wall above, with a blind band 28 m wide: crossed straight
  // and looped back, two of its crossings lie more than the chord (40 m) apart, and the
  // cells between them are not marked. Once no candidate is left the hole is sought before
  // the next unmapped region: a pass straight across its middle meets the contour, and
  // that crossing, joined to the hole's ends, marks its cells. (Without the seek beside the
  // feature, which the next test flies: it would go to the deep water east of the wall first.)
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  params.seekBeside = false;
  Sortie run(params, 200, 350);
  overAWall(run, 0.2, 14.0);
  const auto column = [&](double n0, double n1) {
    int k = 0;
    for (double n = n0 + 5; n < n1; n += 10) k += run.tf.maps().isFeature(*run.tf.maps().spec().cellAt(n, 505)) ? 1 : 0;
    return k;
  };
  run.fly(12500);  // 2500 s: the hole is left
  const int before = column(200, 240);
  EXPECT_LE(before, 2);
  EXPECT_FALSE(run.saw("to the hole of"));
  run.fly(7500);  // to 4000 s
  EXPECT_TRUE(run.saw("to the hole of 43 m in the contour tracked between"));
  EXPECT_TRUE(run.saw("across the hole, 60 m to"));  // 30 m to either side of its middle
  EXPECT_EQ(column(200, 240), 4);                    // every cell of the hole (without the seek: 3 by now)
}

TEST(TrenchFinder, OnceOnlySmallRegionsAreLeftTheWaterBesideTheFeatureIsSoughtFirst) {
  // The blind wall of the test above: the first search's spiral leaves no circle in the zone
  // 100 m (two seek spacings) in radius, and the runs on the wall are lost. The seek then
  // goes to unvisited water bordered by the feature's side, the deep water east of the wall,
  // out to the zone's edge, not to the largest circle inside the zone.
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  Sortie run(params, 200, 350);
  overAWall(run, 0.2, 14.0);
  std::size_t seen = 0;
  std::vector<Point2> targets;
  for (int k = 0; k < 40 && targets.size() < 3; ++k) {
    run.fly(500);
    for (; seen < run.events.size(); ++seen) {
      const std::string& d = run.events[seen].detail;
      if (d.find("to the largest unmapped region beside the feature at (") == std::string::npos) continue;
      double n = 0, e = 0;
      ASSERT_EQ(std::sscanf(d.c_str() + d.find(" at (") + 5, "%lf, %lf", &n, &e), 2) << d;
      targets.push_back({n, e});
    }
  }
  ASSERT_GE(targets.size(), 3U);
  // The first two in the deep water; the third on the zone's southern edge west of the wall,
  // a circle whose border is still mostly deep water.
  EXPECT_GT(targets[0].east, 505);
  EXPECT_GT(targets[1].east, 505);
  EXPECT_FALSE(run.saw("to the largest unmapped region at ("));
  // Off, the same sortie seeks the largest circles, on either side of the wall.
  params.seekBeside = false;
  Sortie plain(params, 200, 350);
  overAWall(plain, 0.2, 14.0);
  plain.fly(20000);
  EXPECT_TRUE(plain.saw("to the largest unmapped region at ("));
  EXPECT_FALSE(plain.saw("beside the feature"));
}

//! A channel 150 m wide across the zone: its 7 m contours are the lines east = 450 and
//! east = 600, deeper between them; the vehicle turns at most 1.4° a step.
void overAChannel(Sortie& run) {
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [](double, double e) {
    return std::clamp(std::min(7.0 + (e - 450.0) * 0.05, 7.0 - (e - 600.0) * 0.05), 4.0, 10.0);
  };
}

//! When the first feature cell east of 550 m (the channel's far edge) was mapped, or infinity.
double farEdgeFoundS(const TrenchFinder& tf) {
  const auto& maps = tf.maps();
  double first = std::numeric_limits<double>::infinity();
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      if (maps.isFeature({r, c}) && maps.spec().centre({r, c}).east > 550)
        first = std::min(first, maps.firstFeatureS({r, c}));
    }
  }
  return first;
}

TEST(TrenchFinder, AfterALineFollowedOutOfTheZoneItsFarSideIsCrossedForTheFeaturesOtherLines) {
  // The search begins beside the channel's western edge, which is followed out of the zone
  // to the north and to the south. Then one pass from the line's middle straight across the
  // deep water meets the eastern edge; the western line's own crossings on the way start no run.
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  params.searchStart = Point2{200, 430};
  Sortie run(params, 200, 430);
  overAChannel(run);
  run.fly(20000);  // 4000 s
  ASSERT_TRUE(run.saw("across the feature's side from the middle of the line followed out of the zone"));
  const double with = farEdgeFoundS(run.tf);
  EXPECT_LT(with, 4000);
  // Without the pass the same sortie meets the far edge later, if at all.
  params.acrossPass = false;
  Sortie plain(params, 200, 430);
  overAChannel(plain);
  plain.fly(20000);
  EXPECT_FALSE(plain.saw("across the feature's side"));
  EXPECT_GT(farEdgeFoundS(plain.tf), with + 300) << with;
}

TEST(TrenchFinder, RegionModeVisitsTheCellsOfTheDeepSideOneByOne) {
  // Region mode: the feature is the water deeper than 7 m, east of the line east = 505.
  // Candidates are visited cell by cell (no contour tracking), and every mapped cell holds
  // a sample deeper than 7 m, so lies east of column 19.
  TrenchFinderParams params = contourParams();
  params.detect.type = mapping::DetectType::Depth;
  params.detect.follow = mapping::FollowMode::Region;
  Sortie run(params, 200, 350);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.fly(10000);  // 2000 s
  const auto& maps = run.tf.maps();
  int mapped = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int c = 0; c < maps.spec().cols; ++c) {
      if (!maps.isFeature({r, c})) continue;
      ++mapped;
      EXPECT_GE(c, 20) << "feature cell at row " << r << ", column " << c;
      EXPECT_GT(maps.featureMeanDepth({r, c}), 7.0);
    }
  }
  EXPECT_GT(mapped, 40);
  EXPECT_FALSE(run.saw("tracking the contour"));
  EXPECT_TRUE(run.saw("-> waypoint"));
}

TEST(TrenchFinder, StartsByTransitToTheSearchStartWithoutTheZoneSweep) {
  TrenchFinderParams params = contourParams();
  params.zoneSweep = false;
  Sortie run(params, 50, 320);
  run.fly(2);
  ASSERT_GE(run.events.size(), 2U);
  EXPECT_EQ(run.events[1].detail, "delay -> transit: to the search start (200.0, 450.0)");
  EXPECT_EQ(run.tf.state(), "transit");
}

TEST(TrenchFinder, StartsTheZoneSweepOnTheLaneNearestTheVehicle) {
  // A 400 m square zone, 2000 s at 1.4 m/s, a quarter of it for the first lanes: 400²/700
  // = 229 m, so two lanes 200 m apart, at east 400 and 600; from (50, 620) the nearer end
  // of the nearer lane.
  TrenchFinderParams params = contourParams();
  params.missionTimeS = 2000;
  params.cruiseSpeedMps = 1.4;
  params.zoneSweep = true;
  Sortie run(params, 50, 620);
  run.fly(2);
  ASSERT_GE(run.events.size(), 2U);
  EXPECT_EQ(run.events[1].detail,
            "delay -> transit: mission parameters read; zone sweep, lanes 200 m apart: to the unvisited lane from "
            "(10.0, 600.0) to (390.0, 600.0)");
}

TEST(TrenchFinder, SweepLanesGoFromCoarseToFineHalfwayBetweenTheLanesFlown) {
  EXPECT_DOUBLE_EQ(sweepFirstSpacing(Zone{0, 1000, 0, 2000}, 0.25, 4000, 1), 1000);  // capped at the zone's width
  EXPECT_DOUBLE_EQ(sweepFirstSpacing(Zone{0, 1000, 0, 2000}, 0.5, 20000, 1), 200);   // 2 km² over 10 km
  const auto l0 = sweepLaneOffsets(1000, 300, 0, 20), l1 = sweepLaneOffsets(1000, 300, 1, 20);
  ASSERT_EQ(l0.size(), 3U);
  EXPECT_NEAR(l0[0], 1000.0 / 6, 1e-9);
  EXPECT_NEAR(l0[1], 500, 1e-9);
  EXPECT_NEAR(l0[2], 5000.0 / 6, 1e-9);
  ASSERT_EQ(l1.size(), 2U);
  EXPECT_NEAR(l1[0], 1000.0 / 3, 1e-9);
  EXPECT_NEAR(l1[1], 2000.0 / 3, 1e-9);
  const auto l2 = sweepLaneOffsets(1000, 300, 2, 20);
  ASSERT_EQ(l2.size(), 6U);
  EXPECT_NEAR(l2.front(), 1000.0 / 12, 1e-9);
  EXPECT_NEAR(l2.back(), 11000.0 / 12, 1e-9);
  // Every set's lanes are new, and together the first three are evenly spaced.
  std::vector<double> all;
  for (int k = 0; k < 3; ++k) {
    for (double x : sweepLaneOffsets(1000, 300, k, 20)) all.push_back(x);
  }
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), 11U);
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_NEAR(all[i] - all[i - 1], 1000.0 / 12, 1e-9);
  // 333 m / 2^4 = 21 m is the last set above 20 m.
  EXPECT_FALSE(sweepLaneOffsets(1000, 300, 4, 20).empty());
  EXPECT_TRUE(sweepLaneOffsets(1000, 300, 5, 20).empty());
}

//! A zone 1 km square and pits whose 7 m contour is a circle of radius 60 m (deeper inside).
TrenchFinderParams wideZoneParams() {
  TrenchFinderParams p = contourParams();
  p.zone = Zone{0, 1000, 0, 1000};
  p.searchStart = Point2{60, 60};
  p.missionTimeS = 8000;
  p.cruiseSpeedMps = 1.4;
  p.zoneSweep = true;
  return p;
}

double pitsDepth(const std::vector<Point2>& centres, double n, double e) {
  double r = std::numeric_limits<double>::infinity();
  for (const auto& c : centres) r = std::min(r, std::hypot(n - c.north, e - c.east));
  return 7.0 - 0.05 * (r - 60);
}

int featureCellsNear(const mapping::GridMaps& maps, Point2 c, double radiusM) {
  int n = 0;
  for (int r = 0; r < maps.spec().rows; ++r) {
    for (int k = 0; k < maps.spec().cols; ++k) {
      const auto m = maps.spec().centre({r, k});
      if (maps.isFeature({r, k}) && std::hypot(m.north - c.north, m.east - c.east) < radiusM) ++n;
    }
  }
  return n;
}

TEST(TrenchFinder, TheZoneSweepFindsAFeatureFarFromTheStart) {
  // The only pit lies 1 km from the start: the sweep's lanes (333 m apart, the last at east
  // 833) cross it; the thesis' spiral about the start, laps 31 m apart, does not reach it.
  const std::vector<Point2> pits{{800, 830}};
  for (const bool sweep : {true, false}) {
    TrenchFinderParams params = wideZoneParams();
    params.zoneSweep = sweep;
    Sortie run(params, 60, 60);
    run.maxTurnRadPerStep = degToRad(1.4);
    run.depthAt = [&](double n, double e) { return pitsDepth(pits, n, e); };
    run.fly(30000);  // 6000 s
    const int found = featureCellsNear(run.tf.maps(), pits[0], 70);
    if (sweep) {
      EXPECT_GE(found, 40) << "of the about 50 cells of its circle";
      EXPECT_TRUE(run.saw("the contour ahead is mapped already"));
    } else {
      EXPECT_EQ(found, 0);
    }
  }
}

// A plain 4 m deep with one Gaussian pit: its 7 m ring has a radius of σ·√(2 ln(A/3)).
double gaussianPit(Point2 c, double sigmaM, double amplitudeM, double n, double e) {
  const double r2 = (n - c.north) * (n - c.north) + (e - c.east) * (e - c.east);
  return 4.0 + amplitudeM * std::exp(-r2 / (2 * sigmaM * sigmaM));
}

TEST(TrenchFinder, ANearMissOfASmallPitBesideASweepLaneIsSearchedAndThePitFound) {
  // σ 30 m, 6 m deep: a 7 m ring 35 m in radius, centred 55 m east of the sweep's lane at
  // east 500. The lane never reaches 7 m, but its depth comes to 5.1 m and goes back: a near
  // miss, and the spiral about it finds and tracks the ring within the first set of lanes.
  const Point2 pit{300, 555};
  Sortie run(wideZoneParams(), 60, 60);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [&](double n, double e) { return gaussianPit(pit, 30, 6, n, e); };
  run.fly(15000);  // 3000 s
  EXPECT_TRUE(run.saw("the depth came to within 1.9 m of the level"));
  EXPECT_GE(featureCellsNear(run.tf.maps(), pit, 50), 16) << "of the about 22 cells of its ring";
}

TEST(TrenchFinder, ABroadRiseOfTheBottomIsNoNearMiss) {
  // The same geometry with σ 150 m and 2.5 m: the depth comes as far towards the level
  // along the lane, but over 300 m of it; a feature that broad is the lanes' to find.
  const Point2 pit{500, 700};
  Sortie run(wideZoneParams(), 60, 60);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [&](double n, double e) { return gaussianPit(pit, 150, 2.5, n, e); };
  run.fly(15000);
  EXPECT_FALSE(run.saw("the depth came to within"));
}

TEST(TrenchFinder, AfterTheSweepsFirstFeatureIsClosedASecondOneIsFound) {
  // Two pits far apart; the sweep's first lane crosses the first. Once its contour is
  // closed, the seeks of the largest unmapped regions find and close the second one.
  const std::vector<Point2> pits{{170, 170}, {800, 830}};
  Sortie run(wideZoneParams(), 170, 60);
  run.maxTurnRadPerStep = degToRad(1.4);
  run.depthAt = [&](double n, double e) { return pitsDepth(pits, n, e); };
  run.fly(40000);  // 8000 s
  EXPECT_GE(featureCellsNear(run.tf.maps(), pits[0], 70), 40);
  EXPECT_GE(featureCellsNear(run.tf.maps(), pits[1], 70), 40);
  int closed = 0;
  for (const auto& e : run.events) closed += e.detail.find("the contour ahead is mapped already") == 0 ? 1 : 0;
  EXPECT_GE(closed, 2);
  // Once the sweep has ended, a region reached is searched with its own pattern: the lane
  // the sweep was on when it found the first pit is not flown again.
  bool seeking = false;
  for (const auto& e : run.events) {
    seeking = seeking || e.detail.find("to the largest unmapped region") != std::string::npos;
    if (seeking) {
      EXPECT_EQ(e.detail.find("on the sweep lane"), std::string::npos) << e.timeS << ": " << e.detail;
    }
  }
  EXPECT_TRUE(seeking);
}

}  // namespace
}  // namespace afm::behavior
