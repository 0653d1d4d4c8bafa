// The simulator against closed forms: the turning circle, dead-reckoning error from a
// heading bias and from an unmodelled current, LBL accuracy, determinism, bad missions.
#include "afm/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.hpp"
#include "afm/analysis/ContourRecon.hpp"
#include "afm/behavior/TrenchFinder.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Units.hpp"
#include "afm/sim/Vehicle.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::sim {
namespace {

//! A flat bottom `depth` deep over north, east in [-3000, 3000] m.
const terrain::TinTerrain& flatTerrain() {
  static const terrain::TinTerrain t = [] {
    std::vector<terrain::Vertex> pts;
    for (int i = -30; i <= 30; ++i) {
      for (int j = -30; j <= 30; ++j) pts.push_back({i * 100.0, j * 100.0, 20.0});
    }
    return terrain::TinTerrain(terrain::triangulate(pts, terrain::DuplicateRule::Shoalest));
  }();
  return t;
}

const std::string kLeg =
    "sensor: real_x(m) 0\nsensor: real_y(m) 0\nsensor: real_psi(rad) 1.5707963267948966\n"
    "sensor: real_u(m/s) 1.4\nsensor: real_z(m) 2\n"
    "behavior: mission_timer 1\nb_arg: time(s) 714.2857142857143\n"
    "behavior: setpoint 2\nb_arg: heading(deg) 90\nb_arg: depth(m) 2\nb_arg: speed(m/s) 1.4\n";

double errorAtTime(const RunResult& r, double t) {
  const auto& row = r.track.at(static_cast<std::size_t>(t));
  return std::hypot(row.north - row.navNorth, row.east - row.navEast);
}

RunResult fly(const std::string& script, std::uint64_t seed = 1) {
  return simulate(mission::parseMission(script, "test.msn"), flatTerrain(), seed);
}

TEST(Vehicle, TightestTurnHasTheTurningRadius) {
  VehicleParams p;
  VehicleState s;
  s.speedMps = 1.4;
  Vehicle v(p, s);
  // Always ask for a heading a quarter turn to starboard: full rudder, a steady turn.
  for (int k = 0; k < 600; ++k) v.step(0.1, {v.state().headingRad + 1.5, 0, 1.4}, 0, 0, 0, NAN);
  // Fit the circle through three points a third of a turn apart.
  std::vector<std::array<double, 2>> pts;
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 100; ++j) v.step(0.1, {v.state().headingRad + 1.5, 0, 1.4}, 0, 0, 0, NAN);
    pts.push_back({v.state().north, v.state().east});
  }
  const double ax = pts[0][0], ay = pts[0][1], bx = pts[1][0], by = pts[1][1], cx = pts[2][0], cy = pts[2][1];
  const double d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
  const double ux =
      ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay) + (cx * cx + cy * cy) * (ay - by)) / d;
  const double uy =
      ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx) + (cx * cx + cy * cy) * (bx - ax)) / d;
  EXPECT_NEAR(std::hypot(ax - ux, ay - uy), p.turnRadiusM, 0.01 * p.turnRadiusM);
  // The turn costs speed: the share turnSpeedLoss at full rudder.
  EXPECT_NEAR(v.state().speedMps, 1.4 * (1 - p.turnSpeedLoss), 0.01);
}

TEST(Vehicle, HoldsACommandedDepthAndStopsAtTheBottom) {
  VehicleParams p;
  VehicleState s;
  s.speedMps = 1.4;
  Vehicle v(p, s);
  for (int k = 0; k < 1200; ++k) v.step(0.1, {0, 5, 1.4}, 0, 0, 0, NAN);
  EXPECT_NEAR(v.state().depth, 5.0, 0.05);
  for (int k = 0; k < 600; ++k) v.step(0.1, {0, 12, 1.4}, 0, 0, 0, 8.0);
  EXPECT_TRUE(v.grounded());
  EXPECT_DOUBLE_EQ(v.state().depth, 8.0);
}

TEST(DeadReckoning, HeadingBiasGivesCrossTrackErrorDSinB) {
  // Thesis §4.2: a compass bias of -1.88° over a straight leg of D = 1 km.
  const RunResult run = fly(kLeg + "sensor: compass_bias_noise(deg) -1.88\nsensor: u_lbl_beacon_number(#) 0\n");
  const auto& last = run.track.back();
  const double travelled = std::hypot(last.north, last.east);
  const double crossTrack = std::abs(last.north - last.navNorth);
  EXPECT_NEAR(travelled, 1000.0, 10.0);
  EXPECT_NEAR(crossTrack, travelled * std::sin(degToRad(1.88)), 0.01 * travelled * std::sin(degToRad(1.88)));
}

