// The behaviors made by name from a mission script.
#include "afm/behavior/Registry.hpp"

#include <gtest/gtest.h>

#include "TestSupport.hpp"

namespace afm::behavior {
namespace {

TEST(Registry, HoldsEveryBehaviorTypeAfmFlies) {
  std::vector<std::string> names;
  for (const auto& [name, factory] : behaviorRegistry()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"boundary", "expanding_box", "lawnmower", "mission_timer", "reactive",
                                             "setpoint", "spiral", "trench_finder", "wagon_wheel", "waypoint"}));
}

TEST(Registry, MakesTheMissionsBehaviorsInScriptOrderAndOnlyTrenchFinderKeepsMaps) {
  const auto m = mission::loadMission(test::dataDir().parent_path() / "examples" / "thesis_appendix_a.msn");
  const auto bs = makeBehaviors(m, {.start = {600, 1000}, .lookaheadM = 10, .seed = 1});
  ASSERT_EQ(bs.size(), 3U);
  EXPECT_EQ(bs[0]->name(), "mission_timer");
  EXPECT_EQ(bs[1]->name(), "trench_finder");
  EXPECT_EQ(bs[1]->priority(), 2);
  EXPECT_EQ(bs[2]->name(), "setpoint");
  EXPECT_EQ(bs[0]->mapKeeper(), nullptr);
  ASSERT_NE(bs[1]->mapKeeper(), nullptr);
  EXPECT_EQ(bs[1]->mapKeeper()->detectParams().threshM, 7.0);
  EXPECT_EQ(bs[1]->mapKeeper()->maps().spec().cellM, 10.0);
  EXPECT_EQ(bs[2]->mapKeeper(), nullptr);
}

TEST(Registry, ATrenchFinderWhoseMapHasTooManyCellsIsRefusedAtItsLineBeforeItsMapsAreMade) {
  auto m = mission::loadMission(test::dataDir().parent_path() / "examples" / "thesis_appendix_a.msn");
  mission::applyOverrides(
      m, {"trench_finder.north_lim=9000000", "trench_finder.south_lim=-9000000", "trench_finder.east_lim=9000000",
          "trench_finder.west_lim=-9000000", "trench_finder.cell_size=0.2"});
  try {
    (void)makeBehaviors(m, {.start = {600, 1000}, .lookaheadM = 10, .seed = 1});
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()),
              m.source +
                  ":56: behavior trench_finder: the map grid would have too many cells: the zone (north -9e+06 to "
                  "9e+06 m, east -9e+06 to 9e+06 m) at a cell size of 0.2 m would be 90000000 rows by 90000000 "
                  "columns, 8100000000000000 cells, more than the limit of 10000000; give a smaller zone (north_lim, "
                  "south_lim, east_lim and west_lim), or a cell_size of at least 5700 m");
  }
}

}  // namespace
}  // namespace afm::behavior
