#include "afm/mapping/GridMaps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "afm/core/Error.hpp"

using afm::mapping::Cell;
using afm::mapping::GridMaps;
using afm::mapping::GridSpec;

TEST(GridSpec, ForZoneRoundsUpAndToleratesRounding) {
  const GridSpec s = GridSpec::forZone(200, 1600, 200, 2000, 10);
  EXPECT_EQ(s.rows, 140);
  EXPECT_EQ(s.cols, 180);
  EXPECT_DOUBLE_EQ(s.southM, 200);
  EXPECT_DOUBLE_EQ(s.westM, 200);
  const GridSpec t = GridSpec::forZone(0, 25, -5, 10, 10);
  EXPECT_EQ(t.rows, 3);
  EXPECT_EQ(t.cols, 2);
  EXPECT_DOUBLE_EQ(t.northM(), 30);
  EXPECT_DOUBLE_EQ(t.eastM(), 15);
  const GridSpec u = GridSpec::forZone(0, 100, 0, 0.3, 0.1);  // 100/0.1 = 1000.0000000000001
  EXPECT_EQ(u.rows, 1000);
  EXPECT_EQ(u.cols, 3);
  EXPECT_EQ(u.cellCount(), 3000u);
}

TEST(GridSpec, ForZoneRejectsBadZones) {
  EXPECT_THROW(GridSpec::forZone(0, 10, 0, 10, 0), afm::UsageError);
  EXPECT_THROW(GridSpec::forZone(0, 10, 0, 10, -1), afm::UsageError);
  EXPECT_THROW(GridSpec::forZone(10, 10, 0, 10, 1), afm::UsageError);
  EXPECT_THROW(GridSpec::forZone(0, 10, 5, 4, 1), afm::UsageError);
  EXPECT_THROW(GridSpec::forZone(0, NAN, 0, 10, 1), afm::UsageError);
}

//! What afm::Error `f` throws, or "(no error)".
template <typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const afm::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GridSpec, ForZoneRefusesAGridOfTooManyCellsAndNamesACellSizeThatFits) {
  // A 200 km square in 10 m cells (a limit mistyped by two zeros): 20000 rows and columns,
  // each far within an int, 400 million cells together. Refused before anything is allocated.
  EXPECT_EQ(messageOf([] { (void)GridSpec::forZone(-1e5, 1e5, -1e5, 1e5, 10); }),
            "the map grid would have too many cells: the zone (north -1e+05 to 1e+05 m, east -1e+05 to 1e+05 m) at a "
            "cell size of 10 m would be 20000 rows by 20000 columns, 400000000 cells, more than the limit of "
            "10000000; give a smaller zone, or a cell size of at least 64 m");
  // The size it names fits, the next smaller one does not.
  EXPECT_EQ(GridSpec::forZone(-1e5, 1e5, -1e5, 1e5, 64).cellCount(), 3125U * 3125U);
  EXPECT_THROW((void)GridSpec::forZone(-1e5, 1e5, -1e5, 1e5, 63), afm::UsageError);
  // Exactly the limit is a grid, a row more is not.
  EXPECT_EQ(GridSpec::forZone(0, 1000, 0, 10000, 1).cellCount(), 10000000U);
  EXPECT_THROW((void)GridSpec::forZone(0, 1001, 0, 10000, 1), afm::UsageError);
  // Rows × columns beyond an int, though each axis is well within one.
  EXPECT_THROW((void)GridSpec::forZone(0, 1e8, 0, 1e8, 1), afm::UsageError);
  // A zone one cell high: the columns alone decide, and the size named fits.
  EXPECT_EQ(messageOf([] { (void)GridSpec::forZone(0, 0.5, 0, 1e9, 1); }),
            "the map grid would have too many cells: the zone (north 0 to 0.5 m, east 0 to 1e+09 m) at a cell size "
            "of 1 m would be 1 row by 1000000000 columns, 1000000000 cells, more than the limit of 10000000; give a "
            "smaller zone, or a cell size of at least 100 m");
  EXPECT_EQ(GridSpec::forZone(0, 0.5, 0, 1e9, 100).cellCount(), 10000000U);
  // A zone beyond any grid still gets a size that fits.
  const std::string m = messageOf([] { (void)GridSpec::forZone(-1e300, 1e300, -1e300, 1e300, 1); });
  EXPECT_NE(
      m.find("cells, more than the limit of 10000000; give a smaller zone, or a cell size of at least 6.4e+296 m"),
      std::string::npos)
      << m;
}

