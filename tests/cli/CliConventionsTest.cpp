// What every afm command shares (docs/cli.md "Conventions"): outputs whose parent directories
// are created, --json FILE and afm_version in every report, one shape of a CRS, lengths to
// the millimetre, option errors in afm's words, --help with defaults and an example, --debug,
// --quiet, replaced outputs, and errors caused by a --set that name it.
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"
#include "TestSupport.hpp"

namespace afm::test {
namespace {
namespace fs = std::filesystem;

//! One basin and one short appendix A run for the whole suite.
class CliConventions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-conventions");
    ASSERT_EQ(importBasin(dir_).code, 0);
    const auto r = run("sim", "simulate " + mission() +
                                  " --terrain basin.afmtin -o runs/short/tf --set mission_timer.time=900 "
                                  "--set setpoint.time=900");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string mission() {
    return shellQuote((dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string());
  }
  static RunResult run(const std::string& tag, const std::string& args) { return runAfm(dir_, tag, args, dir_); }
  static fs::path dir_;
};
fs::path CliConventions::dir_;

//! Every number under a key ending in _m has at most three decimals.
void expectLengthsInMillimetres(const nlohmann::json& j, const std::string& path, bool underM = false) {
  if (j.is_number_float() && underM) {
    const double v = j.get<double>();
    EXPECT_NEAR(v * 1000, std::round(v * 1000), 1e-6 * std::max(1.0, std::abs(v))) << path << " = " << v;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      const bool m = underM || (k.size() > 2 && k.compare(k.size() - 2, 2, "_m") == 0);
      expectLengthsInMillimetres(it.value(), path + "." + k, m);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) expectLengthsInMillimetres(v, path + "[]", underM);
  }
}

//! A CRS in a report: {"name", "code", "wkt"}.
void expectCrsShape(const nlohmann::json& crs, const std::string& where) {
  ASSERT_TRUE(crs.is_object()) << where << ": " << crs.dump();
  EXPECT_EQ(crs.value("name", ""), "WGS 84 / UTM zone 19N") << where;
  EXPECT_EQ(crs.value("code", ""), "EPSG:32619") << where;
  EXPECT_EQ(crs.value("wkt", "").rfind("PROJCRS[", 0), 0U) << where;
}

TEST_F(CliConventions, EveryReportGoesToJsonFileWithTheVersionOneCrsShapeAndMillimetres) {
  struct Case {
    const char* tag;
    std::string args;
    const char* crsKey;  //!< where the report's CRS is, or nullptr
  };
  const std::vector<Case> cases = {
      {"import",
       "import " + shellQuote((dataDir() / "synthetic" / "charles_basin.xyz").string()) + " -o out/basin2.afmtin",
       "crs"},
      {"info", "info basin.afmtin", "crs"},
      {"contour", "contour basin.afmtin --levels 7 -o out/t7.gpkg", "crs"},
      {"contour-run", "contour runs/short/tf --method both -o out/r7.gpkg", "crs"},
      {"metrics", "metrics runs/short/tf --truth basin.afmtin", nullptr},
      {"compare", "contour-compare out/r7.gpkg --truth basin.afmtin", nullptr},
      {"geotiff", "export-geotiff runs/short/tf --layer feature -o out/f.tif", "crs"},
      {"vector", "export-vector runs/short/tf -o out/run.gpkg", "crs"},
      {"plot", "plot runs/short/tf --kind track -o out/t.png", nullptr},
      {"synth", "synth -o out/s.xyz --track-spacing-m 200", "crs"},
      {"simulate",
       "simulate " + mission() +
           " --terrain basin.afmtin -o runs/short/tf2 --set mission_timer.time=60 --set setpoint.time=60",
       nullptr},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.tag);
    const std::string json = std::string("reports/") + c.tag + ".json";  // reports/ is created
    const auto r = run(c.tag, c.args + " --json " + json);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "") << "--json FILE sends the report to the file alone";
    const auto j = nlohmann::json::parse(slurp(dir_ / json));
    EXPECT_EQ(j.value("afm_version", ""), "0.1.0");
    if (c.crsKey != nullptr) expectCrsShape(j[c.crsKey], c.tag);
    expectLengthsInMillimetres(j, c.tag);
  }
  // contour-compare's inputs carry the same shape.
  const auto cmp = nlohmann::json::parse(slurp(dir_ / "reports" / "compare.json"));
  expectCrsShape(cmp["recon"]["crs"], "compare recon");
  // export-geotiff gives its bounds as import and info do.
  const auto tif = nlohmann::json::parse(slurp(dir_ / "reports" / "geotiff.json"));
  const auto info = nlohmann::json::parse(slurp(dir_ / "reports" / "info.json"));
  for (const auto* k : {"bounds_local", "bounds_map"}) {
    ASSERT_TRUE(tif.contains(k)) << k;
    EXPECT_EQ(tif[k].size(), info[k].size()) << k;
    EXPECT_EQ(tif[k].begin().key(), info[k].begin().key()) << k;
  }
}

