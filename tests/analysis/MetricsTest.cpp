#include "afm/analysis/Metrics.hpp"

#include <nlohmann/json.hpp>
#include <vector>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"

namespace afm::analysis {
namespace {

using mapping::Cell;
using mapping::GridMaps;
using mapping::GridSpec;

// 4 rows × 5 columns of 10 m cells from (north 0, east 0).
const GridSpec kGrid{0, 0, 10, 4, 5};

std::vector<unsigned char> truthOf(std::initializer_list<Cell> cells) {
  std::vector<unsigned char> t(kGrid.cellCount(), 0);
  for (const Cell& c : cells) t[static_cast<std::size_t>(kGrid.index(c))] = 1;
  return t;
}

TEST(Metrics, CountsRecallPrecisionTimeOnTargetAndHits) {
  GridMaps maps(kGrid);
  maps.addFeature({0, 0}, 50, 30);  // true, found at 30 s
  maps.addFeature({1, 1}, 50, 10);  // true, found at 10 s
  maps.addFeature({3, 4}, 50, 20);  // false positive
  maps.addFeature({0, 1}, 50, 40);  // true, found at 40 s ...
  maps.addFeature({0, 1}, 51, 50);  // ... and again later (one hit only)
  maps.visit({2, 3}, 5);            // visited but no feature: not mapped
  MetricsInput in;
  in.maps = &maps;
  in.truth = truthOf({{0, 0}, {0, 1}, {1, 1}, {2, 3}});
  in.truePath = {
      {0, 5, 5},    // (0, 0): true
      {1, 15, 15},  // (1, 1): true
      {2, 35, 25},  // (3, 2): not
      {3, -5, 5},   // outside the grid: not
      {4, 25, 35},  // (2, 3): true
  };
  in.durationS = 1800;
  in.pathLengthM = 1500;
  const RunMetrics m = computeMetrics(in);
  EXPECT_EQ(m.trueCells, 4u);
  EXPECT_EQ(m.mappedCells, 4u);
  EXPECT_EQ(m.found, 3u);
  EXPECT_EQ(m.missed, 1u);
  EXPECT_EQ(m.falsePositives, 1u);
  EXPECT_DOUBLE_EQ(m.recall, 0.75);
  EXPECT_DOUBLE_EQ(m.precision, 0.75);
  EXPECT_DOUBLE_EQ(m.timeOnTargetShare, 0.6);
  EXPECT_DOUBLE_EQ(m.foundPerHour, 6.0);
  EXPECT_DOUBLE_EQ(m.foundPerKm, 2.0);
  const std::vector<std::array<double, 2>> hits = {{10, 1}, {30, 2}, {40, 3}};
  EXPECT_EQ(m.hits, hits);
  EXPECT_EQ(hitsCsv(m), "t,true_cells_found\n10,1\n30,2\n40,3\n");

  const nlohmann::json j = toJson(m);
  EXPECT_EQ(j.at("true_cells"), 4);
  EXPECT_EQ(j.at("mapped_cells"), 4);
  EXPECT_EQ(j.at("found"), 3);
  EXPECT_EQ(j.at("missed"), 1);
  EXPECT_EQ(j.at("false_positives"), 1);
  EXPECT_DOUBLE_EQ(j.at("recall").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j.at("precision").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j.at("time_on_target_share").get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j.at("found_per_hour").get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(j.at("found_per_km").get<double>(), 2.0);
  EXPECT_EQ(j.at("hits"), nlohmann::json::parse("[[10.0,1],[30.0,2],[40.0,3]]"));
}

TEST(Metrics, TiesAreOrderedRowMajorAndTheNorthEastEdgeCounts) {
  GridMaps maps(kGrid);
  maps.addFeature({3, 4}, 50, 7.5);
  maps.addFeature({0, 2}, 50, 7.5);
  MetricsInput in;
  in.maps = &maps;
  in.truth = truthOf({{0, 2}, {3, 4}});
  in.truePath = {{0, 40, 50}, {1, 0, 20}};  // the grid's north-east corner is cell (3, 4); (0, 2)
  const RunMetrics m = computeMetrics(in);
  const std::vector<std::array<double, 2>> hits = {{7.5, 1}, {7.5, 2}};
  EXPECT_EQ(m.hits, hits);
  EXPECT_DOUBLE_EQ(m.timeOnTargetShare, 1.0);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_EQ(hitsCsv(m), "t,true_cells_found\n7.5,1\n7.5,2\n");
}

TEST(Metrics, EmptyCasesGiveZeroRates) {
  GridMaps maps(kGrid);
  MetricsInput in;
  in.maps = &maps;
  in.truth = truthOf({});
  const RunMetrics none = computeMetrics(in);
  EXPECT_EQ(none.trueCells, 0u);
  EXPECT_EQ(none.mappedCells, 0u);
  EXPECT_DOUBLE_EQ(none.recall, 0.0);
  EXPECT_DOUBLE_EQ(none.precision, 0.0);
  EXPECT_DOUBLE_EQ(none.timeOnTargetShare, 0.0);
  EXPECT_DOUBLE_EQ(none.foundPerHour, 0.0);
  EXPECT_DOUBLE_EQ(none.foundPerKm, 0.0);
  EXPECT_TRUE(none.hits.empty());
  EXPECT_EQ(hitsCsv(none), "t,true_cells_found\n");

  // Only false positives: precision 0, recall 0 (no true cell), nothing found.
  maps.addFeature({2, 2}, 40, 1);
  const RunMetrics fp = computeMetrics(in);
  EXPECT_EQ(fp.falsePositives, 1u);
  EXPECT_DOUBLE_EQ(fp.precision, 0.0);

  // True cells, none found.
  in.truth = truthOf({{1, 1}});
  const RunMetrics missed = computeMetrics(in);
  EXPECT_EQ(missed.missed, 1u);
  EXPECT_DOUBLE_EQ(missed.recall, 0.0);
}

TEST(Metrics, RejectsCallerMistakes) {
  GridMaps maps(kGrid);
  MetricsInput in;
  in.truth = truthOf({});
  EXPECT_THROW((void)computeMetrics(in), Error);  // no maps
  in.maps = &maps;
  in.truth.resize(3);
  EXPECT_THROW((void)computeMetrics(in), Error);  // wrong size
}

}  // namespace
}  // namespace afm::analysis