TEST(DeadReckoning, UnmodelledCurrentMovesTheVehicleAwayFromItsEstimate) {
  // 15 cm/s to the south for 714 s: the estimate is off by 0.15 m/s × t.
  const RunResult run = fly(kLeg + "sensor: real_current_north(m/s) -0.15\n");
  const auto& last = run.track.back();
  const double err = std::hypot(last.north - last.navNorth, last.east - last.navEast);
  EXPECT_NEAR(err, 0.15 * last.t, 0.01 * 0.15 * last.t);
  EXPECT_LT(last.north - last.navNorth, 0.0);  // the truth lies south of the estimate
}

TEST(DeadReckoning, SpeedBiasGivesAlongTrackError) {
  const RunResult run = fly(kLeg + "sensor: speed_bias_noise(m/s) 0.17\n");
  const auto& last = run.track.back();
  // The log reads 17 cm/s fast, so the estimate runs ahead along the leg (east).
  EXPECT_NEAR(last.navEast - last.east, 0.17 * last.t, 0.02 * 0.17 * last.t);
}

TEST(DeadReckoning, SpeedScaleGivesAlongTrackErrorInProportionToTheSpeed) {
  // The log reads 3 % low: the estimate falls behind along the leg by 3 % of the distance run.
  const RunResult run = fly(kLeg + "sensor: speed_scale_noise -0.03\n");
  const auto& last = run.track.back();
  const double run_m = last.east - run.track.front().east;
  EXPECT_GT(run_m, 100.0);
  EXPECT_NEAR(last.navEast - last.east, -0.03 * run_m, 0.05 * 0.03 * run_m);
  EXPECT_NEAR(last.navNorth - last.north, 0.0, 0.5);
}

TEST(DeadReckoning, ADiveIsNavigatedOverTheHorizontal) {
  // From 2 m down to 18 m over the 20 m flat bottom, at up to 25° nose down: the speed log
  // reads the speed along the hull, and the navigator projects it with the pitch, as the
  // vehicle moves. Without the projection the estimate ran ahead by the dive's path times
  // 1 − cos(pitch), about 3.5 m here.
  std::string dive = kLeg;
  dive.replace(dive.find("depth(m) 2\n"), 11, "depth(m) 18\n");
  const RunResult run = fly(dive);
  double maxPitch = 0, maxError = 0;
  for (const auto& row : run.track) {
    maxPitch = std::max(maxPitch, std::abs(radToDeg(row.pitchRad)));
    maxError = std::max(maxError, std::hypot(row.north - row.navNorth, row.east - row.navEast));
  }
  EXPECT_GT(maxPitch, 20.0);
  EXPECT_NEAR(run.track.back().depth, 18.0, 0.5);
  EXPECT_LT(maxError, 0.05);
}

const std::string kLbl =
    "sensor: real_lbl_timing_noise(mSec) 3\nsensor: u_lbl_beacon_number(#) 4\n"
    "sensor: u_lbl_1north(m) 500\nsensor: u_lbl_1east(m) 500\nsensor: u_lbl_1depth(m) 10\n"
    "sensor: u_lbl_2north(m) 350\nsensor: u_lbl_2east(m) 600\nsensor: u_lbl_2depth(m) 10\n"
    "sensor: u_lbl_3north(m) 200\nsensor: u_lbl_3east(m) 500\nsensor: u_lbl_3depth(m) 10\n"
    "sensor: u_lbl_4north(m) 350\nsensor: u_lbl_4east(m) 400\nsensor: u_lbl_4depth(m) 10\n";

TEST(LblNavigation, KeepsTheErrorWithinAFewMetresDespiteACurrent) {
  // Laps around the inside of the thesis' beacon array with a 10 cm/s current the
  // vehicle is not told about: dead reckoning alone would drift 60 m in 600 s.
  const std::string script =
      kLbl +
      "sensor: real_x(m) 350\nsensor: real_y(m) 450\nsensor: real_current_east(m/s) 0.10\n"
      "behavior: mission_timer 1\nb_arg: time(s) 600\n"
      "behavior: waypoint 2\nb_arg: point(m) 450 450 450 550 250 550 250 450\nb_arg: repeat(bool) 1\n"
      "behavior: setpoint 3\nb_arg: depth(m) 2\nb_arg: speed(m/s) 1.4\n";
  const RunResult run = fly(script);
  EXPECT_LT(run.metrics["navigation_error_m"]["rms"].get<double>(), 4.0);
  EXPECT_LT(run.metrics["navigation_error_m"]["max"].get<double>(), 10.0);
  EXPECT_GT(run.metrics["lbl"]["accepted"].get<int>(), 150);
  const RunResult dr = fly(script + "sensor: nav_mode dead_reckoning\n");
  EXPECT_GT(dr.metrics["navigation_error_m"]["final"].get<double>(), 50.0);
}