TEST_F(CliConventions, ParentDirectoriesOfEveryOutputAreCreated) {
  auto r = run("deep-contour", "contour basin.afmtin --levels 6 -o a/b/c/iso.geojson --json d/e/report.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "a" / "b" / "c" / "iso.geojson"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "d" / "e" / "report.json"));
  // A run directory under directories that do not exist yet (the README's runs/appendix_a).
  r = run("deep-run", "simulate " + mission() +
                          " --terrain basin.afmtin -o new/runs/x --set mission_timer.time=30 --set setpoint.time=30");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "new" / "runs" / "x" / "summary.json"));
}

TEST_F(CliConventions, OutputsOtherThanRunDirectoriesAreReplaced) {
  ASSERT_EQ(run("first", "contour basin.afmtin --levels 6 -o out/replace.geojson").code, 0);
  const std::string six = slurp(dir_ / "out" / "replace.geojson");
  const auto r = run("second", "contour basin.afmtin --levels 7 -o out/replace.geojson");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "replacing is silent";
  const std::string seven = slurp(dir_ / "out" / "replace.geojson");
  EXPECT_NE(seven, six);
  EXPECT_NE(seven.find("\"level\": 7"), std::string::npos) << seven.substr(0, 400);
}

TEST_F(CliConventions, AnOutputThatWouldReplaceAnInputOrCannotBeWrittenIsRefusedBeforeAnyWork) {
  ASSERT_EQ(run("log", "export-log runs/short/tf -o guard/log.csv").code, 0);
  const std::string log = slurp(dir_ / "guard" / "log.csv");
  struct Case {
    std::string tag, args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"json-is-input", "import-log guard/log.csv --level 7 -o guard/run --json guard/log.csv", 2,
       "afm import-log: error: the output 'guard/log.csv' is the input 'guard/log.csv' itself, which writing it would "
       "replace; give the output a new path"},
      {"run-file", "export-log runs/short/tf -o runs/short/tf/pings.csv", 2,
       "afm export-log: error: the output 'runs/short/tf/pings.csv' is the file pings.csv of the run directory "
       "'runs/short/tf', the input, which writing it would replace; give the output a new path"},
      {"twice", "contour runs/short/tf -o guard/c.gpkg --json guard/c.gpkg", 2,
       "afm contour: error: the output 'guard/c.gpkg' is given twice, and the second would replace the first; give "
       "each output its own path"},
      {"json-dir", "contour runs/short/tf -o guard/d.gpkg --json guard", 3,
       "afm contour: error: 'guard' is a directory; give --json a file to write the report to"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.tag, c.args);
    EXPECT_EQ(r.code, c.code) << c.tag << ": " << r.err;
    ASSERT_EQ(r.errLines().size(), 1u) << c.tag << ": " << r.err;
    EXPECT_EQ(r.errLines()[0], c.message) << c.tag;
  }
  EXPECT_EQ(slurp(dir_ / "guard" / "log.csv"), log);
  EXPECT_FALSE(fs::exists(dir_ / "guard" / "run"));
  EXPECT_FALSE(fs::exists(dir_ / "guard" / "c.gpkg"));
  EXPECT_FALSE(fs::exists(dir_ / "guard" / "d.gpkg"));
  EXPECT_EQ(filesIn(dir_ / "guard"), (std::vector<std::string>{"log.csv"}));
  // A new file beside a run's own files is an output like any other.
  EXPECT_EQ(run("beside", "contour runs/short/tf -o runs/short/tf/contour.gpkg").code, 0);
}

