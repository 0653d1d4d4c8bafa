// The sweep file: what it names, its runs in their documented order, and its errors, each
// one sentence naming the file, the line and the key.
#include "afm/sweep/SweepFile.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <limits>

#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/sweep/Sweep.hpp"

namespace afm::sweep {
namespace {

namespace fs = std::filesystem;

//! A scratch folder with a mission and a stand-in terrain file (the parser only checks
//! that the terrain exists; the runner reads it).
struct Folder {
  afm::test::ScratchDir dir;
  Folder() {
    fs::copy_file(afm::test::dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", dir.path() / "a.msn");
    afm::test::writeFile(dir.path() / "basin.afmtin", "stand-in");
  }
  SweepFile parse(const std::string& text) { return parseSweepFile(text, "s.sweep", dir.path()); }
  std::string error(const std::string& text) {
    return afm::test::messageOf([&] { parse(text); });
  }
};

TEST(SweepFile, ReadsCasesAxesRangesSeedsAndKeep) {
  Folder f;
  const auto s = f.parse(
      "# a study\n"
      "case: basin a.msn basin.afmtin   # the appendix A mission\n"
      "axis: trench_finder.waypoint_method  1 2\n"
      "range: real_current_east(m/s) 0 0.3 0.1\n"
      "\n"
      "seeds: 3\n"
      "keep: 0 5\n");
  ASSERT_EQ(s.cases.size(), 1U);
  EXPECT_EQ(s.cases[0].name, "basin");
  EXPECT_EQ(s.cases[0].missionPath, f.dir.path() / "a.msn");
  EXPECT_EQ(s.cases[0].terrainPath, f.dir.path() / "basin.afmtin");
  EXPECT_EQ(s.cases[0].mission.name, "a");
  ASSERT_EQ(s.axes.size(), 2U);
  EXPECT_EQ(s.axes[0].key, "trench_finder.waypoint_method");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"1", "2"}));
  // 0.1 · 3 is 0.30000000000000004 in binary: the range's values read as written.
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(s.seeds, 3U);
  EXPECT_EQ(s.keep, (std::set<std::size_t>{0, 5}));
  EXPECT_EQ(s.combinations(), 8U);
  EXPECT_EQ(s.runs(), 24U);
}

TEST(SweepFile, RangesCountDownAndStopAtTheLastValueWithin) {
  Folder f;
  const auto s = f.parse("case: b a.msn basin.afmtin\nrange: mission_timer.time(s) 900 100 -300\n");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"900", "600", "300"}));
}

TEST(SweepFile, ExpandsCasesThenAxesLastFastestThenSeeds) {
  Folder f;
  fs::copy_file(f.dir.path() / "a.msn", f.dir.path() / "b.msn");
  const auto s = f.parse(
      "case: one a.msn basin.afmtin\ncase: two b.msn basin.afmtin\n"
      "axis: trench_finder.cell_size 1 2\naxis: real_u 3 4 5\nseeds: 2\n");
  const auto runs = expandSweep(s);
  ASSERT_EQ(runs.size(), 2U * 2 * 3 * 2);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, i);
  EXPECT_EQ(runs[0].overrides, (std::vector<std::string>{"trench_finder.cell_size=1", "real_u=3"}));
  EXPECT_EQ(runs[0].seed, 1U);
  EXPECT_EQ(runs[1].seed, 2U);
  EXPECT_EQ(runs[1].combination, 0U);
  EXPECT_EQ(runs[2].values, (std::vector<std::string>{"1", "4"}));
  EXPECT_EQ(runs[2].combination, 1U);
  EXPECT_EQ(runs[6].values, (std::vector<std::string>{"2", "3"}));
  EXPECT_EQ(runs[11].values, (std::vector<std::string>{"2", "5"}));
  EXPECT_EQ(runs[11].caseIndex, 0U);
  EXPECT_EQ(runs[12].caseIndex, 1U);
  EXPECT_EQ(runs[12].combination, 6U);
  EXPECT_EQ(runs[12].values, (std::vector<std::string>{"1", "3"}));
}

TEST(SweepFile, NoAxisIsOneCombinationPerCase) {
  Folder f;
  const auto s = f.parse("case: b a.msn basin.afmtin\nseeds: 4\n");
  const auto runs = expandSweep(s);
  ASSERT_EQ(runs.size(), 4U);
  EXPECT_TRUE(runs[3].overrides.empty());
  EXPECT_EQ(runs[3].seed, 4U);
}

