// The run directory's writer and reader: records written as they come are read back as
// they were, numbers in the documented formats, nothing left behind by an unfinished run.
#include "afm/io/RunWriter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/RunDirectory.hpp"

namespace afm::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunSummary summaryOf(const std::string& name) {
  RunSummary s;
  s.missionName = name;
  s.missionHash = "abc";
  s.frame.originX = 328500;
  s.frame.originY = 4690100;
  s.seed = 3;
  s.behaviors = {{"mission_timer", 1}, {"lawnmower", 2}};
  s.metrics = {{"duration_s", 2.0}, {"feature", {{"level_m", 7.5}, {"mode", "contour"}}}};
  return s;
}

TEST(RunWriter, StreamsRowsInTheDocumentedFormat) {
  test::ScratchDir dir;
  {
    RunWriter w(dir / "run", "P_state: one\n");
    TrackRecord t;
    t.t = 1;
    t.north = 2.00049;
    t.east = -0.0001;  // prints as 0.000, not -0.000
    t.headingDeg = 90;
    t.altitudeM = kNaN;  // an empty field
    t.bottomDepthM = kNaN;
    t.state = "lawnmower:lane 1";
    t.compassDeg = 88.90004;  // what the sensors read, to 0.0001°, 0.0001 m/s and 1 mm
    t.speedLogMps = 1.05;
    t.depthSensorM = kNaN;
    w.track(t);
    PingRecord p{0.2, 1, 2, 3, 4, 5, -1.234, "no_return", kNaN, kNaN, 6.5};
    w.ping(p);
    w.fix({0, "gps_launch", "ok", 1, 2, 1, 2, 1, 2, 0, 0, 0, 0, 2.5});
    w.event({0.0004, "sim", "launch", "launched"});
    RunSummary s = summaryOf("tiny");
    const auto j = w.finish(s, nullptr, "", {});
    EXPECT_FALSE(j.contains("mapping"));
    EXPECT_EQ(j["files"].size(), 6U);
  }
  EXPECT_EQ(readFile(dir / "run" / "mission.msn"), "P_state: one\n");
  EXPECT_EQ(readFile(dir / "run" / "track.csv"),
            "t,north,east,depth,heading_deg,pitch_deg,speed_mps,nav_north,nav_east,nav_heading_deg,nav_error_m,"
            "altitude_m,bottom_depth_m,grounded,state,compass_deg,speed_log_mps,depth_sensor_m\n"
            "1.0,2.000,0.000,0.000,90.00,0.00,0.000,0.000,0.000,0.00,0.000,,,0,lawnmower:lane 1,88.9000,1.0500,\n");
  EXPECT_EQ(readFile(dir / "run" / "fixes.csv"),
            "t,kind,status,north,east,true_north,true_east,prior_north,prior_east,error_m,prior_error_m,residual_m,"
            "beacons,sigma_m\n"
            "0.0,gps_launch,ok,1.000,2.000,1.000,2.000,1.000,2.000,0.000,0.000,0.000,0,2.500\n");
  EXPECT_EQ(readFile(dir / "run" / "pings.csv"),
            "t,north,east,nav_north,nav_east,depth,pitch_deg,status,slant_range_m,bottom_depth_m,filtered_depth_m\n"
            "0.2,1.000,2.000,3.000,4.000,5.000,-1.23,no_return,,,6.500\n");
  EXPECT_EQ(readFile(dir / "run" / "events.jsonl"),
            "{\"detail\":\"launched\",\"kind\":\"launch\",\"source\":\"sim\",\"t\":0.0}\n");
  const RunDirectory run = openRunDirectory(dir / "run");
  EXPECT_EQ(run.missionName, "tiny");
  EXPECT_DOUBLE_EQ(run.frame.originX, 328500);
  ASSERT_TRUE(run.featureLevelM().has_value());
  EXPECT_EQ(*run.featureLevelM(), 7.5);
  EXPECT_EQ(run.featureModeName().value_or(""), "contour");
  EXPECT_EQ(run.track().text("state")[0], "lawnmower:lane 1");
}