TEST(Run, SameMissionAndSeedGiveTheSameRecords) {
  const auto mission =
      mission::parseMission(kLeg + "sensor: compass_noise(deg) 0.5\nsensor: u_bottom_noise(m) 0.1\n", "test.msn");
  const RunResult a = simulate(mission, flatTerrain(), 7);
  const RunResult b = simulate(mission, flatTerrain(), 7);
  ASSERT_EQ(a.track.size(), b.track.size());
  ASSERT_EQ(a.pings.size(), b.pings.size());
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  for (std::size_t i = 0; i < a.track.size(); ++i) {
    EXPECT_EQ(a.track[i].navNorth, b.track[i].navNorth) << i;
    EXPECT_EQ(a.track[i].navHeadingRad, b.track[i].navHeadingRad) << i;
  }
  for (std::size_t i = 0; i < a.pings.size(); ++i) EXPECT_EQ(a.pings[i].slantRangeM, b.pings[i].slantRangeM) << i;
  EXPECT_EQ(a.metrics, b.metrics);
  const RunResult other = simulate(mission, flatTerrain(), 8);
  EXPECT_NE(other.track.back().navNorth, a.track.back().navNorth);
}

//! Counts what it is handed, keeping nothing.
struct CountingRecorder final : Recorder {
  std::size_t tracks = 0, pings = 0, fixes = 0, events = 0, ends = 0;
  std::vector<std::string> states;
  double endTime = -1;
  void track(const TrackRow& row, const std::string& state) override {
    ++tracks;
    if (row.state >= states.size()) states.resize(row.state + 1u);
    states[row.state] = state;
  }
  void ping(const PingRow&) override { ++pings; }
  void fix(const FixRow&) override { ++fixes; }
  void event(const RunEvent&) override { ++events; }
  void end(const RunEnd& e) override {
    ++ends;
    endTime = e.endTimeS;
  }
};

TEST(Run, ARecorderIsHandedWhatTheMemoryRecorderKeeps) {
  const auto mission = mission::parseMission(kLeg, "test.msn");
  CountingRecorder counts;
  simulate(mission, flatTerrain(), 3, counts);
  const RunResult run = simulate(mission, flatTerrain(), 3);
  EXPECT_EQ(counts.tracks, run.track.size());
  EXPECT_EQ(counts.pings, run.pings.size());
  EXPECT_EQ(counts.fixes, run.fixes.size());
  EXPECT_EQ(counts.events, run.events.size());
  EXPECT_EQ(counts.ends, 1U);
  EXPECT_EQ(counts.endTime, run.endTimeS);
  EXPECT_EQ(counts.states, run.states);
  EXPECT_EQ(run.metrics["pings"]["total"].get<std::size_t>(), run.pings.size());
  // 714.29 s at 5 Hz, and one track row a second.
  EXPECT_EQ(run.track.size(), 715U);
  EXPECT_EQ(run.pings.size(), 3572U);
  EXPECT_FALSE(run.maps.has_value());
}

TEST(Run, StartOffTheTerrainIsASimulationErrorNamingTheLine) {
  try {
    fly("sensor: real_x(m) 9000\nsensor: real_y(m) 0\nbehavior: mission_timer 1\nb_arg: time(s) 10\n");
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  "test.msn:1: the start position (north 9000.0 m, east 0.0 m) is off the terrain", 0),
              0U)
        << e.what();
  }
}