TEST(SweepFile, ACaseCarriesSettingsThatChangeTogetherBeforeTheAxes) {
  Folder f;
  fs::copy_file(f.dir.path() / "a.msn", f.dir.path() / "b.msn");
  const auto s = f.parse(
      "case: contour a.msn basin.afmtin\n"
      "case: region b.msn basin.afmtin  trench_finder.detect_type=depth trench_finder.follow_mode=region  # §4.3.2\n"
      "axis: real_current_east(m/s) 0 0.1\nseeds: 2\n");
  ASSERT_EQ(s.cases.size(), 2U);
  EXPECT_TRUE(s.cases[0].settings.empty());
  EXPECT_EQ(s.cases[1].settings,
            (std::vector<std::string>{"trench_finder.detect_type=depth", "trench_finder.follow_mode=region"}));
  // The case's mission is the file as written; the settings are applied with the axes' values.
  EXPECT_EQ(s.cases[1].mission.behavior("trench_finder")->choice("follow_mode"),
            s.cases[0].mission.behavior("trench_finder")->choice("follow_mode"));
  EXPECT_EQ(s.combinations(), 4U);
  const auto runs = expandSweep(s);
  ASSERT_EQ(runs.size(), 8U);
  EXPECT_EQ(runs[0].overrides, (std::vector<std::string>{"real_current_east(m/s)=0"}));
  EXPECT_EQ(runs[7].caseIndex, 1U);
  EXPECT_EQ(runs[7].values, (std::vector<std::string>{"0.1"}));
  EXPECT_EQ(runs[7].overrides,
            (std::vector<std::string>{"trench_finder.detect_type=depth", "trench_finder.follow_mode=region",
                                      "real_current_east(m/s)=0.1"}));
}

TEST(SweepFile, ACaseSettingChangesTheFingerprint) {
  Folder f;
  const auto plain = f.parse("case: b a.msn basin.afmtin\nseeds: 2\n");
  const auto cut = f.parse("case: b a.msn basin.afmtin trench_finder.east_lim=1200\nseeds: 2\n");
  const auto cutMore = f.parse("case: b a.msn basin.afmtin trench_finder.east_lim=1100\nseeds: 2\n");
  EXPECT_NE(sweepFingerprint(plain), sweepFingerprint(cut));
  EXPECT_NE(sweepFingerprint(cut), sweepFingerprint(cutMore));
  EXPECT_EQ(sweepFingerprint(cut),
            sweepFingerprint(f.parse("case:  b a.msn basin.afmtin   trench_finder.east_lim=1200 # cut\nseeds: 2\n")));
}

TEST(SweepFile, BadCaseSettingsAreRefusedInOneSentenceNamingTheLine) {
  Folder f;
  const std::string c = "case: b a.msn basin.afmtin ";
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"\n" + c + "region\n",
            "s.sweep:2: case 'b': 'region' is not a setting; after the terrain write KEY=VALUE, a mission key and its "
            "value, e.g. trench_finder.follow_mode=region"},
           {c + "=5\n", "s.sweep:1: case 'b': '=5' is not a setting"},
           {c + "trench_finder.cell_size=5 trench_finder.cell_size(m)=20\n",
            "s.sweep:1: case 'b' sets trench_finder.cell_size twice; give each key once"},
           {c + "trench_finder.cellsize=5\n", "s.sweep:1: case 'b': setting 'trench_finder.cellsize=5': 'cellsize'"},
           {c + "trench_finder.follow_mode=sideways\n",
            "s.sweep:1: case 'b': setting 'trench_finder.follow_mode=sideways'"},
           {c + "nowhere.x=1\n", "s.sweep:1: case 'b': setting 'nowhere.x=1': the mission has no behavior 'nowhere'"},
           // A rule between keys: the zone's east limit west of its west limit.
           {c + "trench_finder.east_lim=-100000\n",
            "s.sweep:1: case 'b': with setting 'trench_finder.east_lim=-100000': "},
           {"seeds: 2\n" + c + "trench_finder.cell_size=20\naxis: trench_finder.cell_size(m) 5 10\n",
            "s.sweep:2: case 'b' sets trench_finder.cell_size, which is the axis on line 3; give the key as a case's "
            "setting or as an axis, not both"},
       }) {
    const std::string m = f.error(text);
    EXPECT_EQ(m.rfind(expected, 0), 0U) << text << "\n→ " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_THROW(f.parse(text), ParseError) << text;
  }
}