TEST_F(CliConventions, ContourCompareTakesJsonAndKeepsMinusOAsADeprecatedAlias) {
  ASSERT_EQ(run("c", "contour runs/short/tf -o out/alias.gpkg").code, 0);
  auto r = run("alias", "contour-compare out/alias.gpkg --truth basin.afmtin -o out/alias.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "afm contour-compare: warning: -o is deprecated for the report; use --json out/alias.json\n");
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "out" / "alias.json")).value("afm_version", ""), "0.1.0");
  r = run("alias-quiet", "--quiet contour-compare out/alias.gpkg --truth basin.afmtin -o out/alias.json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "--quiet silences warnings";
  r = run("both", "contour-compare out/alias.gpkg --truth basin.afmtin -o a.json --json b.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "afm contour-compare: error: -o is a deprecated alias of --json; give --json alone\n");
}

TEST_F(CliConventions, OptionErrorsNameTheOptionTheValueAndWhatIsAccepted) {
  struct Case {
    std::string args;
    std::string line;
  };
  const std::vector<Case> cases = {
      {"contour basin.afmtin --interval 0 -o out/x.gpkg",
       "afm contour: error: --interval is '0', but should be a number greater than 0; run 'afm contour --help' for "
       "the options"},
      {"contour basin.afmtin --levels 6,x -o out/x.gpkg",
       "afm contour: error: --levels is 'x', but should be a number; run 'afm contour --help' for the options"},
      {"contour-compare a.gpkg --truth basin.afmtin --min-completeness 2",
       "afm contour-compare: error: --min-completeness is '2', but should be a number from 0 to 1; run 'afm "
       "contour-compare --help' for the options"},
      {"simulate m.msn --terrain basin.afmtin -o out/r --seed x",
       "afm simulate: error: --seed is 'x', but should be a whole number of at least 0; run 'afm simulate --help' "
       "for the options"},
      // An unsigned option would otherwise take -1 as 2^64 − 1, or print the parser's own wording.
      {"simulate m.msn --terrain basin.afmtin -o out/r --seed -1",
       "afm simulate: error: --seed is '-1', but should be a whole number of at least 0; run 'afm simulate --help' "
       "for the options"},
      {"synth -o out/s.xyz --seed -1",
       "afm synth: error: --seed is '-1', but should be a whole number of at least 0; run 'afm synth --help' for "
       "the options"},
      {"sweep s.sweep -o out/sw -j -1",
       "afm sweep: error: --jobs is '-1', but should be a whole number of at least 0; run 'afm sweep --help' for "
       "the options"},
      {"contour basin.afmtin -o out/x.gpkg --levels",
       "afm contour: error: --levels needs a value (a number); run 'afm contour --help' for the options"},
      {"import a.xyz -o out/a.afmtin --bogus",
       "afm import: error: unknown option '--bogus'; run 'afm import --help' for the options"},
      {"contour basin.afmtin other.afmtin -o out/x.gpkg",
       "afm contour: error: unexpected argument 'other.afmtin'; run 'afm contour --help' for the options"},
      {"import a.xyz -o out/a.afmtin --duplicates most",
       "afm import: error: --duplicates is 'most', but should be one of shoalest, mean or first; run 'afm import "
       "--help' for the options"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run("opt", c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, c.line + "\n");
    EXPECT_EQ(r.out, "");
  }
}

TEST_F(CliConventions, HelpOfAnUnknownCommandIsAUsageError) {
  const auto r = run("unknown-help", "frobnicate --help");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind("afm: error: unknown command 'frobnicate'; the commands are: import, ", 0), 0U) << r.err;
}

TEST_F(CliConventions, HelpShowsDefaultsAndAnExample) {
  const auto r = run("help", "simulate --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--seed UINT=1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Example:\n  afm simulate examples/thesis_appendix_a.msn"), std::string::npos) << r.out;
  const auto c = run("help-cc", "contour-compare --help");
  EXPECT_NE(c.out.find("--s44-order TEXT=1a"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("--json"), std::string::npos) << c.out;
}

TEST_F(CliConventions, DebugPrintsTheErrorItsTypeAndAStackAndExitsWithItsCode) {
  const auto r = run("debug", "--debug info missing.afmtin");
  EXPECT_EQ(r.code, 3) << r.err;
  const auto lines = r.errLines();
  ASSERT_GE(lines.size(), 3U) << r.err;
  EXPECT_EQ(lines[0], "afm info: error (afm::IoError, exit 3): cannot open 'missing.afmtin': no such file");
  EXPECT_EQ(lines[1], "stack trace, innermost first:");
  EXPECT_NE(r.err.find("InfoCommand::run"), std::string::npos) << "the trace names afm's functions: " << r.err;
}

TEST_F(CliConventions, AZoneMostlyOffTheTerrainIsWarnedOfUnlessQuiet) {
  // The basin spans about 2.2 km east: a zone reaching 20 km east lies mostly off it.
  const std::string args = "simulate " + mission() +
                           " --terrain basin.afmtin -o runs/offzone --set trench_finder.east_lim=20000 "
                           "--set mission_timer.time=30 --set setpoint.time=30";
  auto r = run("offzone", args);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("afm simulate: warning: the zone of trench_finder (north 200 to 1600 m, east 200 "
                                  "to 20000 m) lies ",
                                  0),
            0U)
      << r.err;
  EXPECT_NE(r.err.find("% off the terrain"), std::string::npos) << r.err;
  r = run("offzone-quiet", "--quiet " + args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // The appendix A zone lies over the basin: no warning.
  r = run("onzone", "simulate " + mission() +
                        " --terrain basin.afmtin -o runs/onzone --set mission_timer.time=30 --set setpoint.time=30");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST_F(CliConventions, CellsTooSmallForTheCellByCellFollowAreWarnedOf) {
  // The thesis' rule: cells at least twice the turning radius (8 m), when the vehicle steers
  // from cell to cell. The appendix A mission's 10 m cells with contour tracking: no warning.
  const std::string args =
      "simulate " + mission() + " --terrain basin.afmtin --set mission_timer.time=30 --set setpoint.time=30";
  auto r = run("cbc", args + " -o runs/cbc --set trench_finder.contour_tracking=0");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind(
                "afm simulate: warning: " + (dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string() +
                    ":56: the cell_size of trench_finder (10 m) is less than twice",
                0),
            0U)
      << r.err;
  EXPECT_NE(r.err.find("give cell_size 16 m or more"), std::string::npos) << r.err;
  r = run("cbc16", args + " -o runs/cbc16 --set trench_finder.contour_tracking=0 --set trench_finder.cell_size=16");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST_F(CliConventions, AnErrorCausedByASetNamesTheSet) {
  auto r =
      run("set-lim", "simulate " + mission() + " --terrain basin.afmtin -o runs/bad --set trench_finder.north_lim=100");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err, "afm simulate: error: with --set 'trench_finder.north_lim=100': " +
                       (dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string() +
                       ":56: behavior trench_finder has north_lim 100 m not north of south_lim 200 m\n");
  r = run("set-start", "simulate " + mission() + " --terrain basin.afmtin -o runs/bad --set real_x=90000");
  EXPECT_EQ(r.code, 7) << r.err;
  EXPECT_EQ(r.err.rfind("afm simulate: error: --set 'real_x=90000': the start position (north 90000.0 m", 0), 0U)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "runs" / "bad"));
}

}  // namespace
}  // namespace afm::test
