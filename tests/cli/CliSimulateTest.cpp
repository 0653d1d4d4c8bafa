// afm simulate as a user runs it: the run directory, its byte-identical repeat, --set,
// and one-line errors with no run directory for bad mission scripts.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {

const std::string kMission =
    "P_state: one\n"
    "sensor: real_x(m) 600\nsensor: real_y(m) 1000\nsensor: real_u(m/s) 1.4\n"
    "behavior: mission_timer 1\nb_arg: time(s) 300\n"
    "behavior: lawnmower 2\nb_arg: north_lim(m) 800\nb_arg: south_lim(m) 500\nb_arg: east_lim(m) 1300\n"
    "b_arg: west_lim(m) 900\nb_arg: lane_spacing(m) 10\n"
    "behavior: setpoint 3\nb_arg: depth(m) 1.5\nb_arg: speed(m/s) 1.2\n";

class CliSimulate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-simulate");
    const auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    writeText(dir_ / "m.msn", kMission);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  //! Runs a mission text; returns the result and checks no run directory was left on failure.
  RunResult simulateText(const std::string& tag, const std::string& text, const std::string& extra = "") {
    writeText(dir_ / (tag + ".msn"), text);
    auto r = runAfm(dir_, tag, "simulate " + tag + ".msn --terrain basin.afmtin -o run_" + tag + " " + extra, dir_);
    if (r.code != 0) {
      EXPECT_FALSE(std::filesystem::exists(dir_ / ("run_" + tag))) << tag;
      for (const auto& f : filesIn(dir_)) EXPECT_EQ(f.find(".afmtmp-"), std::string::npos) << f;
    }
    return r;
  }
  static std::filesystem::path dir_;
};
std::filesystem::path CliSimulate::dir_;

TEST_F(CliSimulate, WritesTheRunDirectoryAndItsSummary) {
  const auto r = runAfm(dir_, "ok", "simulate m.msn --terrain basin.afmtin -o run_ok --seed 3", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const char* f : {"mission.msn", "summary.json", "track.csv", "pings.csv", "fixes.csv", "events.jsonl"}) {
    EXPECT_TRUE(std::filesystem::exists(dir_ / "run_ok" / f)) << f;
  }
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["afm_version"], "0.1.0");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["frame"]["crs"]["code"], "EPSG:32619");
  EXPECT_DOUBLE_EQ(j["metrics"]["duration_s"].get<double>(), 300.0);
  EXPECT_GT(j["metrics"]["path_length_m"].get<double>(), 250.0);
  EXPECT_EQ(j["metrics"]["pings"]["total"], 1501);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "run_ok" / "summary.json")), j.contains("output") ? [&] {
    auto k = j;
    k.erase("output");
    return k;
  }()
                                                                                                  : j);
}

TEST_F(CliSimulate, SameSeedGivesAByteIdenticalRunDirectory) {
  const std::string noisy = kMission + "sensor: compass_noise(deg) 1\nsensor: u_bottom_noise(m) 0.05\n";
  ASSERT_EQ(simulateText("a", noisy, "--seed 9").code, 0);
  ASSERT_EQ(runAfm(dir_, "b", "simulate a.msn --terrain basin.afmtin -o run_b --seed 9", dir_).code, 0);
  for (const char* f : {"track.csv", "pings.csv", "fixes.csv", "events.jsonl", "mission.msn"}) {
    EXPECT_EQ(slurp(dir_ / "run_a" / f), slurp(dir_ / "run_b" / f)) << f;
  }
}

TEST_F(CliSimulate, SetOverridesAKeyAndIsRecorded) {
  const auto r = runAfm(dir_, "set",
                        "simulate m.msn --terrain basin.afmtin -o run_set --set 'real_current_east(cm/s)=15' --set "
                        "lawnmower.lane_spacing=20",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["overrides"].size(), 2U);
  const std::string script = slurp(dir_ / "run_set" / "mission.msn");
  EXPECT_NE(script.find("sensor: real_current_east(m/s) 0.15\n"), std::string::npos) << script;
  EXPECT_NE(script.find("b_arg: lane_spacing(m) 20\n"), std::string::npos) << script;
}