TEST(SweepFile, TwoAxesOfOneKeyAreRefusedWhateverTheirUnits) {
  // Both would be overrides of one key, so every run would fly the last axis's value while
  // the tables showed the first's.
  Folder f;
  const std::string c = "case: b a.msn basin.afmtin\n";
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {c + "axis: real_current_east 0 1\naxis: real_current_east(cm/s) 2\n",
            "s.sweep:3: axis 'real_current_east(cm/s)' is a second axis of real_current_east (the first is on line "
            "2); give each key one axis"},
           {c + "range: mission_timer.time(s) 100 300 100\n\naxis: mission_timer.time(min) 5\n",
            "s.sweep:4: axis 'mission_timer.time(min)' is a second axis of mission_timer.time (the first is on line "
            "2); give each key one axis"},
           {c + "axis: trench_finder.cell_size 5\nrange: trench_finder.cell_size(m) 5 10 5\n",
            "s.sweep:3: range 'trench_finder.cell_size(m)' is a second axis of trench_finder.cell_size (the first is "
            "on line 2); give each key one axis"},
       }) {
    EXPECT_EQ(f.error(text), expected) << text;
    EXPECT_THROW(f.parse(text), ParseError) << text;
  }
  // A case's setting and an axis of one key, in different units.
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin real_current_east(cm/s)=5\naxis: real_current_east 0 0.1\n"),
            "s.sweep:1: case 'b' sets real_current_east, which is the axis on line 2; give the key as a case's setting "
            "or as an axis, not both");
  // Keys that differ are axes of their own.
  EXPECT_EQ(f.parse(c + "axis: real_current_east 0 1\naxis: real_current_north(cm/s) 2\n").axes.size(), 2U);
}

TEST(SweepFile, AnAxisKeyIsCheckedOnEveryCaseAsACaseSettingIs) {
  Folder f;
  fs::copy_file(afm::test::dataDir().parent_path() / "examples" / "lawnmower_baseline.msn", f.dir.path() / "l.msn");
  const std::string c = "case: b a.msn basin.afmtin\n";
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {c + "axis: real_bogus 0 1\n",
            "s.sweep:2: axis 'real_bogus' on case 'b': 'real_bogus' is not a sensor key; for a behavior argument "
            "write BEHAVIOR.ARG"},
           {c + "axis: real_curent_east 0 1\n",
            "s.sweep:2: axis 'real_curent_east' on case 'b': 'real_curent_east' is not a sensor key; did you mean "
            "'real_current_east'?"},
           {c + "axis: lawnmower.lane_spacing 5 10\n",
            "s.sweep:2: axis 'lawnmower.lane_spacing' on case 'b': the mission has no behavior 'lawnmower'; it has "
            "mission_timer, trench_finder, setpoint"},
           {c + "range: trench_finder.cellsize 5 10 5\n",
            "s.sweep:2: range 'trench_finder.cellsize' on case 'b': 'cellsize' is not an argument of trench_finder; "
            "did you mean 'cell_size'?"},
           {c + "axis: real_current_east(m) 0 1\n",
            "s.sweep:2: axis 'real_current_east(m)' on case 'b': real_current_east is a speed in m/s, but '(m)' "
            "is a length; write real_current_east(m/s)"},
           // Each case: the lawnmower mission has no trench_finder, and the axis comes first.
           {"axis: trench_finder.cell_size 5 10\n" + c + "case: mow l.msn basin.afmtin\n",
            "s.sweep:1: axis 'trench_finder.cell_size' on case 'mow': the mission has no behavior 'trench_finder'; "
            "it has mission_timer, lawnmower, setpoint"},
       }) {
    const std::string m = f.error(text);
    EXPECT_EQ(m, expected) << text;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_THROW(f.parse(text), ParseError) << text;
  }
  // The same key as a case's setting is refused the same way.
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin lawnmower.lane_spacing=5\n"),
            "s.sweep:1: case 'b': setting 'lawnmower.lane_spacing=5': the mission has no behavior 'lawnmower'; it "
            "has mission_timer, trench_finder, setpoint");
  // An axis's values are not the file's to check: a value the mission cannot take is a failed run.
  EXPECT_EQ(f.parse(c + "axis: mission_timer.time(s) 300 -5\n").runs(), 2U);
  // A key every case has.
  EXPECT_EQ(f.parse(c + "case: mow l.msn basin.afmtin\naxis: mission_timer.time(min) 5 10\n").runs(), 4U);
}

