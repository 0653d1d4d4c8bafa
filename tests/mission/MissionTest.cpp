#include "afm/mission/Mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"

namespace afm::mission {
namespace {

using test::messageOf;

const std::string kMinimal =
    "P_state: one\n"
    "sensor: real_u(m/s) 1.4\n"
    "behavior: mission_timer 1\n"
    "b_arg: time(s) 600\n"
    "behavior: setpoint 2\n"
    "b_arg: heading(deg) 90\n"
    "b_arg: depth(m) 2\n";

std::string errorOf(const std::string& text) {
  try {
    parseMission(text, "m.msn");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Mission, ParsesTheAppendixAScriptAsPrinted) {
  const auto path = std::filesystem::path(AFM_TEST_DATA_DIR).parent_path() / "examples" / "thesis_appendix_a.msn";
  const Mission m = loadMission(path);
  EXPECT_EQ(m.pState, "one");
  EXPECT_EQ(m.name, "thesis_appendix_a");
  EXPECT_DOUBLE_EQ(m.sensor("real_x"), 600.0);
  EXPECT_DOUBLE_EQ(m.sensor("real_y"), 1000.0);
  EXPECT_DOUBLE_EQ(m.sensor("real_lbl_timing_noise"), 3.0);  // ms, its own unit
  EXPECT_DOUBLE_EQ(m.sensor("u_lbl_beacon_number"), 4.0);
  EXPECT_DOUBLE_EQ(m.sensor("u_lbl_3north"), 200.0);
  ASSERT_EQ(m.behaviors.size(), 3U);
  EXPECT_EQ(m.behaviors[1].type, "trench_finder");
  EXPECT_EQ(m.behaviors[1].choice("search_mode"), "spiral");   // code 333
  EXPECT_EQ(m.behaviors[1].choice("detect_type"), "contour");  // code 2
  EXPECT_DOUBLE_EQ(m.behaviors[1].number("cell_size"), 10.0);  // table A.1 default
  EXPECT_DOUBLE_EQ(m.behaviors[1].number("adjacency_radius"), 2.0);
  EXPECT_DOUBLE_EQ(m.behaviors[2].number("speed"), 1.0);
  const auto unmodelled = m.unmodelledKeys();
  EXPECT_NE(std::find(unmodelled.begin(), unmodelled.end(), "c_modem_active"), unmodelled.end());
  EXPECT_NE(std::find(unmodelled.begin(), unmodelled.end(), "real_veh_w"), unmodelled.end());
  EXPECT_EQ(std::find(unmodelled.begin(), unmodelled.end(), "real_u"), unmodelled.end());
}

TEST(Mission, ConvertsUnitsToEachKeysOwn) {
  const Mission m = parseMission(
      "sensor: real_current_east(cm/s) 15\n"
      "sensor: compass_bias_noise(rad) 0.01\n"
      "sensor: real_lbl_timing_noise(s) 0.003\n"
      "behavior: mission_timer 1\nb_arg: time(min) 10\n"
      "behavior: setpoint 2\nb_arg: speed(kn) 2\n",
      "m.msn");
  EXPECT_NEAR(m.sensor("real_current_east"), 0.15, 1e-12);
  EXPECT_NEAR(m.sensor("compass_bias_noise"), 0.01 * 180 / 3.14159265358979323846, 1e-9);
  EXPECT_NEAR(m.sensor("real_lbl_timing_noise"), 3.0, 1e-12);
  EXPECT_NEAR(m.behaviors[0].number("time"), 600.0, 1e-12);
  EXPECT_NEAR(m.behaviors[1].number("speed"), 2 * 1852.0 / 3600.0, 1e-12);
}

TEST(Mission, DefaultsComeFromTheSchema) {
  const Mission m = parseMission(kMinimal, "m.msn");
  EXPECT_DOUBLE_EQ(m.sensor("sonar_cone"), 20.0);
  EXPECT_DOUBLE_EQ(m.sensor("sonar_max_range"), 40.0);
  EXPECT_DOUBLE_EQ(m.sensor("sonar_rate"), 5.0);
  EXPECT_TRUE(std::isnan(m.sensor("real_x")));
  EXPECT_EQ(m.sensorChoice("nav_mode"), "auto");
}

TEST(Mission, MisspeltKeyNamesTheClosestKnownKey) {
  EXPECT_EQ(errorOf("sensor: real_current_eats(m/s) 0.1\n"),
            "m.msn:1: sensor 'real_current_eats' is not a key afm knows; did you mean 'real_current_east'?");
  EXPECT_EQ(errorOf("behavior: mission_timer 1\nb_arg: time(s) 10\nbehavior: spiral 2\nb_arg: intervl(m) 3\n"),
            "m.msn:4: b_arg 'intervl' is not an argument of spiral; did you mean 'interval'?");
  EXPECT_EQ(errorOf("behavior: mision_timer 1\n"),
            "m.msn:1: behavior 'mision_timer' is not one afm knows; did you mean 'mission_timer'?");
}

TEST(Mission, MissingValueIsAnError) {
  EXPECT_EQ(errorOf("sensor: real_u(m/s)\n"), "m.msn:1: real_u(m/s) has no value; write 'real_u(m/s) VALUE'");
}

TEST(Mission, NegativeSpeedIsOutOfRange) {
  EXPECT_EQ(errorOf("behavior: mission_timer 1\nb_arg: time(s) 10\nbehavior: setpoint 2\nb_arg: speed(m/s) -1\n"),
            "m.msn:4: speed(m/s) is -1, but should be between 0 and 5 m/s");
}

TEST(Mission, AConeOf200DegreesIsOutOfRange) {
  EXPECT_EQ(errorOf("sensor: sonar_cone(deg) 200\n"),
            "m.msn:1: sonar_cone(deg) is 200, but should be greater than 0 and at most 90 deg");
}

TEST(Mission, BehaviorWithoutPriorityIsAnError) {
  EXPECT_EQ(errorOf("behavior: setpoint\n"),
            "m.msn:1: behavior setpoint has no priority; write 'behavior: setpoint PRIORITY' (a whole number, lower is "
            "stronger)");
}

TEST(Mission, PriorityOutsideTheRangeOfAnIntIsAnErrorNotAWrappedNumber) {
  // Found by fuzzing: a priority too large for an int was converted with undefined behaviour
  // (as a double) or wrapped to another priority (as an integer).
  const std::string range = "', but a priority is a whole number from -2147483648 to 2147483647 (lower is stronger)";
  EXPECT_EQ(errorOf("behavior: waypoint 15555555555555555555555555\n"),
            "m.msn:1: behavior waypoint has the priority '15555555555555555555555555" + range);
  EXPECT_EQ(errorOf("behavior: waypoint 4294967297\n"),
            "m.msn:1: behavior waypoint has the priority '4294967297" + range);
  EXPECT_EQ(errorOf("behavior: waypoint -1e300\n"), "m.msn:1: behavior waypoint has the priority '-1e300" + range);
  EXPECT_EQ(errorOf("behavior: waypoint nan\n"),
            "m.msn:1: behavior waypoint has the priority 'nan', but a priority is a whole number (lower is stronger)");
  // The ends of the range are priorities like any other.
  const Mission m = parseMission(
      "behavior: mission_timer 2147483647\nb_arg: time(s) 10\nbehavior: setpoint -2147483648\nb_arg: depth(m) 1\n",
      "m.msn");
  EXPECT_EQ(m.behaviors[0].priority, 2147483647);
  EXPECT_EQ(m.behaviors[1].priority, -2147483648);
}

TEST(Mission, UnitOfAnotherDimensionIsRejected) {
  EXPECT_EQ(errorOf("sensor: real_u(m) 1.4\n"),
            "m.msn:1: real_u is a speed in m/s, but '(m)' is a length; write real_u(m/s)");
  EXPECT_EQ(errorOf("sensor: real_u(furlong) 1.4\n"),
            "m.msn:1: real_u(furlong) has the unit 'furlong', which afm does not know; write it in m/s");
}

TEST(Mission, DecimalCommaIsNotANumber) {
  EXPECT_EQ(errorOf("sensor: real_u(m/s) 1,4\n"), "m.msn:1: real_u(m/s) has 2 values; it takes one");
}

TEST(Mission, DuplicatePrioritiesAndKeysAreErrors) {
  EXPECT_EQ(errorOf("behavior: mission_timer 1\nb_arg: time(s) 10\nbehavior: setpoint 1\nb_arg: depth(m) 2\n"),
            "m.msn:3: behavior setpoint has priority 1, the same as mission_timer at line 1; give each behavior its "
            "own priority");
  EXPECT_EQ(errorOf("sensor: real_u(m/s) 1\nsensor: real_u(m/s) 1.2\n"),
            "m.msn:2: sensor real_u is given twice (first at line 1)");
}

TEST(Mission, MissingTimerAndRequiredArgsAreErrors) {
  EXPECT_EQ(errorOf("behavior: setpoint 2\nb_arg: depth(m) 2\n"),
            "m.msn has no mission_timer; add 'behavior: mission_timer 1' and 'b_arg: time(s) SECONDS'");
  EXPECT_EQ(errorOf("behavior: mission_timer 1\n"), "m.msn:1: behavior mission_timer needs 'b_arg: time(s) VALUE'");
  EXPECT_EQ(errorOf("behavior: mission_timer 1\nb_arg: time(s) 9\nbehavior: lawnmower 2\nb_arg: north_lim(m) 10\n"),
            "m.msn:3: behavior lawnmower needs 'b_arg: south_lim(m) VALUE'");
}

TEST(Mission, BeaconsMustAllBeGiven) {
  EXPECT_EQ(errorOf("sensor: u_lbl_beacon_number(#) 3\nsensor: u_lbl_1north(m) 0\n" + kMinimal.substr(13)),
            "m.msn:1: u_lbl_beacon_number is 3, but beacon 1 has no u_lbl_1east(m)");
}

TEST(Mission, ChoicesByNameOrCode) {
  const Mission m = parseMission(
      "behavior: mission_timer 1\nb_arg: time(s) 9\n"
      "behavior: trench_finder 2\nb_arg: north_lim(m) 10\nb_arg: south_lim(m) 0\nb_arg: east_lim(m) 10\n"
      "b_arg: west_lim(m) 0\nb_arg: detect_thresh(m) 7\nb_arg: search_mode lawnmower\nb_arg: waypoint_method(int) 2\n",
      "m.msn");
  EXPECT_EQ(m.behaviors[1].choice("search_mode"), "lawnmower");
  EXPECT_EQ(m.behaviors[1].choice("waypoint_method"), "cost");
  EXPECT_EQ(errorOf("sensor: nav_mode gps\n"),
            "m.msn:1: nav_mode is 'gps', but should be one of auto (0), lbl (1), dead_reckoning (2)");
}

TEST(Mission, WaypointListsAccumulate) {
  const Mission m = parseMission(
      "behavior: mission_timer 1\nb_arg: time(s) 9\nbehavior: waypoint 2\nb_arg: point(m) 1 2 3 4\nb_arg: point(m) 5 "
      "6\n",
      "m.msn");
  ASSERT_EQ(m.behaviors[1].points("point").size(), 3U);
  EXPECT_DOUBLE_EQ(m.behaviors[1].points("point")[2][1], 6.0);
  EXPECT_EQ(errorOf("behavior: mission_timer 1\nb_arg: time(s) 9\nbehavior: waypoint 2\nb_arg: point(m) 1 2 3\n"),
            "m.msn:4: point(m) has 3 numbers; give NORTH EAST pairs");
}

TEST(Mission, OverridesReplaceValuesAndCheckThem) {
  Mission m = parseMission(kMinimal, "m.msn");
  applyOverride(m, "real_current_east=0.15");
  applyOverride(m, "setpoint.depth(cm)=250");
  EXPECT_DOUBLE_EQ(m.sensor("real_current_east"), 0.15);
  EXPECT_DOUBLE_EQ(m.behaviors[1].number("depth"), 2.5);
  try {
    applyOverride(m, "real_curent_east=0.1");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "override 'real_curent_east=0.1': 'real_curent_east' is not a sensor key; did you mean "
                 "'real_current_east'?");
  }
  EXPECT_THROW(applyOverride(m, "setpoint.speed=-2"), UsageError);
  EXPECT_THROW(applyOverride(m, "lawnmower.lane_spacing=5"), UsageError);
  EXPECT_THROW(applyOverride(m, "real_u"), UsageError);
}

TEST(Mission, AnOverrideKeyIsCheckedWithoutAValueAsAnOverrideChecksIt) {
  const Mission m = parseMission(kMinimal, "m.msn");
  for (const char* key : {"real_current_east", "real_current_east(cm/s)", "setpoint.depth(cm)", "mission_timer.time"}) {
    EXPECT_NO_THROW(checkOverrideKey(m, key)) << key;
  }
  auto messageOf = [&](const std::string& key) {
    try {
      checkOverrideKey(m, key);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // applyOverride's messages, without the override that prefixes them there.
  EXPECT_EQ(messageOf("real_curent_east"), "'real_curent_east' is not a sensor key; did you mean 'real_current_east'?");
  EXPECT_EQ(messageOf("zzzzzzzzzzzz"),
            "'zzzzzzzzzzzz' is not a sensor key; for a behavior argument write BEHAVIOR.ARG");
  EXPECT_EQ(messageOf("lawnmower.lane_spacing"),
            "the mission has no behavior 'lawnmower'; it has mission_timer, setpoint");
  EXPECT_EQ(messageOf("setpoint.dept"), "'dept' is not an argument of setpoint; did you mean 'depth'?");
  EXPECT_EQ(messageOf("real_current_east(furlong)"),
            "real_current_east(furlong) has the unit 'furlong', which afm does not know; write it in m/s");
  EXPECT_EQ(messageOf("setpoint.depth(s)"), "depth is a length in m, but '(s)' is a time; write depth(m)");
  // As the override of that key and any value says it.
  Mission changed = m;
  try {
    applyOverride(changed, "setpoint.dept=2");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), ("override 'setpoint.dept=2': " + messageOf("setpoint.dept")).c_str());
  }
}

TEST(Mission, AnErrorCausedByAnOverrideNamesTheOverrideNotTheLine) {
  Mission m = parseMission(kMinimal +
                               "behavior: lawnmower 3\nb_arg: north_lim(m) 500\nb_arg: south_lim(m) 0\n"
                               "b_arg: east_lim(m) 500\nb_arg: west_lim(m) 0\n",
                           "m.msn");
  try {
    applyOverrides(m, {"lawnmower.north_lim=-100"});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(
        e.what(),
        "with override 'lawnmower.north_lim=-100': m.msn:8: behavior lawnmower has north_lim -100 m not north of "
        "south_lim 0 m");
  }
  applyOverride(m, "real_x=40");
  EXPECT_EQ(renderOptions(m.where("real_x")), "override 'real_x=40'");  // marked, for a program to spell
  EXPECT_EQ(m.where("real_y"), "m.msn");                                // a default: no line to name
}

// A trench_finder zone (north 1600, south 200) moved 5.4 km south by two overrides: the
// first alone would leave north_lim south of south_lim.
const std::string kZoned =
    "behavior: mission_timer 1\nb_arg: time(s) 9\n"
    "behavior: trench_finder 2\nb_arg: north_lim(m) 1600\nb_arg: south_lim(m) 200\nb_arg: east_lim(m) 2000\n"
    "b_arg: west_lim(m) 200\nb_arg: detect_thresh(m) 7\n";

TEST(Mission, OverridesAreAppliedTogetherAndCheckedOnce) {
  for (const auto& order :
       {std::vector<std::string>{"trench_finder.north_lim=-3800", "trench_finder.south_lim=-5800"},
        std::vector<std::string>{"trench_finder.south_lim=-5800", "trench_finder.north_lim=-3800"}}) {
    Mission m = parseMission(kZoned, "m.msn");
    applyOverrides(m, order);
    EXPECT_DOUBLE_EQ(m.behaviors[1].number("north_lim"), -3800.0);
    EXPECT_DOUBLE_EQ(m.behaviors[1].number("south_lim"), -5800.0);
  }
  // A later override of the same key wins, and only the final values are checked.
  Mission m = parseMission(kZoned, "m.msn");
  applyOverrides(m, {"trench_finder.north_lim=-3800", "trench_finder.north_lim=1700"});
  EXPECT_DOUBLE_EQ(m.behaviors[1].number("north_lim"), 1700.0);
  // Beacons given with the count that needs them.
  applyOverrides(m, {"nav_mode=lbl", "u_lbl_beacon_number=3", "u_lbl_1north=0", "u_lbl_1east=0", "u_lbl_1depth=5",
                     "u_lbl_2north=0", "u_lbl_2east=100", "u_lbl_2depth=5", "u_lbl_3north=100", "u_lbl_3east=0",
                     "u_lbl_3depth=5"});
  EXPECT_EQ(m.sensorChoice("nav_mode"), "lbl");
}

TEST(Mission, OverridesThatLeaveTheMissionInvalidAreRefusedTogether) {
  Mission m = parseMission(kZoned, "m.msn");
  const Mission before = m;
  EXPECT_EQ(messageOf([&] {
              applyOverrides(m, {"trench_finder.north_lim=-3800", "trench_finder.east_lim=900"});
            }),
            "with override 'trench_finder.north_lim=-3800' override 'trench_finder.east_lim=900': m.msn:3: behavior "
            "trench_finder has north_lim -3800 m not north of south_lim 200 m");
  EXPECT_THROW(applyOverrides(m, {"trench_finder.north_lim=-3800"}), UsageError);
  EXPECT_EQ(m.toScript(), before.toScript()) << "a refused set of overrides changes nothing";
  // A bad value is named by its own override, before any other is looked at.
  EXPECT_EQ(messageOf([&] {
              applyOverrides(m, {"trench_finder.north_lim=-3800", "real_u=9"});
            }),
            "override 'real_u=9': real_u(m/s) is 9, but should be between 0 and 3 m/s");
  EXPECT_EQ(messageOf([&] { applyOverrides(m, {"nav_mode=lbl"}); }),
            "override 'nav_mode=lbl': nav_mode lbl needs at least 3 beacons, but u_lbl_beacon_number is 0");
  // One override at a time checks its value only; checkMission then finds the inverted zone.
  applyOverride(m, "trench_finder.north_lim=-3800");
  EXPECT_THROW(checkMission(m), ParseError);
  applyOverride(m, "trench_finder.south_lim=-5800");
  EXPECT_NO_THROW(checkMission(m));
}

TEST(Mission, AskingForAnUndeclaredKeyIsAnInternalError) {
  const Mission m =
      loadMission(std::filesystem::path(AFM_TEST_DATA_DIR).parent_path() / "examples" / "thesis_appendix_a.msn");
  const Behavior& tf = m.behaviors[1];
  EXPECT_EQ(messageOf([&] { (void)tf.number("search_intervl"); }),
            "afm asked behavior trench_finder for the argument 'search_intervl' (via number()), which trench_finder "
            "does not declare (did you mean 'search_interval'?); this is a bug in afm");
  try {
    (void)tf.number("search_intervl");
    FAIL() << "no error";
  } catch (const UsageError&) {
    FAIL() << "a bug in afm is not a usage error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::Internal);
  }
  EXPECT_THROW((void)tf.choice("search_mod"), Error);
  EXPECT_THROW((void)tf.points("point"), Error);  // an argument of waypoint, not of trench_finder
  EXPECT_EQ(messageOf([&] { (void)tf.choice("cell_size"); }),
            "afm asked behavior trench_finder for 'cell_size' via choice(), but it is a number; this is a bug in afm");
  EXPECT_EQ(messageOf([&] { (void)m.sensor("real_uu"); }),
            "afm asked the mission for the sensor key 'real_uu' (via sensor()), which is not a sensor key (did you "
            "mean 'real_u'?); this is a bug in afm");
  EXPECT_THROW((void)m.has("real_uu"), Error);
  EXPECT_THROW((void)m.where("real_uu"), Error);
  EXPECT_THROW((void)m.sensorChoice("real_u"), Error);  // a number, not a choice
  // has(): an argument of another behavior type is simply not given; a name no type declares is a bug.
  EXPECT_FALSE(m.behaviors[0].has("north_lim"));
  EXPECT_TRUE(tf.has("north_lim"));
  EXPECT_FALSE(tf.has("survey_interval"));
  EXPECT_THROW((void)tf.has("nort_lim"), Error);
  // Declared keys without a default still read as NaN ("not set"), and defaults as defaults.
  EXPECT_TRUE(std::isnan(tf.number("detect_thresh2")));
  EXPECT_DOUBLE_EQ(tf.number("cell_size"), 10.0);
  EXPECT_TRUE(std::isnan(m.sensor("u_lbl_5north")));
}

TEST(Mission, AnOverrideTheMissionChecksRejectLeavesTheMissionAsItWas) {
  // Found by fuzzing: an override the checks of the whole mission refused (nav_mode lbl with
  // one beacon) stayed in the mission, which then wrote a script that does not parse.
  Mission m = parseMission(kMinimal, "m.msn");
  const std::string before = m.toScript();
  try {
    applyOverrides(m, {"nav_mode=lbl"});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "override 'nav_mode=lbl': nav_mode lbl needs at least 3 beacons, but u_lbl_beacon_number is 0");
  }
  EXPECT_EQ(m.toScript(), before);
  EXPECT_NO_THROW(parseMission(m.toScript(), "again.msn"));

