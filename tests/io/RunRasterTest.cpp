// The layers of a run's maps rebuilt from a hand-made cells.csv and summary.json: values at
// known cells, nodata, types and tags, and the errors for runs without maps.
#include "afm/io/RunRaster.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"

namespace afm::io {
namespace {

// A 3 × 4 grid of 5 m cells, south-west corner at north −10, east 20.
const char* kSummary = R"({"mission": {"name": "tiny", "hash": "fnv1a64:00000000000000aa"},
  "frame": {"crs": "", "crs_wkt": "", "origin": {"x": 328500.0, "y": 4690100.0}},
  "metrics": {"feature": {"level_m": 7.5}},
  "mapping": {"cell_size_m": 5, "rows": 3, "cols": 4, "south_m": -10, "west_m": 20}})";

const char* kCells =
    "row,col,north,east,visits,first_visit_s,feature_count,feature_mean_depth_m,first_feature_s,mean_depth_m\n"
    "0,0,-7.50,22.50,3,12.5,0,,,6.250\n"
    "2,3,2.50,37.50,7,40.0,2,7.125,41.0,7.000\n";

RunDirectory tinyRun(const test::ScratchDir& dir, const std::string& summary = kSummary) {
  test::writeFile(dir / "summary.json", summary);
  test::writeFile(dir / "cells.csv", kCells);
  return openRunDirectory(dir.path());
}

double at(const RunGrid& g, int row, int col) {
  return g.values[static_cast<std::size_t>(g.grid.index({row, col}))];
}

TEST(RunRaster, TheGridComesFromTheSummary) {
  test::ScratchDir dir;
  const auto g = runGrid(tinyRun(dir));
  EXPECT_DOUBLE_EQ(g.cellM, 5.0);
  EXPECT_DOUBLE_EQ(g.southM, -10.0);
  EXPECT_DOUBLE_EQ(g.westM, 20.0);
  EXPECT_EQ(g.rows, 3);
  EXPECT_EQ(g.cols, 4);
}

TEST(RunRaster, EachLayerHoldsItsColumnAtTheVisitedCells) {
  test::ScratchDir dir;
  const RunDirectory run = tinyRun(dir);
  struct Case {
    RunLayer layer;
    double sw;         // cell (0, 0)
    double ne;         // cell (2, 3)
    double elsewhere;  // NaN = nodata
    RasterType type;
    double nodata;
  };
  const double nan = std::nan("");
  for (const Case& c : {Case{RunLayer::Feature, 0, 2, nan, RasterType::UInt16, 65535},
                        Case{RunLayer::FeatureDepth, nan, 7.125, nan, RasterType::Float32, -9999},
                        Case{RunLayer::Visitation, 1, 1, 0, RasterType::UInt16, 65535},
                        Case{RunLayer::Count, 3, 7, 0, RasterType::UInt16, 65535},
                        Case{RunLayer::Depth, 6.25, 7.0, nan, RasterType::Float32, -9999},
                        Case{RunLayer::FirstVisit, 12.5, 40.0, nan, RasterType::Float32, -9999}}) {
    const RunGrid g = runLayerGrid(run, c.layer);
    const std::string name = runLayerName(c.layer);
    ASSERT_EQ(g.values.size(), 12U) << name;
    const auto same = [](double a, double b) { return std::isnan(b) ? std::isnan(a) : a == b; };
    EXPECT_TRUE(same(at(g, 0, 0), c.sw)) << name << " " << at(g, 0, 0);
    EXPECT_TRUE(same(at(g, 2, 3), c.ne)) << name << " " << at(g, 2, 3);
    for (const auto cell : {mapping::Cell{0, 1}, mapping::Cell{1, 0}, mapping::Cell{2, 0}, mapping::Cell{0, 3}}) {
      EXPECT_TRUE(same(at(g, cell.row, cell.col), c.elsewhere)) << name << " " << cell.row << "," << cell.col;
    }
    EXPECT_EQ(g.meta.type, c.type) << name;
    EXPECT_DOUBLE_EQ(g.meta.nodata, c.nodata) << name;
    EXPECT_EQ(g.meta.tags.at("AFM_CELL_SIZE_M"), "5") << name;
    EXPECT_EQ(g.meta.tags.at("AFM_MISSION_HASH"), "fnv1a64:00000000000000aa") << name;
    EXPECT_EQ(g.meta.tags.at("AFM_MISSION_NAME"), "tiny") << name;
    EXPECT_EQ(g.meta.tags.at("AFM_LEVEL_M"), "7.5") << name;
    EXPECT_FALSE(g.meta.tags.at("AFM_LAYER").empty()) << name;
    EXPECT_EQ(parseRunLayer(name), c.layer);
  }
}