TEST(GridSpec, TheRefusalNamesTheZoneAndCellSizeAsTheCallerSpellsThem) {
  EXPECT_EQ(messageOf([] {
              (void)GridSpec::forZone(0, 1400, 0, 1800, 0.01,
                                      {"the zone of lawnmower in run/mission.msn", "", afm::option("cell_size_m"), {}});
            }),
            "the map grid would have too many cells: the zone of lawnmower in run/mission.msn (north 0 to 1400 m, "
            "east 0 to 1800 m) at a cell size of 0.01 m would be 140000 rows by 180000 columns, 25200000000 cells, "
            "more than the limit of 10000000; give a cell_size_m of at least 0.51 m");
  EXPECT_EQ(GridSpec::forZone(0, 1400, 0, 1800, 0.51).cellCount(), 2746U * 3530U);
  EXPECT_THROW((void)GridSpec::forZone(0, 1400, 0, 1800, 0.5), afm::UsageError);
  const std::string m =
      messageOf([] { (void)GridSpec::forZone(-1e5, 1e5, -1e5, 1e5, 10, afm::mapping::behaviorGridNames()); });
  EXPECT_NE(
      m.find("; give a smaller zone (north_lim, south_lim, east_lim and west_lim), or a cell_size of at least 64 m"),
      std::string::npos)
      << m;
  EXPECT_EQ(afm::mapping::kMaxGridCells, 10000000U);
}

TEST(GridSpec, IndexCentreContains) {
  const GridSpec s = GridSpec::forZone(100, 130, 50, 90, 10);  // 3 rows, 4 cols
  EXPECT_EQ(s.index({0, 0}), 0);
  EXPECT_EQ(s.index({0, 3}), 3);
  EXPECT_EQ(s.index({1, 0}), 4);
  EXPECT_EQ(s.index({2, 3}), 11);
  EXPECT_EQ(s.cellOf(6), (Cell{1, 2}));
  EXPECT_DOUBLE_EQ(s.centre({0, 0}).north, 105);
  EXPECT_DOUBLE_EQ(s.centre({0, 0}).east, 55);
  EXPECT_DOUBLE_EQ(s.centre({2, 3}).north, 125);
  EXPECT_DOUBLE_EQ(s.centre({2, 3}).east, 85);
  EXPECT_TRUE(s.contains({0, 0}));
  EXPECT_TRUE(s.contains({2, 3}));
  EXPECT_FALSE(s.contains({3, 0}));
  EXPECT_FALSE(s.contains({0, 4}));
  EXPECT_FALSE(s.contains({-1, 0}));
  EXPECT_FALSE(s.contains({0, -1}));
}

TEST(GridSpec, CellAtEdges) {
  const GridSpec s = GridSpec::forZone(100, 130, 50, 90, 10);
  EXPECT_EQ(s.cellAt(100, 50), (Cell{0, 0}));  // south-west corner
  EXPECT_EQ(s.cellAt(130, 90), (Cell{2, 3}));  // north-east corner: closed grid
  EXPECT_EQ(s.cellAt(110, 60), (Cell{1, 1}));  // an interior boundary goes north/east
  EXPECT_EQ(s.cellAt(109.999, 59.999), (Cell{0, 0}));
  EXPECT_EQ(s.cellAt(125, 51), (Cell{2, 0}));
  EXPECT_EQ(s.cellAt(130, 50), (Cell{2, 0}));
  EXPECT_FALSE(s.cellAt(99.999, 60).has_value());
  EXPECT_FALSE(s.cellAt(130.001, 60).has_value());
  EXPECT_FALSE(s.cellAt(110, 49.999).has_value());
  EXPECT_FALSE(s.cellAt(110, 90.001).has_value());
  EXPECT_FALSE(s.cellAt(NAN, 60).has_value());
  EXPECT_EQ(s.cellAtUnbounded(99, 49), (Cell{-1, -1}));
  EXPECT_EQ(s.cellAtUnbounded(131, 91), (Cell{3, 4}));
}

