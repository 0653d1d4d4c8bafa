#include "afm/behavior/ContourTracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "afm/core/Units.hpp"

namespace afm::behavior {
namespace {

//! The maps as trench_finder keeps them: a 10 m grid over a zone, feature cells marked at
//! the contour's depth.
class GridContourMap final : public ContourMap {
 public:
  Zone zone{-100, 300, -100, 200};
  mapping::GridMaps maps{mapping::GridSpec::forZone(zone.south, zone.north, zone.west, zone.east, 10)};

  std::optional<mapping::Cell> markContourCell(double n, double e, double t) override {
    const auto c = maps.spec().cellAt(n, e);
    if (!c || !zone.contains(n, e) || maps.isFeature(*c)) return std::nullopt;
    maps.addFeature(*c, 7, t);
    return c;
  }
  [[nodiscard]] bool mappedBefore(double n, double e, double t) const override {
    const auto c = maps.spec().cellAt(n, e);
    return c && maps.isFeature(*c) && maps.firstFeatureS(*c) < t;
  }
  [[nodiscard]] double startCost(double n, double e) const override {
    const auto c = maps.spec().cellAt(n, e);
    if (!c || !zone.contains(n, e)) return 3;
    if (maps.isFeature(*c)) return 2;
    return maps.visited(*c) ? 1 : 0;
  }
  [[nodiscard]] bool featureAt(double n, double e) const {
    const auto c = maps.spec().cellAt(n, e);
    return c && maps.isFeature(*c);
  }
};

//! Feeds filtered depths (raw = filtered) along the line north = 0, one ping a metre east;
//! returns the edgels found.
std::vector<Edgel> crossings(ContourTracker& tr, const std::vector<double>& depths) {
  std::vector<Edgel> out;
  for (std::size_t k = 0; k < depths.size(); ++k) {
    tr.beginStep();
    tr.ping(0, static_cast<double>(k), static_cast<double>(k), kPi / 2, depths[k], depths[k]);
    if (tr.edgel()) out.push_back(*tr.edgel());
  }
  return out;
}

const std::vector<double> kNoisy{6.8, 6.9, 6.98, 7.02, 6.99, 7.03, 7.01, 7.1, 7.2};

TEST(ContourTracker, NoiseWithinTheHysteresisGivesOneCrossing) {
  ContourTracker tr({.threshM = 7, .hysteresisM = 0.05});
  const auto found = crossings(tr, kNoisy);
  ASSERT_EQ(found.size(), 1U);
  EXPECT_TRUE(found[0].toDeep);
  EXPECT_DOUBLE_EQ(found[0].t, 5);  // the time of the last crossing of the level
  // It counts only once the depth is 0.05 m past the level: not before 7.1.
  ContourTracker early({.threshM = 7, .hysteresisM = 0.05});
  EXPECT_TRUE(crossings(early, {kNoisy.begin(), kNoisy.begin() + 7}).empty());
}

TEST(ContourTracker, WithoutHysteresisEveryCrossingCounts) {
  ContourTracker tr({.threshM = 7, .hysteresisM = 0});
  EXPECT_EQ(crossings(tr, kNoisy).size(), 3U);
}

TEST(ContourTracker, TheCrossingLiesHalfwayBetweenTheFirstAndTheLastCrossing) {
  ContourTracker tr({.threshM = 7, .hysteresisM = 0.05});
  const auto found = crossings(tr, kNoisy);
  ASSERT_EQ(found.size(), 1U);
  // The first crossing of the level between east 2 and 3 (at 2.5), the last between 4 and 5
  // (6.99 to 7.03: at 4.25); the crossing back to the shoal side between them is not taken.
  EXPECT_NEAR(found[0].east, 0.5 * (2.5 + 4.25), 1e-9);
  EXPECT_DOUBLE_EQ(found[0].north, 0);
}

//! Returns on the shoal side up to east 10, no return until `returnAtE`, then a return on
//! the deep side whose filtered depth still lags on the shoal side.
ContourTracker::Ping afterGap(ContourTracker& tr, double returnAtE) {
  for (int e = 0; e <= 10; ++e) {
    tr.beginStep();
    tr.ping(0, e, e, kPi / 2, 6.5, 6.5);
  }
  for (int e = 11; e < returnAtE; ++e) {
    tr.beginStep();
    tr.noReturn(0, e);
  }
  tr.beginStep();
  return tr.ping(0, returnAtE, returnAtE, kPi / 2, 7.5, 6.6);
}

TEST(ContourTracker, AGapOfNoReturnsIsBridgedUpToItsLimit) {
  ContourTracker tr({.threshM = 7});
  ASSERT_EQ(afterGap(tr, 50), ContourTracker::Ping::GapCrossing);
  ASSERT_TRUE(tr.edgel());
  // Between the last return before the gap (6.5 at east 10) and the first after it (raw
  // 7.5 at east 50): halfway.
  EXPECT_NEAR(tr.edgel()->east, 30, 1e-9);
  EXPECT_TRUE(tr.edgel()->toDeep);
  // The filter still holds the shoal depths from before the gap: no crossing is sought.
  tr.beginStep();
  EXPECT_EQ(tr.ping(0, 51, 51, kPi / 2, 7.5, 6.7), ContourTracker::Ping::Settling);
  EXPECT_FALSE(tr.edgel());
}

TEST(ContourTracker, AGapLongerThanItsLimitIsNotBridgedAndTheFiltersLateCrossingIsSteeredBy) {
  ContourTracker tr({.threshM = 7});
  const double beyond = 10 + tr.lostM() + 10;
  EXPECT_EQ(afterGap(tr, beyond), ContourTracker::Ping::Depth);
  EXPECT_FALSE(tr.edgel());
  // The chain starts afresh at the return: the filter's own crossing, late by its window,
  // is the one the tracker gets.
  tr.beginStep();
  EXPECT_EQ(tr.ping(0, beyond + 1, beyond + 1, kPi / 2, 7.5, 7.2), ContourTracker::Ping::Depth);
  ASSERT_TRUE(tr.edgel());
  EXPECT_NEAR(tr.edgel()->east, beyond + 2.0 / 3.0, 1e-9);
}

//! A vehicle over a bottom whose 7 m contour is the line east = 50, deeper to the east.
struct Track {
  explicit Track(double turnRadiusM = 8) : tr{ContourTrackerParams{.threshM = 7, .turnRadiusM = turnRadiusM}} {}
  GridContourMap map;
  ContourTracker tr;
  double t = 0;
  bool running = false;
  static double depth(double e) { return 7 + 0.1 * (e - 50); }
  //! One step with a ping at (n, e); starts the run when asked to. Before the run starts,
  //! no step of it.
  ContourTracker::Step at(double n, double e, double heading, bool start = false) {
    t += 1;
    tr.beginStep();
    tr.ping(n, e, t, heading, depth(e), depth(e));
    tr.moved(n, e);
    if (start) {
      tr.start(map, n, e, t, heading, "test");
      running = true;
    }
    if (!running) return {};
    return tr.step(map, t, heading, depth(e));
  }
  //! Crosses the contour at north n from the side it is on to the other.
  ContourTracker::Step cross(double n, bool toDeep, bool start = false) {
    const double from = toDeep ? 49 : 51, to = toDeep ? 51 : 49;
    at(n, from, toDeep ? kPi / 2 : 3 * kPi / 2);
    return at(n, to, toDeep ? kPi / 2 : 3 * kPi / 2, start);
  }
};

TEST(ContourTracker, TwoCrossingsGiveTheTangentAndTheDeepSide) {
  Track v;
  v.cross(0, true, true);
  ASSERT_EQ(v.tr.run().size(), 1U);
  const auto s = v.cross(20, false);
  ASSERT_EQ(v.tr.run().size(), 2U);
  EXPECT_EQ(s.end, ContourTracker::End::None);
  EXPECT_NEAR(v.tr.tangent().north, 1, 1e-12);  // the crossings progress north
  EXPECT_NEAR(v.tr.tangent().east, 0, 1e-12);
  EXPECT_EQ(v.tr.orient(), 1);  // the deep (east) side to the right
  // On the shoal side: back towards the deep side, 45° off the tangent.
  ASSERT_TRUE(s.headingRad);
  EXPECT_NEAR(*s.headingRad, kPi / 4, 1e-12);
  // The chord between the crossings is marked.
  EXPECT_TRUE(v.map.featureAt(10, 50));
  EXPECT_FALSE(v.map.featureAt(10, 70));
}

TEST(ContourTracker, CrossingsFartherApartThanTheChordLeaveAHoleThatIsRemembered) {
  Track v;
  v.cross(0, true, true);
  v.cross(30, false);  // 30 m: the chord is marked, no hole
  EXPECT_TRUE(v.tr.holes().empty());
  v.cross(85, true);  // 55 m on: nothing between is marked, a hole
  ASSERT_EQ(v.tr.holes().size(), 1U);
  const ContourHole& h = v.tr.holes()[0];
  EXPECT_NEAR(h.a.north, 30, 1e-9);
  EXPECT_NEAR(h.b.north, 85, 1e-9);
  EXPECT_FALSE(v.map.featureAt(60, 50));
  v.cross(85 + v.tr.holeMaxM() + 5, false);  // too far to be one stretch with a hole
  EXPECT_EQ(v.tr.holes().size(), 1U);
  v.tr.end(false, "test");
  EXPECT_EQ(v.tr.holes().size(), 1U);  // kept after the run
}

TEST(ContourTracker, ACrossingNearlyAlongTheTangentLeavesTheDeepSideAsItWas) {
  // A heading 10° off the tangent, a little towards the shoal side, at a crossing into the
  // deep: the compass's noise or the contour's bend, not a change of side. Taken at its
  // word, it would turn the vehicle deeper, away from the contour.
  Track v;
  v.cross(0, true, true);
  v.cross(20, false);
  ASSERT_EQ(v.tr.orient(), 1);
  const double h = degToRad(350.0);
  v.at(40, 49, h);
  const auto s = v.at(41, 51, h);
  ASSERT_EQ(v.tr.run().size(), 3U);
  EXPECT_EQ(v.tr.orient(), 1);
  ASSERT_TRUE(s.headingRad);
  EXPECT_NEAR(*s.headingRad, 7 * kPi / 4, 1e-12);  // on the deep side: back across, west of north
}

TEST(ContourTracker, InAGapOfNoReturnsTheVehicleHeadsStraightAcrossTheContour) {
  // After two crossings the vehicle is on the shoal (west) side, steered back across at
  // 45° off the tangent. Then the returns stop (a wall too steep to echo): the contour
  // lies somewhere in the blind band, and the shortest way across it is straight across,
  // towards the side the vehicle has not yet reached.
  Track v;
  v.cross(0, true, true);
  const auto before = v.cross(20, false);
  ASSERT_TRUE(before.headingRad);
  EXPECT_NEAR(*before.headingRad, kPi / 4, 1e-12);
  v.t += 1;
  v.tr.beginStep();
  v.tr.noReturn(22, 49.5);
  v.tr.moved(22, 49.5);
  ASSERT_TRUE(v.tr.inGap());
  const auto s = v.tr.step(v.map, v.t, kPi / 4, Track::depth(49));  // the filter holds the shoal depth
  EXPECT_EQ(s.end, ContourTracker::End::None);
  ASSERT_TRUE(s.headingRad);
  EXPECT_NEAR(*s.headingRad, kPi / 2, 1e-12);  // east, into the deep
  // The gap ends on the deep side: the crossing is placed in it.
  v.t += 1;
  v.tr.beginStep();
  EXPECT_EQ(v.tr.ping(23, 52, v.t, kPi / 2, Track::depth(52), Track::depth(49)), ContourTracker::Ping::GapCrossing);
  v.tr.moved(23, 52);
  v.tr.step(v.map, v.t, kPi / 2, Track::depth(49));
  EXPECT_EQ(v.tr.run().size(), 3U);
  EXPECT_FALSE(v.tr.inGap());
}

TEST(ContourTracker, ARunBegunInAHoleJoinsItsFirstCrossingToTheHolesEnds) {
  // A hole of 55 m between crossings at north 30 and 85; a later run's first crossing, at
  // north 57 on the pass across it, lies within the chord (40 m) of both ends: the hole's
  // cells are marked as between successive crossings.
  Track v;
  v.cross(0, true, true);
  v.cross(30, false);
  v.cross(85, true);
  ASSERT_EQ(v.tr.holes().size(), 1U);
  const ContourHole hole = v.tr.holes()[0];
  v.tr.end(false, "lost");
  EXPECT_FALSE(v.map.featureAt(45, 50));
  EXPECT_FALSE(v.map.featureAt(75, 50));
  v.running = false;
  v.cross(57, false, true);
  v.tr.joinHole(v.map, hole, v.t);
  for (double n = 35; n <= 80; n += 5) EXPECT_TRUE(v.map.featureAt(n, 50)) << n;

  // Ends farther than the chord from the crossing stay apart: a hole of 100 m, its middle.
  Track w;
  w.cross(0, true, true);
  w.cross(100, false);
  ASSERT_EQ(w.tr.holes().size(), 1U);
  const ContourHole wide = w.tr.holes()[0];
  w.tr.end(false, "lost");
  w.running = false;
  w.cross(50, true, true);
  w.tr.joinHole(w.map, wide, w.t);
  EXPECT_FALSE(w.map.featureAt(25, 50));
  EXPECT_FALSE(w.map.featureAt(75, 50));
}

TEST(ContourTracker, ARunIsLostAfterTheNoCrossingDistance) {
  Track v;
  v.cross(0, true, true);
  // On along the deep side without crossing again, a metre a step.
  double n = 0;
  while (v.tr.sinceEdgelM() + 1 <= v.tr.lostM()) {
    n += 1;
    EXPECT_EQ(v.at(n, 51, 0).end, ContourTracker::End::None) << n;
  }
  EXPECT_EQ(v.at(n + 1, 51, 0).end, ContourTracker::End::Lost);
  EXPECT_GT(v.tr.sinceEdgelM(), v.tr.lostM());
}

TEST(ContourTracker, TheOverdueAndLostDistancesGrowWithAWiderTurn) {
  // Odyssey II's 8 m turn: overdue after 30 m, lost after 60 m (and gaps bridged as far,
  // holes up to twice that). A vehicle turning twice as wide gets twice the track.
  EXPECT_DOUBLE_EQ(Track().tr.overdueM(), 30);
  EXPECT_DOUBLE_EQ(Track().tr.lostM(), 60);
  EXPECT_DOUBLE_EQ(Track().tr.holeMaxM(), 120);
  Track wide(16);
  EXPECT_DOUBLE_EQ(wide.tr.overdueM(), 60);
  EXPECT_DOUBLE_EQ(wide.tr.lostM(), 120);
  // A tighter turn does not shorten them: a steep wall's blind band and the depth filter's
  // lag take that track whatever the vehicle.
  EXPECT_DOUBLE_EQ(Track(4).tr.overdueM(), 30);
  EXPECT_DOUBLE_EQ(Track(4).tr.lostM(), 60);
  wide.cross(0, true, true);
  double n = 0;
  while (n < 100) {
    n += 1;
    EXPECT_EQ(wide.at(n, 51, 0).end, ContourTracker::End::None) << n;  // lost at 60 m with an 8 m turn
  }
  // Until a crossing is overdue the vehicle holds the tracking angle; then it turns steadily.
  for (const double radius : {8.0, 16.0}) {
    Track v(radius);
    v.cross(0, true, true);
    v.cross(20, false);
    const auto s = v.at(60, 49, 0);  // 40 m on, on the shoal side
    ASSERT_TRUE(s.headingRad);
    if (radius == 16) {
      EXPECT_NEAR(*s.headingRad, kPi / 4, 1e-12);  // not overdue: 45° off the tangent, back across
    } else {
      EXPECT_NEAR(*s.headingRad, degToRad(40.0), 1e-12);  // overdue: 40° off the heading held
    }
  }
}

TEST(ContourTracker, ALostRunEndsWithCandidatesAroundItsLastCellsAClosedOneWithout) {
  Track lost;
  lost.cross(0, true, true);
  lost.cross(20, false);  // the chord between the crossings marks new cells
  const auto ended = lost.tr.end(false, "lost");
  ASSERT_EQ(ended.around.size(), 2U);
  for (const auto& c : ended.around) EXPECT_TRUE(lost.map.maps.isFeature(c));
  EXPECT_NE(ended.text.find("lost after 2 crossings"), std::string::npos) << ended.text;
  EXPECT_TRUE(lost.tr.run().empty());

  Track closed;
  closed.cross(0, true, true);
  closed.cross(20, false);
  EXPECT_TRUE(closed.tr.end(true, "closed").around.empty());
}

//! Crossings every 10 m north along the contour, its cells mapped at `mappedS`; the run
//! starts at t = 1000. Returns the number of crossings after which the run ended closed
//! (0: it did not).
std::size_t closedAfter(double mappedS) {
  Track v;
  for (double n = -50; n <= 250; n += 5) v.map.markContourCell(n, 50, mappedS);
  v.t = 1000;
  bool toDeep = true;
  for (int k = 0; k < 8; ++k, toDeep = !toDeep) {
    if (v.cross(10.0 * k, toDeep, k == 0).end == ContourTracker::End::Closed) return v.tr.run().size();
  }
  return 0;
}

TEST(ContourTracker, FourCrossingsInLongMappedCellsCloseTheRun) {
  // The first crossing starts the run; the next four lie in cells mapped long ago.
  EXPECT_EQ(closedAfter(0), 5U);
}

TEST(ContourTracker, CrossingsInCellsJustMappedDoNotCloseTheRun) {
  EXPECT_EQ(closedAfter(990), 0U);
}

//! A run that turns onto the contour in a loop about its first crossing (crossings 4 and 8 m
//! south of it, then north every 10 m), leaves the zone 110 m north and is taken up again
//! from its start, southwards, at t = 1000. The cells 30 to 60 m south were mapped at
//! t = 300, after the first run's start. Returns the north of each crossing of the
//! reversed run at which it ended closed, over crossings at 1, 3, 5, 7 and 9 m south
//! (in the loop's cells), then 15, 25, 35, 40, 45 and 50 m south.
std::vector<double> reversedRunClosedAt() {
  Track v;
  v.cross(0, true, true);
  v.cross(-4, false);
  v.cross(-8, true);
  bool toDeep = false;
  for (double n = 10; n <= 100; n += 10, toDeep = !toDeep) v.cross(n, toDeep);
  v.tr.leftZone(110, 50);
  EXPECT_TRUE(v.tr.reverseTo());
  v.running = false;  // back to the run's start along the deep side, no run meanwhile
  for (double n = 100; n >= 0; n -= 1) v.at(n, 51, kPi);
  for (double n = -35; n >= -60; n -= 5) v.map.markContourCell(n, 50, 300);
  v.t = 1000;
  v.tr.start(v.map, 0, 50, v.t, kPi, "back at the start of the last run", true);
  v.running = true;
  std::vector<double> closed;
  toDeep = false;  // from the deep side
  for (const double n : {-1.0, -3.0, -5.0, -7.0, -9.0, -15.0, -25.0, -35.0, -40.0, -45.0, -50.0}) {
    if (v.cross(n, toDeep).end == ContourTracker::End::Closed) closed.push_back(n);
    toDeep = !toDeep;
  }
  return closed;
}

TEST(ContourTracker, AReversedRunIsNotClosedByTheCellsItsOwnStartMapped) {
  // The loop about the first run's start mapped the cells on both sides of it; going the
  // other way from there, the first crossings fall in them. They are no sign that the
  // contour ahead is mapped (on `trench` one seed ended such a run after 4 crossings and
  // never mapped the rest of that line). Cells mapped at another time still close it.
  const auto closed = reversedRunClosedAt();
  ASSERT_FALSE(closed.empty());
  EXPECT_DOUBLE_EQ(closed.front(), -50.0);  // the fourth crossing in the cells mapped at t = 300
}

}  // namespace
}  // namespace afm::behavior
