// Judging a run's map against the truth, as afm simulate does for summary.json and hits.csv.
#include "afm/analysis/RunJudge.hpp"

#include <gtest/gtest.h>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::analysis {
namespace {

//! A plane sloping down to the north: depth = north / 10 m over north, east in [0, 100] m,
//! so the 5 m isobath is the line north = 50 m.
const terrain::TinTerrain& slope() {
  static const terrain::TinTerrain t = [] {
    std::vector<terrain::Vertex> pts;
    for (int i = 0; i <= 10; ++i) {
      for (int j = 0; j <= 10; ++j) pts.push_back({i * 10.0 + 0.5, j * 10.0, (i * 10.0 + 0.5) / 10.0});
    }
    return terrain::TinTerrain(terrain::triangulate(pts, terrain::DuplicateRule::First));
  }();
  return t;
}

TEST(RunJudge, JudgesTheMapAgainstTheCellsTheTrueIsobathCrosses) {
  // 10 m cells over north 0-100, east 0-100: the isobath at north 50.5 m crosses row 5 only.
  mapping::GridMaps maps(mapping::GridSpec::forZone(0, 100, 0, 100, 10));
  maps.addFeature({5, 2}, 5.0, 30);  // on the isobath
  maps.addFeature({5, 3}, 5.0, 10);  // on the isobath, found first
  maps.addFeature({8, 3}, 5.0, 20);  // a false positive
  mapping::DetectParams dp;
  dp.threshM = 5.0;
  const std::vector<TrackSample> path = {{0, 55, 25}, {1, 85, 35}};  // one sample of two in a true cell
  const FeatureJudgement j = judgeFeature(maps, dp, slope(), path, 3600, 2000);
  EXPECT_EQ(j.feature["true_cells"], 10);
  EXPECT_EQ(j.feature["found"], 2);
  EXPECT_EQ(j.feature["false_positives"], 1);
  EXPECT_EQ(j.feature["level_m"], 5.0);
  EXPECT_EQ(j.feature["mode"], "contour");
  EXPECT_DOUBLE_EQ(j.feature["time_on_target_share"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.feature["found_per_km"].get<double>(), 1.0);
  EXPECT_FALSE(j.feature.contains("hits"));
  ASSERT_EQ(j.truthHits.size(), 2U);
  EXPECT_EQ(j.truthHits[0], (std::array<double, 2>{10, 1}));
  EXPECT_EQ(j.truthHits[1], (std::array<double, 2>{30, 2}));
}

TEST(RunJudge, TheTrackCountedPerCellGivesTheSameFiguresAsTheWholeTrack) {
  mapping::GridMaps maps(mapping::GridSpec::forZone(0, 100, 0, 100, 10));
  maps.addFeature({5, 2}, 5.0, 30);
  maps.addFeature({7, 7}, 5.0, 40);
  mapping::DetectParams dp;
  dp.threshM = 5.0;
  std::vector<TrackSample> path;
  PathCells cells(maps.spec());
  for (int k = 0; k < 300; ++k) {  // a diagonal that leaves the grid at the far corner
    const double n = 0.4 * k, e = 0.37 * k;
    path.push_back({static_cast<double>(k), n, e});
    cells.add(n, e);
  }
  const auto whole = judgeFeature(maps, dp, slope(), path, 300, 150);
  const auto counted = judgeFeature(maps, dp, slope(), cells, 300, 150);
  EXPECT_GT(whole.feature["time_on_target_share"].get<double>(), 0.0);
  EXPECT_EQ(counted.feature, whole.feature);
  EXPECT_EQ(counted.truthHits, whole.truthHits);
  EXPECT_THROW(judgeFeature(maps, dp, slope(), PathCells(mapping::GridSpec::forZone(0, 50, 0, 50, 10)), 300, 150),
               Error);
}

TEST(RunJudge, HitRecordsCarryTheTrueCellsFoundByThen) {
  const auto rows = hitRecords({{1, 1}, {3, 2}, {5, 3}, {9, 4}}, {{1, 1}, {5, 2}, {8, 3}});
  ASSERT_EQ(rows.size(), 4U);
  const std::vector<long long> found = {rows[0].trueCellsFound, rows[1].trueCellsFound, rows[2].trueCellsFound,
                                        rows[3].trueCellsFound};
  EXPECT_EQ(found, (std::vector<long long>{1, 1, 2, 3}));
  EXPECT_EQ(rows[3].featureCells, 4);
  EXPECT_DOUBLE_EQ(rows[2].t, 5);
}

TEST(RunJudge, ALawnmowerWithADetectThresholdIsMappedPassively) {
  const auto m = mission::loadMission(test::dataDir().parent_path() / "examples" / "lawnmower_baseline.msn");
  const auto spec = passiveMapSpec(m);
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(spec->behavior, "lawnmower");
  EXPECT_DOUBLE_EQ(spec->zone.south, 200);
  EXPECT_DOUBLE_EQ(spec->zone.north, 1600);
  EXPECT_DOUBLE_EQ(spec->zone.east, 2000);
  EXPECT_DOUBLE_EQ(spec->detect.threshM, 7);
  const auto tf = mission::loadMission(test::dataDir().parent_path() / "examples" / "thesis_appendix_a.msn");
  EXPECT_FALSE(passiveMapSpec(tf).has_value());
}

TEST(RunJudge, ALawnmowerWhoseMapHasTooManyCellsIsRefusedAtItsLine) {
  // Its map is made as the pings come: the grid is checked before the run, as trench_finder's is.
  auto m = mission::loadMission(test::dataDir().parent_path() / "examples" / "lawnmower_baseline.msn");
  mission::applyOverrides(m, {"lawnmower.north_lim=100000", "lawnmower.south_lim=-100000", "lawnmower.east_lim=100000",
                              "lawnmower.west_lim=-100000", "lawnmower.cell_size=0.2"});
  try {
    (void)passiveMapSpec(m);
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()),
              m.source +
                  ":54: behavior lawnmower: the map grid would have too many cells: the zone (north -1e+05 to 1e+05 m, "
                  "east -1e+05 to 1e+05 m) at a cell size of 0.2 m would be 1000000 rows by 1000000 columns, "
                  "1000000000000 cells, more than the limit of 10000000; give a smaller zone (north_lim, south_lim, "
                  "east_lim and west_lim), or a cell_size of at least 64 m");
  }
}

}  // namespace
}  // namespace afm::analysis