TEST(ZoneCoverage, MeasuresTheShareOfAZoneOverTheTerrain) {
  // The terrain spans [-3000, 3000] m both ways: a zone reaching 3000 m past its east edge
  // lies a quarter over it, one inside it wholly, one beyond it not at all.
  EXPECT_NEAR(zoneShareOverTerrain({-3000, 3000, 2000, 6000}, flatTerrain()), 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(zoneShareOverTerrain({-100, 100, -100, 100}, flatTerrain()), 1.0);
  EXPECT_DOUBLE_EQ(zoneShareOverTerrain({4000, 5000, 4000, 5000}, flatTerrain()), 0.0);
  const auto mission = mission::parseMission(kLeg +
                                                 "behavior: trench_finder 3\nb_arg: north_lim(m) 1000\n"
                                                 "b_arg: south_lim(m) -1000\nb_arg: east_lim(m) 9000\n"
                                                 "b_arg: west_lim(m) 1000\nb_arg: detect_thresh(m) 7\n",
                                             "test.msn");
  const auto zones = missionZoneCoverage(mission, flatTerrain());
  ASSERT_EQ(zones.size(), 1U);
  EXPECT_EQ(zones[0].behavior, "trench_finder");
  EXPECT_DOUBLE_EQ(zones[0].zone.east, 9000.0);
  EXPECT_NEAR(zones[0].shareOverTerrain, 0.25, 1e-9);
  EXPECT_LT(zones[0].shareOverTerrain, kZoneMinShareOverTerrain);
}

TEST(Defaults, TheIsobathOfEdgelsLinksAsFarAsTrenchFindersTrackingChord) {
  // analysis knows nothing of behavior: its default link names the tracker's chord itself.
  EXPECT_DOUBLE_EQ(analysis::defaultEdgelLinkM(std::nullopt), behavior::TrenchFinderParams{}.maxChordM);
  EXPECT_DOUBLE_EQ(analysis::defaultEdgelLinkM(behavior::TrenchFinderParams{}.cellM),
                   behavior::TrenchFinderParams{}.maxChordM);
}

TEST(MissionChecks, WarnsOfCellsSmallerThanTwiceTheTurningRadius) {
  const std::string tf =
      "behavior: trench_finder 3\nb_arg: north_lim(m) 1000\nb_arg: south_lim(m) -1000\nb_arg: east_lim(m) 1000\n"
      "b_arg: west_lim(m) -1000\nb_arg: detect_thresh(m) 7\n";
  // Contour tracking (the default) follows the contour whatever the cells: no warning.
  EXPECT_TRUE(cellSizeWarnings(mission::parseMission(kLeg + tf, "test.msn")).empty());
  // The cell-by-cell follow: the default vehicle turns on 8 m, so cells of 10 m (the default)
  // are too small, 16 m are not.
  const std::string cbc = "b_arg: contour_tracking 0\n";
  auto w = cellSizeWarnings(mission::parseMission(kLeg + tf + cbc, "test.msn"));
  ASSERT_EQ(w.size(), 1U);
  EXPECT_EQ(w[0],
            "test.msn:12: the cell_size of trench_finder (10 m) is less than twice the vehicle's turning radius "
            "(vehicle_turn_radius 8 m), so in its cell-by-cell follow (contour_tracking 0) the vehicle cannot turn "
            "onto a cell next to the one it is in; give cell_size 16 m or more");
  EXPECT_TRUE(
      cellSizeWarnings(mission::parseMission(kLeg + tf + cbc + "b_arg: cell_size(m) 16\n", "test.msn")).empty());
  // The region follow visits cells one by one too.
  w = cellSizeWarnings(mission::parseMission(kLeg + tf + "b_arg: follow_mode region\n", "test.msn"));
  ASSERT_EQ(w.size(), 1U);
  EXPECT_NE(w[0].find("(follow_mode region)"), std::string::npos) << w[0];
  // A vehicle turning on 4 m: 10 m cells are large enough.
  EXPECT_TRUE(
      cellSizeWarnings(mission::parseMission("sensor: vehicle_turn_radius(m) 4\n" + kLeg + tf + cbc, "test.msn"))
          .empty());
  // No trench_finder, no cells: nothing to warn of.
  EXPECT_TRUE(cellSizeWarnings(mission::parseMission(kLeg, "test.msn")).empty());
}

}  // namespace
}  // namespace afm::sim

namespace afm::sim {
namespace {

TEST(Gps, FixesAtTheSurfaceResetTheDeadReckonedError) {
  // An unmodelled 15 cm/s current for 10 minutes at 2 m depth, then 5 minutes at the surface.
  const std::string script =
      "sensor: real_x(m) 0\nsensor: real_y(m) 0\nsensor: real_z(m) 2\nsensor: real_current_north(m/s) 0.15\n"
      "sensor: gps_noise(m) 0.5\n"
      "behavior: mission_timer 1\nb_arg: time(s) 900\n"
      "behavior: setpoint 2\nb_arg: depth(m) 2\nb_arg: time(s) 600\n"
      "behavior: setpoint 3\nb_arg: heading(deg) 90\nb_arg: depth(m) 0\nb_arg: speed(m/s) 1.4\n";
  const RunResult run = simulate(mission::parseMission(script, "gps.msn"), flatTerrain(), 1);
  EXPECT_GT(errorAtTime(run, 590), 80.0);  // 0.15 m/s × 590 s
  // Fixes every 30 s at the surface: between them the current adds at most 0.15 × 30 m.
  for (double t = 700; t < 900; t += 1) EXPECT_LT(errorAtTime(run, t), 0.15 * 30 + 3 * 0.5 * 1.5) << t;
  EXPECT_GT(run.metrics["gps_surface_fixes"].get<int>(), 3);
}

}  // namespace
}  // namespace afm::sim
