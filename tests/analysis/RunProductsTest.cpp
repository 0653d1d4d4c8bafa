// The run-directory products on a tiny hand-written run: which pings count, where the level
// comes from, the grid from cells.csv, the zone, and vector contours filtered by level and method.
#include "afm/analysis/RunProducts.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "TestSupport.hpp"
#include "afm/analysis/ContourCompare.hpp"
#include "afm/core/Error.hpp"
#include "afm/geo/Crs.hpp"

namespace afm::analysis {
namespace {

namespace fs = std::filesystem;

//! A run of four valid pings going east over 6 → 8 m, a dropout and a valid ping with no
//! filtered depth among them, and a 3 × 3 grid of 10 m cells.
void writeRun(const fs::path& dir, bool withMapping, bool withLevel) {
  fs::create_directories(dir);
  nlohmann::json s;
  s["frame"] = {{"crs_wkt", geo::Crs::fromUserText("EPSG:32619", "test").wkt()},
                {"origin", {{"x", 1000.0}, {"y", 2000.0}}}};
  if (withLevel) s["metrics"]["feature"]["level_m"] = 7.0;
  if (withMapping) {
    s["mapping"] = {{"cell_size_m", 10.0}, {"rows", 3}, {"cols", 3}, {"south_m", 0.0}, {"west_m", 0.0}};
  }
  test::writeFile(dir / "summary.json", s.dump(2));
  test::writeFile(
      dir / "pings.csv",
      "t,north,east,nav_north,nav_east,depth,pitch_deg,status,slant_range_m,bottom_depth_m,filtered_depth_m\n"
      "0,5,0,5,1,1.5,0,valid,4.5,6,6.0\n"
      "1,5,1,5,2,1.5,0,dropout,,,\n"
      "2,5,2,5,3,1.5,0,valid,5,6.5,6.5\n"
      "3,5,3,5,4,1.5,0,valid,5,9,\n"
      "4,5,4,5,5,1.5,0,valid,6,7.5,7.5\n"
      "5,5,5,5,6,1.5,0,false_return,1,3,3.0\n"
      "6,5,6,5,7,1.5,0,valid,6.5,8,8.0\n");
  test::writeFile(dir / "cells.csv",
                  "row,col,mean_depth_m\n0,0,6\n0,1,7.5\n0,2,9\n1,0,6\n1,1,7.5\n1,2,9\n2,0,6\n2,1,7.5\n2,2,9\n");
}

TEST(RunProducts, ValidPingsAreTheValidOnesWithAFilteredDepthAtTheirNavigatedPositions) {
  test::ScratchDir d;
  writeRun(d / "run", true, true);
  const auto run = io::openRunDirectory(d / "run");
  const auto p = validPings(run);
  ASSERT_EQ(p.size(), 4U);
  EXPECT_DOUBLE_EQ(p[1].t, 2.0);
  EXPECT_DOUBLE_EQ(p[1].east, 3.0);  // nav_east, not east
  EXPECT_DOUBLE_EQ(p[2].depthM, 7.5);
  // Each carries its own depth, and whether a ping without a return (the dropout) came
  // before it; a valid ping left out for its filtered depth, or a false return, is no gap.
  EXPECT_DOUBLE_EQ(p[1].rawDepthM, 6.5);
  EXPECT_FALSE(p[0].afterGap);
  EXPECT_TRUE(p[1].afterGap);
  EXPECT_DOUBLE_EQ(p[1].gapM, 1.0);  // the dropout's navigated position, 1 m from the sample before
  EXPECT_DOUBLE_EQ(p[0].gapM, 0.0);
  EXPECT_FALSE(p[2].afterGap);
  EXPECT_FALSE(p[3].afterGap);
}

TEST(RunProducts, TheLevelComesFromTheOptionTheSummaryOrTheMission) {
  test::ScratchDir d;
  writeRun(d / "run", true, true);
  writeRun(d / "bare", false, false);
  EXPECT_EQ(runLevel(io::openRunDirectory(d / "run"), 6.5)->source, afm::option("level"));
  const auto fromSummary = runLevel(io::openRunDirectory(d / "run"), std::nullopt);
  ASSERT_TRUE(fromSummary);
  EXPECT_DOUBLE_EQ(fromSummary->levelM, 7.0);
  EXPECT_EQ(fromSummary->source, "summary.json metrics.feature.level_m");
  EXPECT_FALSE(runLevel(io::openRunDirectory(d / "bare"), std::nullopt));
  fs::copy_file(test::dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", d / "bare" / "mission.msn");
  const auto fromMission = runLevel(io::openRunDirectory(d / "bare"), std::nullopt);
  ASSERT_TRUE(fromMission);
  EXPECT_DOUBLE_EQ(fromMission->levelM, 7.0);
  EXPECT_EQ(fromMission->source, "mission.msn trench_finder detect_thresh");
  const auto zone = runZone(io::openRunDirectory(d / "bare"));
  ASSERT_TRUE(zone);
  EXPECT_DOUBLE_EQ(zone->north, 1600.0);
  EXPECT_DOUBLE_EQ(zone->west, 200.0);
  EXPECT_EQ(zone->source, "mission.msn trench_finder limits");
}

TEST(RunProducts, ReconstructsBothMethodsAtKnownPlaces) {
  test::ScratchDir d;
  writeRun(d / "run", true, true);
  const auto run = io::openRunDirectory(d / "run");
  RunContourOptions o;
  o.method = ReconMethod::Both;
  const auto c = reconstructRunContour(run, o);
  EXPECT_DOUBLE_EQ(c.maxGapM, 40.0);
  EXPECT_EQ(c.validPings, 4U);
  // Only one crossing of 7 m (6.5 at east 3 → 7.5 at east 5): no line, one isolated edgel.
  EXPECT_EQ(c.edgels, 1U);
  EXPECT_EQ(c.isolatedEdgels, 1U);
  EXPECT_TRUE(c.edgelLines.empty());
  // Grid: centres at east 5, 15, 25 with 6, 7.5, 9 m: 7 m at east 5 + 10·(1/1.5).
  ASSERT_EQ(c.gridLines.size(), 1U);
  for (const auto& p : c.gridLines[0].points) EXPECT_NEAR(p.east, 5 + 10 / 1.5, 1e-12);
  const auto j = describeRunContour(c);
  EXPECT_EQ(j["methods"]["grid"]["lines"], 1);
  EXPECT_EQ(j["methods"]["edgels"]["isolated_edgels"], 1);
  const auto zone = runZone(run);
  ASSERT_TRUE(zone);
  EXPECT_DOUBLE_EQ(zone->east, 30.0);
  EXPECT_EQ(zone->source, "summary.json mapping grid");
  o.method = ReconMethod::Grid;
  const auto g = describeRunContour(reconstructRunContour(run, o));
  EXPECT_TRUE(g["methods"].contains("grid"));
  EXPECT_FALSE(g["methods"].contains("edgels"));
  o.method = ReconMethod::Edgels;
  const auto e = describeRunContour(reconstructRunContour(run, o));
  EXPECT_FALSE(e["methods"].contains("grid"));
  o.levelM = 8.5;
  EXPECT_THROW((void)reconstructRunContour(run, o), GeometryError);  // the pings reach 8 m at most
}

TEST(RunProducts, ACellOutsideTheGridNamesItsLine) {
  test::ScratchDir d;
  writeRun(d / "run", true, true);
  test::writeFile(d / "run" / "cells.csv", "row,col,mean_depth_m\n0,0,6\n3,0,6\n");
  const auto run = io::openRunDirectory(d / "run");
  try {
    (void)runCellDepths(run, gridForContours(run));
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), (d / "run" / "cells.csv").string() +
                                         ":3: cell (row 3, col 0) lies outside the 3 × 3 grid of summary.json");
  }
}

TEST(ContourFiles, AVectorContourIsFilteredByLevelAndMethod) {
  test::ScratchDir d;
  const auto p = (d / "c.geojson").string();
  test::writeFile(p,
                  R"({"type":"FeatureCollection","features":[
{"type":"Feature","properties":{"level":7,"method":"edgels"},"geometry":{"type":"LineString","coordinates":[[0,0],[10,0]]}},
{"type":"Feature","properties":{"level":7,"method":"grid"},"geometry":{"type":"LineString","coordinates":[[0,1],[20,1]]}},
{"type":"Feature","properties":{"level":6,"method":"edgels"},"geometry":{"type":"LineString","coordinates":[[0,2],[30,2]]}}]})");
  EXPECT_EQ(vectorLevels(p), (std::vector<double>{6, 7}));
  auto s = loadContourSource(p, 7, "", "recon");
  ASSERT_EQ(s.lines.size(), 1U);
  EXPECT_EQ(s.method, "edgels");
  EXPECT_DOUBLE_EQ(s.lines[0][1].x, 10.0);
  s = loadContourSource(p, 7, "grid", "recon");
  ASSERT_EQ(s.lines.size(), 1U);
  EXPECT_DOUBLE_EQ(s.lines[0][1].x, 20.0);
  try {
    (void)loadContourSource(p, 8, "", "truth");
    FAIL() << "no error";
  } catch (const GeometryError& e) {
    EXPECT_EQ(std::string(e.what()),
              "the truth '" + p + "' has no line at level 8 m (its levels: 6, 7); give level one of its levels");
  }
}

}  // namespace
}  // namespace afm::analysis