TEST(SweepFile, TheExampleSweepsReadAndHoldTheRunsTheirHeadersCount) {
  // examples/*.sweep over a stand-in for the TIN the walkthrough imports at the top of the tree.
  afm::test::ScratchDir dir;
  const fs::path examples = afm::test::dataDir().parent_path() / "examples";
  fs::create_directories(dir.path() / "examples");
  afm::test::writeFile(dir.path() / "basin.afmtin", "stand-in");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(examples)) {
    if (e.path().extension() == ".msn") fs::copy_file(e.path(), dir.path() / "examples" / e.path().filename());
  }
  for (const auto& e : fs::directory_iterator(examples)) {
    if (e.path().extension() != ".sweep") continue;
    ++files;
    const std::string text = readTextFile(e.path());
    const auto s = parseSweepFile(text, e.path().filename().string(), dir.path() / "examples");
    // The header's "… = N runs".
    const auto runs = text.find(" runs.");
    ASSERT_NE(runs, std::string::npos) << e.path();
    const auto eq = text.rfind("= ", runs);
    ASSERT_NE(eq, std::string::npos) << e.path();
    EXPECT_EQ(text.substr(eq + 2, runs - eq - 2), std::to_string(s.runs())) << e.path();
  }
  EXPECT_GE(files, 6U);
}

TEST(SweepFile, TheFingerprintFollowsTheRunsNotTheLayout) {
  Folder f;
  const auto a = f.parse("case: b a.msn basin.afmtin\naxis: real_u 1 2\nseeds: 2\n");
  const auto b = f.parse("# same\ncase:  b  a.msn  basin.afmtin\n\naxis: real_u 1 2\nseeds: 2\nkeep: 1\n");
  const auto c = f.parse("case: b a.msn basin.afmtin\naxis: real_u 1 2\nseeds: 3\n");
  EXPECT_EQ(sweepFingerprint(a), sweepFingerprint(b));
  EXPECT_NE(sweepFingerprint(a), sweepFingerprint(c));
}

TEST(SweepFile, AnUnknownKeyNamesTheLineAndTheKeys) {
  Folder f;
  const std::string m = f.error("case: b a.msn basin.afmtin\naxes: real_u 1 2\n");
  EXPECT_EQ(m, "s.sweep:2: 'axes' is not a sweep key; the keys are case, axis, range, seeds and keep");
  EXPECT_THROW(f.parse("axes: real_u 1\n"), ParseError);
}

TEST(SweepFile, AnEmptyAxisNamesItsKey) {
  Folder f;
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin\naxis: real_u\n"),
            "s.sweep:2: axis 'real_u' has no values; give one or more after the key, e.g. axis: real_u 5 10 20");
  EXPECT_THROW(f.parse("case: b a.msn basin.afmtin\naxis: real_u   # none\n"), ParseError);
}

TEST(SweepFile, ARangeWithAZeroStep) {
  Folder f;
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin\n\nrange: real_u 1 2 0\n"),
            "s.sweep:3: range 'real_u' has a step of 0; give a step other than 0 (negative to count down)");
  EXPECT_THROW(f.parse("case: b a.msn basin.afmtin\nrange: real_u 1 2 0.0\n"), ParseError);
}

TEST(SweepFile, ATerrainThatDoesNotExist) {
  Folder f;
  const std::string m = f.error("case: b a.msn nowhere.afmtin\n");
  EXPECT_EQ(m, "s.sweep:1: case 'b': the terrain '" + (f.dir.path() / "nowhere.afmtin").string() +
                   "' does not exist; give a TIN (.afmtin) written by afm import, relative to the sweep file's folder");
  EXPECT_THROW(f.parse("case: b a.msn nowhere.afmtin\n"), IoError);
  std::filesystem::create_directories(f.dir.path() / "tins");
  EXPECT_EQ(f.error("case: b a.msn tins\n"),
            "s.sweep:1: case 'b': the terrain '" + (f.dir.path() / "tins").string() +
                "' is a directory; give a TIN (.afmtin) written by afm import, relative to the sweep file's folder");
}

