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

}  // namespace
}  // namespace afm::behavior
