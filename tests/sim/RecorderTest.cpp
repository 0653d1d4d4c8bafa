// The recorders of a run: the run directory streamed to disk as the run goes, and the
// metrics alone, over the bundled synthetic basin; both judge the map the same way.
#include "afm/sweep/Recorders.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/sweep/SimulateRun.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::sweep {
namespace {

const terrain::TinTerrain& basin() {
  static const terrain::TinTerrain t = [] {
    terrain::ImportOptions o;
    o.inputs = {(afm::test::dataDir() / "synthetic" / "charles_basin.xyz").string()};
    return terrain::TinTerrain(terrain::importTin(o).tin);
  }();
  return t;
}

//! An example mission, cut to `seconds`.
mission::Mission example(const std::string& name, double seconds) {
  auto m = mission::loadMission(afm::test::dataDir().parent_path() / "examples" / (name + ".msn"));
  mission::applyOverride(m, "mission_timer.time=" + std::to_string(seconds));
  return m;
}

std::size_t lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(DirectoryRecorder, StreamsTheRunAndJudgesTheLawnmowersPassiveMap) {
  afm::test::ScratchDir dir;
  const auto m = example("lawnmower_baseline", 3000);
  RunInputs in;
  in.seed = 1;
  const auto summary = simulateToDirectory(dir / "run", m, basin(), in);
  const sim::RunResult mem = sim::simulate(m, basin(), 1);
  // Every record on disk, one line each after the header.
  EXPECT_EQ(lines(dir / "run" / "track.csv"), mem.track.size() + 1);
  EXPECT_EQ(lines(dir / "run" / "pings.csv"), mem.pings.size() + 1);
  EXPECT_EQ(lines(dir / "run" / "fixes.csv"), mem.fixes.size() + 1);
  EXPECT_EQ(lines(dir / "run" / "events.jsonl"), mem.events.size());
  // The lawnmower keeps no maps; its pings are mapped passively and judged.
  EXPECT_FALSE(mem.maps.has_value());
  ASSERT_TRUE(summary.contains("mapping"));
  EXPECT_EQ(summary["mapping"]["behavior"], "lawnmower");
  EXPECT_EQ(summary["metrics"]["feature"]["level_m"], 7.0);
  EXPECT_GT(summary["metrics"]["feature"]["true_cells"].get<int>(), 0);
  // The reader sees what the writer wrote.
  const io::RunDirectory run = io::openRunDirectory(dir / "run");
  ASSERT_TRUE(run.featureLevelM().has_value());
  EXPECT_EQ(*run.featureLevelM(), 7.0);
  const auto cells = run.cells();
  EXPECT_EQ(cells.size() + 1, lines(dir / "run" / "cells.csv"));
  std::size_t visited = 0;
  for (const auto& c : cells) visited += c.visits > 0 ? 1 : 0;
  EXPECT_EQ(visited, summary["mapping"]["cells_visited"].get<std::size_t>());
  // The metrics of a recorder that keeps nothing else are the same, judgement included.
  EXPECT_EQ(simulateMetrics(m, basin(), 1), summary["metrics"]);
  const auto some = simulateMetrics(m, basin(), 1, {"feature", "duration_s"});
  EXPECT_EQ(some.size(), 2U);
  EXPECT_EQ(some["feature"], summary["metrics"]["feature"]);
}

TEST(DirectoryRecorder, TakesTrenchFindersOwnMapsThroughItsMapKeeper) {
  afm::test::ScratchDir dir;
  const auto m = example("thesis_appendix_a", 2000);
  RunInputs in;
  in.seed = 1;
  const auto summary = simulateToDirectory(dir / "run", m, basin(), in);
  const sim::RunResult mem = sim::simulate(m, basin(), 1);
  ASSERT_TRUE(mem.maps.has_value());
  EXPECT_EQ(mem.mapBehavior, "trench_finder");
  EXPECT_EQ(summary["mapping"]["behavior"], "trench_finder");
  EXPECT_EQ(summary["mapping"]["feature_cells"].get<std::size_t>(), mem.maps->featureCellCount());
  EXPECT_EQ(lines(dir / "run" / "hits.csv"), mem.hits.size() + 1);
}

TEST(DirectoryRecorder, SameMissionAndSeedGiveAByteIdenticalRunDirectory) {
  afm::test::ScratchDir dir;
  const auto m = example("lawnmower_baseline", 600);
  RunInputs in;
  in.seed = 7;
  for (const char* name : {"a", "b"}) simulateToDirectory(dir / name, m, basin(), in);
  for (const char* f : {"mission.msn", "summary.json", "track.csv", "pings.csv", "fixes.csv", "events.jsonl",
                        "hits.csv", "cells.csv"}) {
    EXPECT_EQ(readFile(dir / "a" / f), readFile(dir / "b" / f)) << f;
  }
  in.seed = 8;
  simulateToDirectory(dir / "c", m, basin(), in);
  EXPECT_NE(readFile(dir / "a" / "track.csv"), readFile(dir / "c" / "track.csv"));
}

TEST(DirectoryRecorder, RefusesToReplaceADirectoryThatIsNotARun) {
  afm::test::ScratchDir dir;
  std::filesystem::create_directories(dir / "precious");
  writeFileAtomically(dir / "precious" / "notes.txt", "keep me");
  const auto m = example("lawnmower_baseline", 60);
  EXPECT_THROW(simulateToDirectory(dir / "precious", m, basin(), {}), UsageError);
  EXPECT_EQ(readFile(dir / "precious" / "notes.txt"), "keep me");
}

}  // namespace
}  // namespace afm::sweep