TEST(RunDirectory, TrackPingsFixesAndEventsReadBackAsTheRecordsWritten) {
  test::ScratchDir dir;
  TrackRecord t;
  t.t = 1.5;
  t.north = 2.25;
  t.east = -3.5;
  t.depth = 4;
  t.headingDeg = 359.5;
  t.pitchDeg = -2.5;
  t.speedMps = 1.25;
  t.navNorth = 2.5;
  t.navEast = -3.25;
  t.navHeadingDeg = 1.5;
  t.navErrorM = 0.354;
  t.altitudeM = kNaN;
  t.bottomDepthM = 7.125;
  t.grounded = true;
  t.state = "trench_finder:track";
  t.compassDeg = 358.25;
  t.speedLogMps = 1.3;
  t.depthSensorM = kNaN;
  const PingRecord p{0.2, 1, 2, 3, 4, 5, -1.25, "valid", 6.5, 11.5, 11.25};
  const FixRecord f{30, "gps_surface", "ok", 1, 2, 1.5, 2.5, 0.5, 1.5, 0.707, 1.414, 0.25, 0, 3};
  const EventRecord e{12.5, "trench_finder", "state", "seek -> track"};
  {
    RunWriter w(dir / "run", "P_state: one\n");
    w.track(t);
    w.ping(p);
    w.fix(f);
    w.event(e);
    RunSummary s = summaryOf("round trip");
    w.finish(s, nullptr, "", {});
  }
  const RunDirectory run = openRunDirectory(dir / "run");
  const auto tracks = run.trackRecords();
  ASSERT_EQ(tracks.size(), 1U);
  const TrackRecord& u = tracks[0];
  EXPECT_EQ(u.t, t.t);
  EXPECT_EQ(u.north, t.north);
  EXPECT_EQ(u.east, t.east);
  EXPECT_EQ(u.depth, t.depth);
  EXPECT_EQ(u.headingDeg, t.headingDeg);
  EXPECT_EQ(u.pitchDeg, t.pitchDeg);
  EXPECT_EQ(u.speedMps, t.speedMps);
  EXPECT_EQ(u.navNorth, t.navNorth);
  EXPECT_EQ(u.navEast, t.navEast);
  EXPECT_EQ(u.navHeadingDeg, t.navHeadingDeg);
  EXPECT_EQ(u.navErrorM, t.navErrorM);
  EXPECT_TRUE(std::isnan(u.altitudeM));
  EXPECT_EQ(u.bottomDepthM, t.bottomDepthM);
  EXPECT_TRUE(u.grounded);
  EXPECT_EQ(u.state, t.state);
  EXPECT_EQ(u.compassDeg, t.compassDeg);
  EXPECT_EQ(u.speedLogMps, t.speedLogMps);
  EXPECT_TRUE(std::isnan(u.depthSensorM));
  const auto pings = run.pingRecords();
  ASSERT_EQ(pings.size(), 1U);
  EXPECT_EQ(pings[0].t, p.t);
  EXPECT_EQ(pings[0].navEast, p.navEast);
  EXPECT_EQ(pings[0].pitchDeg, p.pitchDeg);
  EXPECT_EQ(pings[0].status, p.status);
  EXPECT_EQ(pings[0].slantRangeM, p.slantRangeM);
  EXPECT_EQ(pings[0].filteredDepthM, p.filteredDepthM);
  const auto fixes = run.fixRecords();
  ASSERT_EQ(fixes.size(), 1U);
  EXPECT_EQ(fixes[0].kind, f.kind);
  EXPECT_EQ(fixes[0].trueEast, f.trueEast);
  EXPECT_EQ(fixes[0].priorErrorM, f.priorErrorM);
  EXPECT_EQ(fixes[0].residualM, f.residualM);
  EXPECT_EQ(fixes[0].sigmaM, f.sigmaM);
  const auto events = run.events();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].t, e.t);
  EXPECT_EQ(events[0].source, e.source);
  EXPECT_EQ(events[0].kind, e.kind);
  EXPECT_EQ(events[0].detail, e.detail);
}

TEST(RunDirectory, AnOlderTrackWithoutTheSensorColumnsReadsThemAsNaN) {
  test::ScratchDir dir;
  {
    RunWriter w(dir / "run", "P_state: one\n");
    RunSummary s = summaryOf("older");
    w.finish(s, nullptr, "", {});
  }
  writeFileAtomically(dir / "run" / "track.csv",
                      "t,north,east,depth,heading_deg,nav_north,nav_east,nav_error_m,altitude_m,bottom_depth_m,state\n"
                      "0.0,1.000,2.000,3.000,90.00,1.000,2.000,0.000,4.000,7.000,none\n");
  writeFileAtomically(dir / "run" / "events.jsonl", "{\"t\":1}\n\n[1,2]\n");
  const RunDirectory run = openRunDirectory(dir / "run");
  const auto tracks = run.trackRecords();
  ASSERT_EQ(tracks.size(), 1U);
  EXPECT_EQ(tracks[0].bottomDepthM, 7.0);
  EXPECT_TRUE(std::isnan(tracks[0].compassDeg));
  EXPECT_TRUE(std::isnan(tracks[0].speedLogMps));
  EXPECT_FALSE(tracks[0].grounded);
  try {
    (void)run.events();
    ADD_FAILURE() << "a line that is not an event object was read";
  } catch (const ParseError& err) {
    EXPECT_NE(std::string(err.what()).find("events.jsonl:3: not a JSON object with a time 't'"), std::string::npos)
        << err.what();
  }
}