TEST(GridSpec, CellOrderingIsRowMajor) {
  EXPECT_LT((Cell{0, 5}), (Cell{1, 0}));
  EXPECT_LT((Cell{1, 0}), (Cell{1, 1}));
  EXPECT_EQ((Cell{2, 3}), (Cell{2, 3}));
  EXPECT_NE((Cell{2, 3}), (Cell{3, 2}));
}

TEST(GridMaps, VisitationLayer) {
  GridMaps m(GridSpec::forZone(0, 30, 0, 40, 10));
  EXPECT_EQ(m.version(), 0u);
  EXPECT_FALSE(m.visited({1, 2}));
  EXPECT_EQ(m.visits({1, 2}), 0);
  EXPECT_TRUE(std::isnan(m.firstVisitS({1, 2})));
  EXPECT_TRUE(std::isnan(m.lastVisitS({1, 2})));
  m.visit({1, 2}, 10.0);
  EXPECT_EQ(m.version(), 1u);
  m.visit({1, 2}, 11.5);
  m.visit({1, 2}, 13.0);
  EXPECT_EQ(m.version(), 1u);  // only a first visit changes the visited set
  EXPECT_EQ(m.visits({1, 2}), 3);
  EXPECT_TRUE(m.visited({1, 2}));
  EXPECT_DOUBLE_EQ(m.firstVisitS({1, 2}), 10.0);
  EXPECT_DOUBLE_EQ(m.lastVisitS({1, 2}), 13.0);
  m.visit({0, 0}, 20.0);
  EXPECT_EQ(m.version(), 2u);
  EXPECT_EQ(m.visitedCount(), 2u);
  EXPECT_EQ(m.visitCounts()[6], 3);  // row 1 · 4 cols + col 2
  EXPECT_EQ(m.visitCounts()[0], 1);
  EXPECT_DOUBLE_EQ(m.firstVisitTimes()[6], 10.0);
  EXPECT_DOUBLE_EQ(m.lastVisitTimes()[6], 13.0);
  EXPECT_TRUE(std::isnan(m.firstVisitTimes()[1]));
  // Queries outside the grid give the never-touched values; mutators throw.
  EXPECT_EQ(m.visits({5, 5}), 0);
  EXPECT_FALSE(m.visited({-1, 0}));
  EXPECT_TRUE(std::isnan(m.firstVisitS({3, 0})));
  EXPECT_THROW(m.visit({3, 0}, 0), afm::Error);
  EXPECT_THROW(m.addFeature({0, 4}, 1, 0), afm::Error);
  EXPECT_THROW(m.addDepth({-1, 0}, 1), afm::Error);
  EXPECT_EQ(m.version(), 2u);
}

TEST(GridMaps, FeatureLayer) {
  GridMaps m(GridSpec::forZone(0, 30, 0, 40, 10));
  EXPECT_FALSE(m.isFeature({2, 3}));
  EXPECT_TRUE(std::isnan(m.featureMeanDepth({2, 3})));
  m.addFeature({2, 3}, 7.0, 100.0);
  EXPECT_EQ(m.version(), 1u);
  m.addFeature({2, 3}, 8.0, 101.0);
  m.addFeature({2, 3}, 9.5, 102.0);
  EXPECT_EQ(m.version(), 1u);
  EXPECT_EQ(m.featureCount({2, 3}), 3);
  EXPECT_TRUE(m.isFeature({2, 3}));
  EXPECT_DOUBLE_EQ(m.featureMeanDepth({2, 3}), 24.5 / 3);
  EXPECT_DOUBLE_EQ(m.firstFeatureS({2, 3}), 100.0);
  EXPECT_EQ(m.featureCellCount(), 1u);
  EXPECT_EQ(m.visitedCount(), 0u);  // a feature is not a visit
  m.addFeature({0, 1}, 6.0, 200.0);
  EXPECT_EQ(m.version(), 2u);
  EXPECT_EQ(m.featureCellCount(), 2u);
  EXPECT_EQ(m.featureCounts()[11], 3);
  EXPECT_EQ(m.featureCounts()[1], 1);
  EXPECT_DOUBLE_EQ(m.featureMeanDepths()[1], 6.0);
  EXPECT_DOUBLE_EQ(m.firstFeatureTimes()[11], 100.0);
  m.visit({2, 3}, 300);
  EXPECT_EQ(m.version(), 3u);
}

