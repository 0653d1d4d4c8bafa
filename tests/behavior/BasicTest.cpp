#include "afm/behavior/Basic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "afm/core/Units.hpp"

namespace afm::behavior {
namespace {

Perception at(double t, double north, double east) {
  Perception p;
  p.timeS = t;
  p.north = north;
  p.east = east;
  return p;
}

TEST(Bearing, IsClockwiseFromNorth) {
  EXPECT_NEAR(bearing(0, 0, 10, 0), 0.0, 1e-12);
  EXPECT_NEAR(bearing(0, 0, 0, 10), kPi / 2, 1e-12);
  EXPECT_NEAR(bearing(0, 0, -10, 0), kPi, 1e-12);
  EXPECT_NEAR(bearing(0, 0, 0, -10), 3 * kPi / 2, 1e-12);
}

TEST(MissionTimer, EndsTheMissionAtItsTime) {
  MissionTimer timer(1, 600);
  EXPECT_FALSE(timer.endsMission(at(599.9, 0, 0)));
  EXPECT_TRUE(timer.endsMission(at(600, 0, 0)));
}

TEST(Setpoint, AsksForItsChannelsUntilItsTime) {
  std::vector<Event> ev;
  Setpoint sp(3, std::nullopt, 1.5, 1.0, 100.0);
  Request r = sp.step(at(10, 0, 0), ev);
  EXPECT_FALSE(r.headingRad);
  EXPECT_EQ(r.depthM, 1.5);
  EXPECT_EQ(r.speedMps, 1.0);
  r = sp.step(at(100, 0, 0), ev);
  EXPECT_FALSE(r.depthM);
  EXPECT_EQ(sp.state(), "done");
  ASSERT_EQ(ev.size(), 1U);
}

TEST(Waypoint, GoesToEachPointInTurn) {
  std::vector<Event> ev;
  WaypointBehavior wp(2, {{100, 0}, {100, 100}}, 5, std::nullopt, std::nullopt, false);
  EXPECT_NEAR(*wp.step(at(0, 0, 0), ev).headingRad, 0.0, 1e-12);
  EXPECT_NEAR(*wp.step(at(1, 97, 0), ev).headingRad, std::atan2(100.0, 3.0), 1e-12);  // captured: on to the second
  EXPECT_EQ(wp.state(), "to waypoint 2");
  EXPECT_FALSE(wp.step(at(2, 100, 96), ev).headingRad);  // last reached: stops asking
  EXPECT_EQ(wp.state(), "done");
  EXPECT_EQ(ev.size(), 3U);  // two reached, one "no longer asking"
}

TEST(Boundary, StaysQuietInsideAndTurnsBackOutside) {
  std::vector<Event> ev;
  BoundaryBehavior b(1, Zone{200, 1600, 200, 2000}, 10);
  EXPECT_FALSE(b.step(at(0, 500, 500), ev).headingRad);
  const auto r = b.step(at(1, 1605, 1100), ev);  // north of the zone, centre due south
  ASSERT_TRUE(r.headingRad);
  EXPECT_NEAR(*r.headingRad, kPi, 1e-12);
  EXPECT_TRUE(b.step(at(2, 1595, 1100), ev).headingRad);   // inside, but not by the margin yet
  EXPECT_FALSE(b.step(at(3, 1589, 1100), ev).headingRad);  // 11 m inside: released
  EXPECT_EQ(ev.size(), 2U);
}

class Fixed final : public Behavior {
 public:
  Fixed(std::string n, int prio, Request r) : Behavior(std::move(n), prio), r_(r) {}
  Request step(const Perception&, std::vector<Event>&) override { return r_; }

 private:
  Request r_;
};

TEST(Arbiter, GivesEachChannelToTheStrongestAsker) {
  std::vector<std::unique_ptr<Behavior>> bs;
  Request weak;
  weak.headingRad = 1.0;
  weak.depthM = 3.0;
  weak.speedMps = 1.0;
  Request strong;
  strong.headingRad = 2.0;
  bs.push_back(std::make_unique<Fixed>("weak", 5, weak));
  bs.push_back(std::make_unique<Fixed>("strong", 2, strong));
  Arbiter arb(std::move(bs), 0.0, 1.5, 1.4);
  std::vector<Event> ev;
  const Decision d = arb.step(at(0, 0, 0), ev);
  EXPECT_EQ(d.headingRad, 2.0);
  EXPECT_EQ(d.depthM, 3.0);
  EXPECT_EQ(d.speedMps, 1.0);
  EXPECT_EQ(arb.behaviors()[static_cast<std::size_t>(d.headingOwner)]->name(), "strong");
  EXPECT_EQ(arb.behaviors()[static_cast<std::size_t>(d.depthOwner)]->name(), "weak");
}

TEST(Arbiter, AChannelNoOneAsksForKeepsItsLastCommand) {
  std::vector<std::unique_ptr<Behavior>> bs;
  bs.push_back(std::make_unique<Fixed>("quiet", 1, Request{}));
  Arbiter arb(std::move(bs), 0.5, 1.5, 1.4);
  std::vector<Event> ev;
  const Decision d = arb.step(at(0, 0, 0), ev);
  EXPECT_EQ(d.headingRad, 0.5);
  EXPECT_EQ(d.depthM, 1.5);
  EXPECT_EQ(d.speedMps, 1.4);
  EXPECT_EQ(d.headingOwner, -1);
}

}  // namespace
}  // namespace afm::behavior