TEST(RunWriter, WritesTheMapsCellsAndHitsAndTheReaderGetsTheCellsBack) {
  test::ScratchDir dir;
  mapping::GridMaps maps(mapping::GridSpec::forZone(0, 30, 0, 20, 10));
  maps.visit({0, 0}, 1.5);
  maps.addDepth({0, 0}, 6.0);
  maps.visit({2, 1}, 4.0);
  maps.addDepth({2, 1}, 8.0);
  maps.addFeature({2, 1}, 7.25, 4.5);
  {
    RunWriter w(dir / "run", "");
    RunSummary s = summaryOf("maps");
    const auto j = w.finish(s, &maps, "lawnmower", {{4.5, 1, 1}});
    EXPECT_EQ(j["mapping"]["behavior"], "lawnmower");
    EXPECT_EQ(j["mapping"]["rows"], 3);
    EXPECT_EQ(j["mapping"]["cells_visited"], 2);
    EXPECT_EQ(j["mapping"]["feature_cells"], 1);
    EXPECT_EQ(j["files"].back(), "cells.csv");
  }
  EXPECT_EQ(readFile(dir / "run" / "hits.csv"), "t,feature_cells,true_cells_found\n4.5,1,1\n");
  const RunDirectory run = openRunDirectory(dir / "run");
  const auto cells = run.cells();
  ASSERT_EQ(cells.size(), 2U);
  EXPECT_EQ(cells[0].row, 0);
  EXPECT_EQ(cells[0].col, 0);
  EXPECT_DOUBLE_EQ(cells[0].north, 5.0);
  EXPECT_EQ(cells[0].visits, 1);
  EXPECT_EQ(cells[0].featureCount, 0);
  EXPECT_TRUE(std::isnan(cells[0].featureMeanDepthM));
  EXPECT_DOUBLE_EQ(cells[0].meanDepthM, 6.0);
  EXPECT_EQ(cells[1].row, 2);
  EXPECT_EQ(cells[1].col, 1);
  EXPECT_EQ(cells[1].featureCount, 1);
  EXPECT_DOUBLE_EQ(cells[1].featureMeanDepthM, 7.25);
  EXPECT_DOUBLE_EQ(cells[1].firstFeatureS, 4.5);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "maps" / "feature.tif"));
}

TEST(RunWriter, AnUnfinishedRunLeavesNothingBehind) {
  test::ScratchDir dir;
  {
    RunWriter w(dir / "run", "");
    w.track({});
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  std::error_code ec;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path(), ec));
}

TEST(RunWriter, RefusesToReplaceADirectoryThatIsNotARun) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir / "precious");
  writeFileAtomically(dir / "precious" / "notes.txt", "keep me");
  EXPECT_EQ(test::messageOf([&] { RunWriter w(dir / "precious", ""); }),
            "'" + (dir / "precious").string() +
                "' exists and is not an afm run directory; give a new path, or remove it first");
  EXPECT_EQ(readFile(dir / "precious" / "notes.txt"), "keep me");
}

TEST(RunBehaviors, ReadsTypesPrioritiesNumbersAndChoicesOfACanonicalScript) {
  const auto bs = readRunBehaviors(
      "# a comment\nP_state: one\nsensor: real_z(m) 1.5\nbehavior: mission_timer 1\nb_arg: time(s) 600\n"
      "behavior: trench_finder 2\nb_arg: north_lim(m) 1600 # north\nb_arg: search_mode spiral\n"
      "b_arg: detect_thresh(m) 7.5\n");
  ASSERT_EQ(bs.size(), 2U);
  EXPECT_EQ(bs[0].type, "mission_timer");
  EXPECT_EQ(bs[0].priority, 1);
  EXPECT_EQ(bs[0].number("time"), 600);
  EXPECT_EQ(bs[1].type, "trench_finder");
  EXPECT_EQ(bs[1].priority, 2);
  EXPECT_EQ(bs[1].number("north_lim"), 1600);
  EXPECT_EQ(bs[1].number("detect_thresh"), 7.5);
  EXPECT_FALSE(bs[1].has("search_mode"));  // not a number: a choice
  EXPECT_EQ(bs[1].choice("search_mode"), "spiral");
  EXPECT_EQ(bs[1].choice("detect_type"), std::nullopt);
  EXPECT_TRUE(std::isnan(bs[1].number("south_lim")));
}

TEST(RunDirectory, CellsWithAFractionalRowAreAParseErrorNamingTheLine) {
  test::ScratchDir dir;
  test::writeFile(dir / "summary.json", R"({"frame": {"crs_wkt": "", "origin": {"x": 0, "y": 0}}})");
  test::writeFile(dir / "cells.csv",
                  "row,col,north,east,visits,first_visit_s,feature_count,feature_mean_depth_m,first_feature_s,"
                  "mean_depth_m\n0,0,5,5,1,0.0,0,,,6\n1.5,0,5,5,1,0.0,0,,,6\n");
  const RunDirectory run = openRunDirectory(dir.path());
  EXPECT_EQ(test::messageOf([&] { (void)run.cells(); }),
            (dir / "cells.csv").string() + ":3: row is '1.5', but should be a whole number");
}

}  // namespace
}  // namespace afm::io