TEST(GridMaps, DepthLayerDoesNotBumpVersion) {
  GridMaps m(GridSpec::forZone(0, 20, 0, 20, 10));
  EXPECT_TRUE(std::isnan(m.meanDepth({1, 1})));
  m.addDepth({1, 1}, 4.0);
  m.addDepth({1, 1}, 5.0);
  m.addDepth({1, 1}, 9.0);
  EXPECT_EQ(m.depthCount({1, 1}), 3);
  EXPECT_DOUBLE_EQ(m.meanDepth({1, 1}), 6.0);
  EXPECT_EQ(m.depthCounts()[3], 3);
  EXPECT_DOUBLE_EQ(m.meanDepths()[3], 6.0);
  EXPECT_TRUE(std::isnan(m.meanDepths()[0]));
  EXPECT_EQ(m.version(), 0u);
}

TEST(GridMaps, NamedLayers) {
  GridMaps m(GridSpec::forZone(0, 20, 0, 30, 10));  // 2×3
  auto& temp = m.layer("temperature_c");
  EXPECT_EQ(temp.name(), "temperature_c");
  EXPECT_EQ(temp.values().size(), 6u);
  EXPECT_TRUE(std::isnan(temp.at({1, 2})));
  temp.set({1, 2}, 12.5);
  auto& again = m.layer("temperature_c", 0.0);  // fill ignored: it exists
  EXPECT_EQ(&again, &temp);
  EXPECT_DOUBLE_EQ(again.at({1, 2}), 12.5);
  auto& hits = m.layer("hits", 0.0);
  EXPECT_DOUBLE_EQ(hits.at({0, 0}), 0.0);
  ASSERT_NE(m.findLayer("hits"), nullptr);
  EXPECT_EQ(m.findLayer("nope"), nullptr);
  EXPECT_THROW(m.layer("visits"), afm::UsageError);
  EXPECT_THROW(m.layer(""), afm::UsageError);
  const auto names = m.layerNames();
  ASSERT_EQ(names.size(), 10u);
  EXPECT_EQ(names[0], "visits");
  EXPECT_EQ(names[7], "mean_depth_m");
  EXPECT_EQ(names[8], "hits");
  EXPECT_EQ(names[9], "temperature_c");
  m.visit({0, 1}, 5);
  m.visit({0, 1}, 6);
  const auto v = m.layerValues("visits");
  EXPECT_EQ(v, (std::vector<double>{0, 2, 0, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(m.layerValues("temperature_c")[5], 12.5);
  EXPECT_DOUBLE_EQ(m.layerValues("last_visit_s")[1], 6);
  EXPECT_THROW((void)m.layerValues("nope"), afm::UsageError);
}

TEST(GridMaps, RejectsEmptyGrid) {
  EXPECT_THROW(GridMaps(GridSpec{0, 0, 1, 0, 3}), afm::UsageError);
  EXPECT_THROW(GridMaps(GridSpec{0, 0, 0, 3, 3}), afm::UsageError);
}

TEST(GridMaps, RefusesAGridOfTooManyCellsBeforeAllocatingItsLayers) {
  // A spec made by hand, not by forZone: 2^30 rows and columns.
  EXPECT_EQ(messageOf([] {
              GridMaps m(GridSpec{0, 0, 1, 1 << 30, 1 << 30});
            }),
            "the map grid would have too many cells: 1073741824 rows by 1073741824 columns, 1152921504606846976 "
            "cells, more than the limit of 10000000");
  EXPECT_THROW(GridMaps(GridSpec{0, 0, 1, 1 << 20, 1 << 20}), afm::UsageError);
}