TEST_F(CliSimulate, SetOverridesAreCheckedTogether) {
  // The zone (north 800, south 500) moved 400 m south: north_lim=400 alone would put it south of south_lim.
  const auto r = runAfm(dir_, "setzone",
                        "simulate m.msn --terrain basin.afmtin -o run_setzone --set lawnmower.north_lim=400 --set "
                        "lawnmower.south_lim=100",
                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string script = slurp(dir_ / "run_setzone" / "mission.msn");
  EXPECT_NE(script.find("b_arg: north_lim(m) 400\nb_arg: south_lim(m) 100\n"), std::string::npos) << script;
  const auto bad =
      runAfm(dir_, "setinverted",
             "simulate m.msn --terrain basin.afmtin -o run_setinverted --set lawnmower.north_lim=400", dir_);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.errLines(), std::vector<std::string>{"afm simulate: error: with --set 'lawnmower.north_lim=400': "
                                                     "m.msn:7: behavior lawnmower has north_lim 400 m not north of "
                                                     "south_lim 500 m"});
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run_setinverted"));
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kMission;
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST_F(CliSimulate, BadMissionScriptsGiveOneLineAndNoRunDirectory) {
  struct Case {
    const char* tag;
    std::string text;
    int code;
    std::string line;
  };
  const std::vector<Case> cases = {
      {"misspelt", "sensor: real_curent_east(m/s) 0.1\n" + kMission, 4,
       "afm simulate: error: misspelt.msn:1: sensor 'real_curent_east' is not a key afm knows; did you mean "
       "'real_current_east'?"},
      {"novalue", "sensor: real_z(m)\n" + kMission, 4,
       "afm simulate: error: novalue.msn:1: real_z(m) has no value; write 'real_z(m) VALUE'"},
      {"negspeed", replaced("sensor: real_u(m/s) 1.4", "sensor: real_u(m/s) -1"), 4,
       "afm simulate: error: negspeed.msn:4: real_u(m/s) is -1, but should be between 0 and 3 m/s"},
      {"negsetspeed", replaced("b_arg: speed(m/s) 1.2", "b_arg: speed(m/s) -1.2"), 4,
       "afm simulate: error: negsetspeed.msn:15: speed(m/s) is -1.2, but should be between 0 and 5 m/s"},
      {"cone", "sensor: sonar_cone(deg) 200\n" + kMission, 4,
       "afm simulate: error: cone.msn:1: sonar_cone(deg) is 200, but should be greater than 0 and at most 90 deg"},
      {"noprio", kMission + "behavior: waypoint\n", 4,
       "afm simulate: error: noprio.msn:16: behavior waypoint has no priority; write 'behavior: waypoint PRIORITY' (a "
       "whole number, lower is stronger)"},
      {"offtin", "sensor: real_x(m) 9000\n" + kMission.substr(kMission.find("sensor: real_y")), 7, ""},
  };
  for (const auto& c : cases) {
    const auto r = simulateText(c.tag, c.text);
    EXPECT_EQ(r.code, c.code) << c.tag << ": " << r.err;
    ASSERT_EQ(r.errLines().size(), 1U) << c.tag << ": " << r.err;
    if (!c.line.empty()) {
      EXPECT_EQ(r.errLines()[0], c.line) << c.tag;
    } else {
      EXPECT_EQ(r.errLines()[0].rfind("afm simulate: error: offtin.msn:1: the start position (north 9000.0 m", 0), 0U)
          << r.err;
    }
    EXPECT_TRUE(r.out.empty()) << c.tag;
  }
}

TEST_F(CliSimulate, RefusesToOverwriteSomethingThatIsNotARun) {
  std::filesystem::create_directories(dir_ / "precious");
  writeText(dir_ / "precious" / "keep.txt", "mine");
  const auto r = runAfm(dir_, "precious", "simulate m.msn --terrain basin.afmtin -o precious", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.errLines().at(0),
            "afm simulate: error: 'precious' exists and is not an afm run directory; give a new path, or remove it "
            "first");
  EXPECT_EQ(slurp(dir_ / "precious" / "keep.txt"), "mine");
}

TEST_F(CliSimulate, ALawnmowerWithADetectThresholdMapsTheFeatureAsTrenchFinderWould) {
  std::string text = kMission;
  const auto at = text.find("b_arg: lane_spacing(m) 10\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "b_arg: detect_thresh(m) 5\nb_arg: cell_size(m) 20\n");
  const auto r = simulateText("lmmap", text);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mapping"]["behavior"], "lawnmower");
  EXPECT_EQ(j["mapping"]["cell_size_m"], 20.0);
  EXPECT_EQ(j["mapping"]["rows"], 15);  // north 500-800 m in 20 m cells
  EXPECT_EQ(j["mapping"]["cols"], 20);  // east 900-1300 m
  EXPECT_GT(j["mapping"]["cells_visited"].get<int>(), 0);
  EXPECT_EQ(j["metrics"]["feature"]["level_m"], 5.0);
  EXPECT_GT(j["metrics"]["feature"]["true_cells"].get<int>(), 0);
  for (const char* f : {"hits.csv", "cells.csv", "maps/visitation.tif", "maps/feature.tif", "maps/depth.tif"}) {
    EXPECT_TRUE(std::filesystem::exists(dir_ / "run_lmmap" / f)) << f;
  }
}

TEST_F(CliSimulate, TheAppendixAScriptRunsAsPrinted) {
  const auto path = dataDir().parent_path() / "examples" / "thesis_appendix_a.msn";
  const auto r =
      runAfm(dir_, "tf", "simulate " + shellQuote(path.string()) + " --terrain basin.afmtin -o run_tf", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mapping"]["behavior"], "trench_finder");
  EXPECT_EQ(j["mapping"]["rows"], 140);  // north 200-1600 m in 10 m cells
  EXPECT_EQ(j["mapping"]["cols"], 180);  // east 200-2000 m
  EXPECT_GT(j["mapping"]["feature_cells"].get<int>(), 100);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "run_tf" / "hits.csv"));
  const std::string events = slurp(dir_ / "run_tf" / "events.jsonl");
  // The first search is the zone sweep (search_sweep 1, afm's default); the thesis' spiral
  // about search_center (700, 800) is search_sweep 0.
  EXPECT_NE(events.find("delay -> transit: mission parameters read; zone sweep, lanes "), std::string::npos);
  EXPECT_NE(events.find("\"kind\":\"state\""), std::string::npos);

  // The acceptance figure of the appendix A experiment: at least 95 % of the true 7 m
  // contour cells of the zone found within 6 h of mission time (hits.csv: t,
  // feature_cells, true_cells_found), and most mapped cells true ones.
  const auto& feature = j["metrics"]["feature"];
  const int trueCells = feature["true_cells"].get<int>();
  EXPECT_GT(trueCells, 400);
  std::istringstream hits(slurp(dir_ / "run_tf" / "hits.csv"));
  std::string line;
  std::getline(hits, line);
  ASSERT_EQ(line, "t,feature_cells,true_cells_found");
  int foundBy6h = 0;
  while (std::getline(hits, line)) {
    const auto c1 = line.find(','), c2 = line.rfind(',');
    if (std::stod(line.substr(0, c1)) <= 6 * 3600.0) foundBy6h = std::stoi(line.substr(c2 + 1));
  }
  EXPECT_GE(foundBy6h, trueCells * 95 / 100) << foundBy6h << " of " << trueCells;
  EXPECT_GT(feature["precision"].get<double>(), 0.8);

  // afm metrics judges the run directory after the fact to the same figures.
  const auto m = runAfm(dir_, "tf_metrics", "metrics run_tf --truth basin.afmtin", dir_);
  ASSERT_EQ(m.code, 0) << m.err;
  const auto mj = nlohmann::json::parse(m.out)["metrics"];
  EXPECT_EQ(mj["source"], "run maps");
  for (const char* k : {"true_cells", "mapped_cells", "found", "false_positives"}) EXPECT_EQ(mj[k], feature[k]) << k;
  EXPECT_DOUBLE_EQ(mj["recall"].get<double>(), feature["recall"].get<double>());
  ASSERT_FALSE(mj["reached"]["0.95"].is_null());
  EXPECT_LE(mj["reached"]["0.95"]["t_s"].get<double>(), 6 * 3600.0);

  // Sensed and interpolated feature cells are counted apart, and together make the recall.
  const auto& bySource = mj["cells_by_source"];
  EXPECT_EQ(bySource["sensed_cells"].get<int>() + bySource["interpolated_cells"].get<int>(),
            mj["mapped_cells"].get<int>());
  EXPECT_EQ(bySource["found_sensed"].get<int>() + bySource["found_interpolated"].get<int>(), mj["found"].get<int>());
  EXPECT_NEAR(bySource["recall_sensed"].get<double>() + bySource["recall_interpolated"].get<double>(),
              mj["recall"].get<double>(), 2e-6);
  EXPECT_GT(bySource["recall_sensed"].get<double>(), 0.3);
  EXPECT_LE(bySource["sensed_outside_visited"].get<int>(), 2);

  // The mapped isobath judged inside the run's zone: as afm contour and contour-compare --zone judge it.
  const auto& zc = mj["contour"];
  ASSERT_TRUE(zc.is_object()) << mj.dump();
  EXPECT_EQ(zc["method"], "edgels");
  EXPECT_DOUBLE_EQ(zc["tolerance_m"].get<double>(), 5.35);
  EXPECT_EQ(zc["zone"]["source"], "mission.msn trench_finder limits");
  ASSERT_EQ(runAfm(dir_, "tf_contour", "contour run_tf -o tf7.gpkg", dir_).code, 0);
  const auto cc = runAfm(dir_, "tf_cmp", "contour-compare tf7.gpkg --truth basin.afmtin --zone run_tf", dir_);
  ASSERT_EQ(cc.code, 0) << cc.err;
  const auto ccj = nlohmann::json::parse(cc.out);
  EXPECT_NEAR(zc["completeness"].get<double>(), ccj["completeness"].get<double>(), 1e-4);
  EXPECT_NEAR(zc["truth_length_in_zone_m"].get<double>(), ccj["zone"]["truth_length_in_zone_m"].get<double>(), 0.01);
  EXPECT_NEAR(zc["p95_m"].get<double>(),
              std::max(ccj["truth_to_recon"]["p95_m"].get<double>(), ccj["recon_to_truth"]["p95_m"].get<double>()),
              0.01);
  // The curve ends at the whole run's completeness, its path grows, and 0.9 is reached on the way.
  const auto& curve = zc["curve"];
  ASSERT_EQ(curve.size(), 20U);
  EXPECT_DOUBLE_EQ(curve.back()[2].get<double>(), zc["completeness"].get<double>());
  for (std::size_t i = 1; i < curve.size(); ++i) EXPECT_GE(curve[i][0].get<double>(), curve[i - 1][0].get<double>());
  if (zc["completeness"].get<double>() >= 0.9) {
    ASSERT_TRUE(zc["reached"].is_object());
    EXPECT_LE(zc["reached"]["path_m"].get<double>(), mj["path_length_m"].get<double>());
  }
}

TEST_F(CliSimulate, MetricsMapARunWithoutMapsFromItsPingsAndCompareWithABaseline) {
  ASSERT_EQ(runAfm(dir_, "plain", "simulate m.msn --terrain basin.afmtin -o run_plain", dir_).code, 0);
  const auto none = runAfm(dir_, "nolevel", "metrics run_plain --truth basin.afmtin", dir_);
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.errLines().at(0),
            "afm metrics: error: the run run_plain has no feature map of its own; give the feature's depth with "
            "--level (for example --level 7)");
  const auto r = runAfm(dir_, "level", "metrics run_plain --truth basin.afmtin --level 5 --cell-size-m 20", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["metrics"];
  EXPECT_EQ(j["source"], "pings");
  EXPECT_EQ(j["cell_size_m"], 20.0);
  EXPECT_GT(j["true_cells"].get<int>(), 0);
  EXPECT_FALSE(j.contains("hits"));
  // The same run as its own baseline: every ratio is 1.
  const auto b =
      runAfm(dir_, "self",
             "metrics run_plain --truth basin.afmtin --level 5 --cell-size-m 20 --baseline run_plain --hits", dir_);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto bj = nlohmann::json::parse(b.out);
  EXPECT_TRUE(bj["metrics"].contains("hits"));
  ASSERT_GT(bj["metrics"]["found"].get<int>(), 0);  // its first 300 s cross the 5 m contour
  EXPECT_EQ(bj["versus_baseline"]["recall_ratio"], 1.0);
  // A baseline's soundings are contoured through their TIN, the run's through its crossings.
  EXPECT_EQ(bj["metrics"]["contour"]["method"], "edgels");
  EXPECT_EQ(bj["baseline"]["contour"]["method"], "tin");
  EXPECT_EQ(bj["versus_baseline"]["path_ratio"], 1.0);
  EXPECT_TRUE(bj["versus_baseline"]["baseline_reached"].get<bool>());
  // A run whose mission has no zone (no lawnmower or trench_finder) has nothing to map its
  // pings over: its mission.msn does not hold what the metrics need, a parse error.
  const std::string lawnmower = kMission.substr(
      kMission.find("behavior: lawnmower"), kMission.find("behavior: setpoint") - kMission.find("behavior: lawnmower"));
  std::string noZone = kMission;
  noZone.erase(noZone.find(lawnmower), lawnmower.size());
  writeText(dir_ / "nozone.msn", noZone);
  ASSERT_EQ(runAfm(dir_, "nozone", "simulate nozone.msn --terrain basin.afmtin -o run_nozone", dir_).code, 0);
  const auto nz = runAfm(dir_, "nozone_metrics", "metrics run_nozone --truth basin.afmtin --level 5", dir_);
  EXPECT_EQ(nz.code, 4);
  EXPECT_EQ(nz.errLines().at(0),
            "afm metrics: error: run_nozone/mission.msn has no lawnmower or trench_finder, so no zone to map the pings "
            "over");
  const auto missing = runAfm(dir_, "missing", "metrics no_such_run --truth basin.afmtin --level 5", dir_);
  EXPECT_EQ(missing.code, 3);
  EXPECT_EQ(missing.errLines().at(0),
            "afm metrics: error: no_such_run is not a directory; give a run directory written by afm simulate or afm "
            "import-log");
  // Cells so small that the zone's grid would not fit in memory: refused before it is made.
  const auto tiny =
      runAfm(dir_, "tinycells", "metrics run_plain --truth basin.afmtin --level 5 --cell-size-m 0.0001", dir_);
  EXPECT_EQ(tiny.code, 2);
  EXPECT_EQ(tiny.errLines(),
            std::vector<std::string>{
                "afm metrics: error: the map grid would have too many cells: the zone of lawnmower in "
                "run_plain/mission.msn (north 500 to 800 m, east 900 to 1300 m) at a cell size of 1e-04 m would be "
                "3000000 rows by 4000000 columns, 12000000000000 cells, more than the limit of 10000000; give a "
                "--cell-size-m of at least 0.11 m"});
  EXPECT_TRUE(tiny.out.empty());
}

TEST_F(CliSimulate, AZoneOfTooManyMapCellsIsRefusedBeforeTheRun) {
  // A lawnmower that maps as it goes, and the appendix A trench_finder, each with its zone
  // widened to 200 km and cells of 0.2 m: 10^12 cells. Exit 7 (the mission cannot be flown),
  // naming the behavior's line, and no run directory.
  const std::string wide =
      " --set LIM.north_lim=100000 --set LIM.south_lim=-100000 --set LIM.east_lim=100000 --set "
      "LIM.west_lim=-100000 --set LIM.cell_size=0.2";
  const auto with = [&](const std::string& behavior) {
    std::string s = wide;
    for (auto at = s.find("LIM"); at != std::string::npos; at = s.find("LIM")) s.replace(at, 3, behavior);
    return s;
  };
  const std::string grid =
      "the map grid would have too many cells: the zone (north -1e+05 to 1e+05 m, east -1e+05 to 1e+05 m) at a cell "
      "size of 0.2 m would be 1000000 rows by 1000000 columns, 1000000000000 cells, more than the limit of 10000000; "
      "give a smaller zone (north_lim, south_lim, east_lim and west_lim), or a cell_size of at least 64 m";
  std::string text = kMission;
  text.insert(text.find("b_arg: lane_spacing(m) 10\n"), "b_arg: detect_thresh(m) 5\n");
  const auto lm = simulateText("widelm", text, with("lawnmower"));
  EXPECT_EQ(lm.code, 7) << lm.err;
  ASSERT_FALSE(lm.errLines().empty());
  EXPECT_EQ(lm.errLines().back(), "afm simulate: error: widelm.msn:7: behavior lawnmower: " + grid);
  const std::string appendix = shellQuote((dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string());
  const auto tf = runAfm(
      dir_, "widetf", "simulate " + appendix + " --terrain basin.afmtin -o run_widetf" + with("trench_finder"), dir_);
  EXPECT_EQ(tf.code, 7) << tf.err;
  ASSERT_FALSE(tf.errLines().empty());
  EXPECT_NE(tf.errLines().back().find("thesis_appendix_a.msn:56: behavior trench_finder: " + grid), std::string::npos)
      << tf.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run_widetf"));
  for (const auto& f : filesIn(dir_)) EXPECT_EQ(f.find(".afmtmp-"), std::string::npos) << f;
}

}  // namespace
}  // namespace afm::test