  // A behavior's own checks name the override too, and leave the behavior unchanged.
  Mission zone = parseMission(kMinimal +
                                  "behavior: boundary 3\nb_arg: north_lim(m) 100\nb_arg: south_lim(m) 0\n"
                                  "b_arg: east_lim(m) 100\nb_arg: west_lim(m) 0\n",
                              "m.msn");
  const std::string zoneBefore = zone.toScript();
  try {
    applyOverrides(zone, {"boundary.north_lim=-5"});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "with override 'boundary.north_lim=-5': m.msn:8: behavior boundary has north_lim -5 m not north "
                 "of south_lim 0 m");
  }
  EXPECT_EQ(zone.toScript(), zoneBefore);
}

TEST(Mission, ScriptRoundTripsThroughToScript) {
  Mission m = parseMission(kMinimal + "sensor: real_current_east(cm/s) 15\n", "m.msn");
  const Mission again = parseMission(m.toScript(), "again.msn");
  EXPECT_EQ(again.toScript().substr(again.toScript().find('\n')), m.toScript().substr(m.toScript().find('\n')));
  EXPECT_DOUBLE_EQ(again.sensor("real_current_east"), 0.15);
}

TEST(Mission, CommentsAndBlankLinesAreIgnoredButCountForLines) {
  EXPECT_EQ(errorOf("# a comment\n\nsensor: real_u(m/s) 9 # too fast\n"),
            "m.msn:3: real_u(m/s) is 9, but should be between 0 and 3 m/s");
}

TEST(Mission, MissingFileIsAnIoError) {
  EXPECT_THROW(loadMission("/nonexistent/m.msn"), IoError);
}

}  // namespace
}  // namespace afm::mission

namespace afm::mission {
namespace {

// docs/mission-format.md carries the key tables generated from the schema; this keeps
// the reference true. When it fails, the expected text is written next to the test
// binary as mission-keys.md: paste it over the tables in the doc.
TEST(MissionSchema, DocsListEveryKeyAsTheSchemaDefinesIt) {
  const auto doc = std::filesystem::path(AFM_TEST_DATA_DIR).parent_path() / "docs" / "mission-format.md";
  const std::string text = readFile(doc);
  const std::string tables = schemaMarkdown();
  if (text.find(tables) == std::string::npos) {
    writeFileAtomically("mission-keys.md", tables);
    FAIL() << doc << " does not hold the key tables of the schema; the current tables are in "
           << std::filesystem::absolute("mission-keys.md");
  }
}

}  // namespace
}  // namespace afm::mission