TEST(SweepFile, OtherFaultsAreRefusedInOneSentence) {
  Folder f;
  const std::string c = "case: b a.msn basin.afmtin\n";
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"", "s.sweep names no case; add a line 'case: NAME MISSION.msn TERRAIN.afmtin'"},
           {"case: b a.msn\n", "s.sweep:1: case needs a name, a mission and a terrain"},
           {"case: b none.msn basin.afmtin\n", "s.sweep:1: case 'b': the mission '"},
           {c + c, "s.sweep:2: case 'b' is named on line 1 already"},
           {c + "seeds: 0\n", "s.sweep:2: seeds needs one whole number from 1"},
           {c + "seeds: 2.5\n", "s.sweep:2: seeds needs one whole number from 1"},
           {c + "range: real_u 0 1\n", "s.sweep:2: range 'real_u' needs FROM TO STEP after the key"},
           {c + "range: real_u 0 x 1\n", "s.sweep:2: range 'real_u': TO 'x' is not a finite number"},
           {c + "range: real_u 0 1 -1\n", "s.sweep:2: range 'real_u' never reaches 1 from 0 in steps of -1"},
           {c + "axis: real_u 1\naxis: real_u 2\n",
            "s.sweep:3: axis 'real_u' is a second axis of real_u (the first is on line 2); give each key one axis"},
           {c + "keep: 1\n", "s.sweep:2: keep: run 1 does not exist; the sweep's runs are 0 to 0"},
           {c + "keep: x\n", "s.sweep:2: keep: 'x' is not a run number"},
           {c + "just words\n", "s.sweep:2: 'just words' is not a statement"},
       }) {
    const std::string m = f.error(text);
    EXPECT_EQ(m.rfind(expected, 0), 0U) << text << "\n→ " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(SweepFile, AMillionRunsAreTheMostASweepTakes) {
  Folder f;
  EXPECT_EQ(f.parse("case: b a.msn basin.afmtin\naxis: real_u 1 2 3 4\nseeds: 250000\n").runs(), 1'000'000U);
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin\naxis: real_u 1 2 3 4 5\nseeds: 250000\n"),
            "s.sweep asks for 1250000 runs, more than 1000000; give fewer values or seeds");
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin\nseeds: 1000001\n"),
            "s.sweep:2: seeds needs one whole number from 1 to 1000000 (the runs of each combination are seeds 1 "
            "… N), e.g. seeds: 20");
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin\nrange: real_u 0 2000000 1\n"),
            "s.sweep:2: range 'real_u' has more than 1000000 values; give a larger step");
  // Ranges are refused before their values are made once the axes so far pass the cap: a
  // file of many ranges of 10^6 values each must not fill memory with their strings first.
  EXPECT_EQ(f.error("case: b a.msn basin.afmtin\nrange: real_u 0 999 1\nrange: real_z 0 9999 1\n"),
            "s.sweep:3: range 'real_z' makes the axes so far 10000000 combinations, more than 1000000 runs; give a "
            "larger step or fewer axes");
  std::string many = "case: b a.msn basin.afmtin\n";
  for (const char* key : {"real_u", "real_z", "real_x", "real_y", "real_psi"}) {
    many += std::string("range: ") + key + " 0 999999 1\n";
  }
  EXPECT_EQ(f.error(many).rfind("s.sweep:3: range 'real_z' makes the axes so far ", 0), 0U) << f.error(many);
}

TEST(SweepTables, ANonFiniteMetricIsAnEmptyFieldNeverNanOrInf) {
  Folder f;
  const auto file = f.parse("case: b a.msn basin.afmtin\nseeds: 2\n");
  const auto runs = expandSweep(file);
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  std::vector<RunRow> rows(2);
  rows[0].index = 0;
  rows[0].columns = {{"a", nan}, {"b", 1.5}, {"c", inf}};
  rows[1].index = 1;
  rows[1].columns = {{"a", 2.0}, {"b", -inf}, {"c", 3.0}};
  for (const std::string& table : {runsCsv(file, runs, rows), summaryCsv(file, runs, rows)}) {
    std::string low;
    for (char c : table) low += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_EQ(low.find("nan"), std::string::npos) << table;
    EXPECT_EQ(low.find("inf"), std::string::npos) << table;
  }
  EXPECT_NE(runsCsv(file, runs, rows).find(",1.5,"), std::string::npos) << runsCsv(file, runs, rows);
}

}  // namespace
}  // namespace afm::sweep