TEST(RunRaster, CountsStopOneBelowTheNodataValue) {
  test::ScratchDir dir;
  test::writeFile(dir / "summary.json", kSummary);
  test::writeFile(dir / "cells.csv", std::string(kCells) + "1,1,-2.5,27.5,70000,3.0,65535,7.0,4.0,7.0\n");
  const RunDirectory run = openRunDirectory(dir.path());
  EXPECT_EQ(at(runLayerGrid(run, RunLayer::Count), 1, 1), 65534.0);
  EXPECT_EQ(at(runLayerGrid(run, RunLayer::Feature), 1, 1), 65534.0);
  EXPECT_EQ(at(runLayerGrid(run, RunLayer::Count), 2, 3), 7.0);
}

TEST(RunRaster, UnknownLayerNamesTheAcceptedOnes) {
  EXPECT_EQ(test::messageOf([] { (void)parseRunLayer("features"); }),
            "layer 'features' is not a layer of a run; use one of feature, feature-depth, visitation, count, depth, "
            "first-visit");
}

TEST(RunRaster, ARunWithoutMapsNamesTheRunDirectory) {
  test::ScratchDir dir;
  test::writeFile(dir / "summary.json", R"({"frame": {"crs_wkt": "", "origin": {"x": 0, "y": 0}}})");
  const RunDirectory run = openRunDirectory(dir.path());
  const std::string m = test::messageOf([&] { (void)runLayerGrid(run, RunLayer::Depth); });
  EXPECT_EQ(m, "the run directory " + dir.path().string() +
                   " has no maps (its summary.json has no 'mapping'); only a run whose mission builds a feature map "
                   "(trench_finder, or a lawnmower given a detect_thresh) has layers to export");
  EXPECT_THROW((void)runLayerGrid(run, RunLayer::Depth), IoError);
}

TEST(RunRaster, AMissingCellsFileIsAnIoError) {
  test::ScratchDir dir;
  test::writeFile(dir / "summary.json", kSummary);
  const RunDirectory run = openRunDirectory(dir.path());
  EXPECT_THROW((void)runLayerGrid(run, RunLayer::Count), IoError);
}

TEST(RunRaster, BadGridsAndCellsNameTheFileAndKey) {
  test::ScratchDir dir;
  std::string s = kSummary;
  s.replace(s.find("\"rows\": 3"), 9, "\"rows\": 0");
  const RunDirectory run = tinyRun(dir, s);
  EXPECT_EQ(test::messageOf([&] { (void)runGrid(run); }),
            (dir / "summary.json").string() + ": mapping.rows is 0, but should be a whole number from 1 to 1000000");
  // Each axis within its range, but together a grid no afm run has: refused before a layer
  // of 10^12 cells is allocated.
  s = kSummary;
  s.replace(s.find("\"rows\": 3, \"cols\": 4"), 20, "\"rows\": 1000000, \"cols\": 1000000");
  const RunDirectory huge = tinyRun(dir, s);
  const std::string refusal = (dir / "summary.json").string() +
                              ": mapping.rows × mapping.cols is 1000000 × 1000000 = 1000000000000 cells, more than "
                              "the 10000000 of a map grid afm makes; re-run afm simulate to rewrite the run";
  EXPECT_EQ(test::messageOf([&] { (void)runGrid(huge); }), refusal);
  EXPECT_EQ(test::messageOf([&] { (void)runLayerGrid(huge, RunLayer::Depth); }), refusal);
  EXPECT_THROW((void)runGrid(huge), ParseError);
  test::writeFile(dir / "summary.json", kSummary);
  test::writeFile(dir / "cells.csv", std::string(kCells) + "3,0,0,0,1,1,0,,,1\n");
  EXPECT_EQ(test::messageOf([&] { (void)runLayerGrid(openRunDirectory(dir.path()), RunLayer::Count); }),
            (dir / "cells.csv").string() + ":4: cell (row 3, col 0) is outside the run's grid of 3 rows and 4 columns");
}

}  // namespace
}  // namespace afm::io
