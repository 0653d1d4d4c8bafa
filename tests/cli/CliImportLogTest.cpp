// afm import-log and afm export-log: a simulated lawnmower run exported as a vehicle log and
// imported back maps the same cells and draws the same contour, in local and in geographic
// coordinates; the imported run is read by contour, correct-nav, export-geotiff, export-vector
// and plot, and the commands that need the truth say so; the Lake 227 transects imported as a
// boat's log give the lake's 5 m isobath; and bad logs are refused in one line, leaving nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {
namespace fs = std::filesystem;

//! The lawnmower's 300 m zone over the basin's main trench, and where the vehicle starts.
constexpr const char* kZone = "900,600,1000,700";
constexpr const char* kFrame = " --crs EPSG:32619 --origin 327600,4690400";
constexpr const char* kTframe = " --t-srs EPSG:32619 --origin 327600,4690400";

class CliImportLog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-import-log");
    auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string mission = shellQuote((dataDir().parent_path() / "examples" / "lawnmower_baseline.msn").string());
    r = run("sim",
            "simulate " + mission +
                " --terrain basin.afmtin -o lm --set mission_timer.time=3600 --set lawnmower.south_lim=600 --set "
                "lawnmower.north_lim=900 --set lawnmower.west_lim=700 --set lawnmower.east_lim=1000 --set real_x=600 "
                "--set real_y=700 --set u_veh_init_north=600 --set u_veh_init_east=700");
    ASSERT_EQ(r.code, 0) << r.err;
    r = run("export", "export-log lm -o lm.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    r = run("import",
            std::string("import-log lm.csv --level 7 --zone ") + kZone + kFrame + " --fixes lm/fixes.csv -o lmi");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static RunResult run(const std::string& tag, const std::string& args) { return runAfm(dir_, tag, args, dir_); }
  static nlohmann::json json(const RunResult& r) { return nlohmann::json::parse(r.out.empty() ? "{}" : r.out); }
  //! The rows of a CSV, split at commas (the header first).
  static std::vector<std::vector<std::string>> csv(const fs::path& p) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(slurp(p));
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> f;
      std::istringstream s(line);
      for (std::string x; std::getline(s, x, ',');) f.push_back(x);
      if (!line.empty() && line.back() == ',') f.emplace_back();
      rows.push_back(f);
    }
    return rows;
  }
  //! cells.csv of two runs: the same cells, visits, first visits and feature samples, and mean
  //! depths within the millimetre the files keep them to.
  static void expectSameCells(const std::string& a, const std::string& b) {
    const auto ca = csv(dir_ / a / "cells.csv"), cb = csv(dir_ / b / "cells.csv");
    ASSERT_EQ(ca.size(), cb.size());
    ASSERT_GT(ca.size(), 100u);
    std::size_t features = 0;
    for (std::size_t i = 0; i < ca.size(); ++i) {
      ASSERT_EQ(ca[i].size(), 10u);
      ASSERT_EQ(cb[i].size(), 10u);
      for (std::size_t k : {0, 1, 2, 3, 4, 5, 6, 8}) EXPECT_EQ(ca[i][k], cb[i][k]) << "cells.csv line " << i + 1;
      if (i == 0) continue;
      features += ca[i][6] != "0" ? 1 : 0;
      for (std::size_t k : {7, 9}) {
        ASSERT_EQ(ca[i][k].empty(), cb[i][k].empty());
        if (!ca[i][k].empty()) {
          EXPECT_NEAR(std::stod(ca[i][k]), std::stod(cb[i][k]), 1.5e-3) << "line " << i + 1;
        }
      }
    }
    EXPECT_GE(features, 10u);
  }
  //! The Hausdorff distance between two runs' mapped 7 m contours.
  static double contourDistance(const std::string& a, const std::string& b) {
    EXPECT_EQ(run("ca_" + a, "contour " + a + " -o " + a + "_7m.gpkg").code, 0);
    EXPECT_EQ(run("cb_" + b, "contour " + b + " -o " + b + "_7m.gpkg").code, 0);
    const auto r = run("cc_" + a + b, "contour-compare " + b + "_7m.gpkg --truth " + a + "_7m.gpkg --level 7");
    EXPECT_EQ(r.code, 0) << r.err;
    return json(r).at("hausdorff_m").get<double>();
  }
  static fs::path dir_;
};
fs::path CliImportLog::dir_;

TEST_F(CliImportLog, SimulatedRunExportedAndImportedGivesTheSameProducts) {
  expectSameCells("lm", "lmi");
  // The feature-hits curve: the same cells at the same times (the imported run has no truth).
  const auto ha = csv(dir_ / "lm" / "hits.csv"), hb = csv(dir_ / "lmi" / "hits.csv");
  ASSERT_EQ(ha.size(), hb.size());
  for (std::size_t i = 1; i < ha.size(); ++i) {
    EXPECT_EQ(ha[i][0], hb[i][0]);
    EXPECT_EQ(ha[i][1], hb[i][1]);
    EXPECT_EQ(hb[i][2], "0");
  }
  // The same pings, so the same contour: the same report and not a millimetre apart.
  const auto a = run("contour_lm", "contour lm -o lm_x.gpkg"), b = run("contour_lmi", "contour lmi -o lmi_x.gpkg");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(json(a).at("methods"), json(b).at("methods"));
  EXPECT_GE(json(b).at("methods").at("edgels").at("edgels").get<int>(), 10);
  EXPECT_EQ(contourDistance("lm", "lmi"), 0.0);
  const auto summary = nlohmann::json::parse(slurp(dir_ / "lmi" / "summary.json"));
  EXPECT_EQ(summary.at("imported").at("positions"), "north,east");
  EXPECT_EQ(summary.at("imported").at("filter"), "log");
  EXPECT_EQ(summary.at("frame").at("crs").at("code"), "EPSG:32619");
}

TEST_F(CliImportLog, ATidalLogReducedByItsGaugeGivesTheDatumsContour) {
  // The lawnmower's log as if flown on a rising and falling sea: the water stands h(t) above
  // the datum (a semi-diurnal tide, 1.5 ± 1.2 m), the vehicle holds its depth below the
  // surface, so every altitude and its own filtered depth are h deeper. The gauge reads h
  // every 6 minutes.
  const double period = 44712, pi = std::numbers::pi;
  const auto h = [&](double t) { return 1.5 + 1.2 * std::sin(2 * pi * t / period); };
  const auto rows = csv(dir_ / "lm.csv");
  const auto col = [&](const std::string& name) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), name);
    EXPECT_NE(it, rows[0].end()) << name;
    return static_cast<std::size_t>(it - rows[0].begin());
  };
  const std::size_t ct = col("t"), ca = col("altitude_m"), cf = col("filtered_depth_m");
  std::ostringstream tidal;
  tidal.precision(12);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> f = rows[i];
    if (i > 0) {
      const double t = std::stod(f[ct]);
      for (std::size_t k : {ca, cf}) {
        if (!f[k].empty()) {
          std::ostringstream v;
          v.precision(12);
          v << std::stod(f[k]) + h(t);
          f[k] = v.str();
        }
      }
    }
    for (std::size_t k = 0; k < f.size(); ++k) tidal << (k ? "," : "") << f[k];
    tidal << "\n";
  }
  writeText(dir_ / "tidal.csv", tidal.str());
  std::ostringstream gauge;
  gauge.precision(12);
  gauge << "t,height_m\n";
  for (double t = 0; t <= 3960; t += 360) gauge << t << "," << h(t) << "\n";
  writeText(dir_ / "gauge.csv", gauge.str());
  const std::string common = std::string(" --level 7 --zone ") + kZone + kFrame;
  auto r = run("tidal", "import-log tidal.csv" + common + " -o tidal_observed");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(json(r).at("tide").is_null());
  r = run("tidal_reduced", "import-log tidal.csv" + common + " --tide gauge.csv -o tidal_reduced");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json(r).at("tide").at("rows"), 12);
  EXPECT_GT(json(r).at("tide").at("height_max_m").get<double>(), 1.5);
  // As observed, the 7 m line lies shoalward of the datum's by the tide's height over the
  // slope; reduced, it is the simulated run's own, the cells too (depths to the millimetre).
  EXPECT_GT(contourDistance("lm", "tidal_observed"), 10.0);
  EXPECT_LT(contourDistance("lm", "tidal_reduced"), 0.5);
  const auto a = csv(dir_ / "lm" / "cells.csv"), b = csv(dir_ / "tidal_reduced" / "cells.csv");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 1; i < a.size(); ++i) {
    ASSERT_EQ(a[i][9].empty(), b[i][9].empty()) << i;
    if (!a[i][9].empty()) {
      EXPECT_NEAR(std::stod(a[i][9]), std::stod(b[i][9]), 2e-3) << "cells.csv line " << i + 1;
    }
  }
}

TEST_F(CliImportLog, GeographicLogAndOwnFilterGiveTheSameProducts) {
  auto r = run("export_ll", "export-log lm --positions lon,lat -o lm_ll.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json(r).at("crs").at("code"), "EPSG:4326");
  EXPECT_EQ(slurp(dir_ / "lm_ll.csv").substr(0, 10), "t,lon,lat,");
  r = run("import_ll", std::string("import-log lm_ll.csv --level 7 --zone ") + kZone + kTframe + " -o lmg");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json(r).at("positions"), "lon,lat");
  expectSameCells("lm", "lmg");
  EXPECT_LT(contourDistance("lm", "lmg"), 0.002);
  // Without the run's filtered depths afm filters the bottom depths itself, as the simulator
  // does (a window of 5): the same cells, and the contour within the files' millimetre.
  r = run("export_nf", "export-log lm --no-filtered-depth -o lm_nf.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("import_nf", std::string("import-log lm_nf.csv --level 7 --zone ") + kZone + kFrame + " -o lmf");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json(r).at("filter"), "moving window of 5 pings");
  EXPECT_LT(contourDistance("lm", "lmf"), 0.01);
  const auto ca = csv(dir_ / "lm" / "cells.csv"), cf = csv(dir_ / "lmf" / "cells.csv");
  ASSERT_EQ(ca.size(), cf.size());
  std::size_t sameFeature = 0;
  for (std::size_t i = 1; i < ca.size(); ++i) sameFeature += (ca[i][6] == "0") == (cf[i][6] == "0") ? 1 : 0;
  EXPECT_GE(sameFeature, ca.size() - 2);  // a sample within a millimetre of the dead band may flip
}

TEST_F(CliImportLog, ProductCommandsReadTheImportedRun) {
  auto r = run("correct", "correct-nav lmi -o lmc");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = json(r);
  EXPECT_GT(j.at("fixes").get<int>(), 100);
  EXPECT_FALSE(j.contains("navigation_error_m"));  // no truth to measure it by
  EXPECT_TRUE(nlohmann::json::parse(slurp(dir_ / "lmc" / "summary.json")).contains("imported"));
  r = run("geotiff", "export-geotiff lmi --layer feature -o lmi_feature.tif");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(json(r).at("valid_pixels").get<int>(), 300);
  r = run("vector", "export-vector lmi -o lmi.gpkg");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json(r);
  EXPECT_FALSE(j.at("layers").contains("track_true"));
  EXPECT_EQ(j.at("omitted").at("track_true"),
            "the run was imported from a vehicle log (afm import-log): it has no true track");
  EXPECT_EQ(j.at("layers").at("track_nav"), 1);
  EXPECT_GT(j.at("layers").at("edgels").get<int>(), 10);
  r = run("plot", "plot lmi -o lmi.png");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("plot_truth", "plot lmi --truth basin.afmtin --kind maps -o lmi_maps.png");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("compare", "contour lmi -o lmi_7m.gpkg");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("compare2", "contour-compare lmi_7m.gpkg --truth basin.afmtin --level 7 --zone lmi");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(json(r).at("completeness").get<double>(), 0.3);

  // What needs the truth says so, in one line, with exit 2.
  r = run("metrics", "metrics lmi --truth basin.afmtin");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_EQ(r.errLines()[0],
            "afm metrics: error: the run lmi was imported from a vehicle log (afm import-log) and has no truth (true "
            "track, terrain), which afm metrics needs; judge its contour against a reference survey instead: afm "
            "contour lmi -o mapped.gpkg, then afm contour-compare mapped.gpkg --truth SURVEY");
  r = run("baseline", "metrics lm --truth basin.afmtin --baseline lmi");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("which afm metrics --baseline needs; give a run of afm simulate as the baseline"),
            std::string::npos)
      << r.err;
  r = run("nav_error", "plot lmi --kind nav-error -o nav.png");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_EQ(r.errLines()[0],
            "afm plot: error: the run lmi was imported from a vehicle log (afm import-log) and has no truth, so it has "
            "no navigation error to draw; use --kind track, maps or hits");
  EXPECT_FALSE(fs::exists(dir_ / "nav.png"));
}

TEST_F(CliImportLog, LogWithoutCrsIsMappedInItsOwnFrame) {
  // A north,east log without --crs: a run without a CRS, whose contour is compared with a
  // contour without one, and refused against a truth in a CRS.
  auto r = run("plain", std::string("import-log lm.csv --level 7 --zone ") + kZone + " -o plain");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(json(r).at("crs").is_null());
  expectSameCells("lm", "plain");
  r = run("plain_contour", "contour plain -o plain_7m.gpkg");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("plain_self", "contour-compare plain_7m.gpkg --truth plain_7m.gpkg --level 7");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json(r).at("hausdorff_m"), 0.0);
  r = run("plain_truth", "contour-compare plain_7m.gpkg --truth basin.afmtin --level 7");
  EXPECT_EQ(r.code, 5);
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_EQ(r.errLines()[0],
            "afm contour-compare: error: 'plain_7m.gpkg' carries no CRS but 'basin.afmtin' is in EPSG:32619; write "
            "both files with their CRS");
  // Its zone cannot be placed on a truth in a CRS, and its local metres are not KML's
  // longitude and latitude.
  r = run("lm_contour", "contour lm -o lm_7m.gpkg");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("plain_zone", "contour-compare lm_7m.gpkg --truth basin.afmtin --level 7 --zone plain");
  EXPECT_EQ(r.code, 5) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.errLines()[0].find("the run 'plain' has no CRS"), std::string::npos) << r.err;
  r = run("plain_kml", "export-vector plain -o plain.kml");
  EXPECT_EQ(r.code, 5) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_EQ(r.errLines()[0],
            "afm export-vector: error: the run plain has no CRS (a vehicle log imported without its CRS), so its "
            "positions cannot be written to KML, which is longitude and latitude; write a .gpkg or .geojson in the "
            "run's local metres, or import the log again with its CRS");
  EXPECT_FALSE(fs::exists(dir_ / "plain.kml"));
}

TEST_F(CliImportLog, BadLogsAreRefusedInOneLineLeavingNothing) {
  const std::string header = "t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n";
  struct Case {
    std::string tag, log, args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"missing", "t,north,east,heading_deg,depth_m,altitude_m\n0,0,0,0,0,1\n", "--level 7", 4,
       "afm import-log: error: bad_missing.csv:1: the header has no column 'speed_mps'; a vehicle log needs t, north "
       "and east (or lon and lat, or x and y), heading_deg, speed_mps, depth_m and altitude_m (docs/formats.md, "
       "\"Vehicle log\")"},
      {"number", header + "0,0,0,0,1,0,1\n1,0,1,0,fast,0,1\n", "--level 7", 4,
       "afm import-log: error: bad_number.csv:3: column 'speed_mps' is 'fast', which is not a number"},
      {"backwards", header + "10,0,0,0,1,0,1\n10,0,1,0,1,0,1\n9.5,0,2,0,1,0,1\n", "--level 7", 4,
       "afm import-log: error: bad_backwards.csv:4: t is 9.5 s, earlier than 10 s on line 3: the log's time goes "
       "backwards; sort it by time, or split it into logs of one mission"},
      {"level", header + "0,0,0,0,1,0,1\n", "", 2,
       "afm import-log: error: --level is required; run 'afm import-log --help' for the options"},
      {"negative", header + "0,0,0,0,1,0,1\n", "--level -5", 2,
       "afm import-log: error: --level is -5, but should be a depth of at least 0 (m, positive down), as a mission's "
       "detect_thresh is"},
      {"xy", "t,x,y,heading_deg,speed_mps,depth_m,altitude_m\n0,327600,4690400,0,1,0,2\n", "--level 7", 2,
       "afm import-log: error: the log gives x,y positions, whose CRS afm cannot guess; give it with --crs (for "
       "example --crs EPSG:32615)"},
      {"crs", "t,lon,lat,heading_deg,speed_mps,depth_m,altitude_m\n0,-93,49,0,1,0,2\n", "--level 7 --crs EPSG:999999",
       5, ""},
      {"stray", header + "0,0,0,0,1,0,1\n1,0,1,0,1,0,1\n2,1e8,1e8,0,1,0,1\n3,0,2,0,1,0,1\n", "--level 7", 2,
       "afm import-log: error: the map grid would have too many cells: the track's bounding box (north 0 to 1e+08 m, "
       "east 0 to 1e+08 m) at a cell size of 10 m would be 10000000 rows by 10000000 columns, 100000000000000 cells, "
       "more than the limit of 10000000; give the area to map with --zone (the position farthest from the track's "
       "median, north 1e+08 m and east 1e+08 m, is logged at t = 2 s), or a --cell-size-m of at least 32000 m"},
      {"widezone", header + "0,0,0,0,1,0,1\n1,0,1,0,1,0,1\n", "--level 7 --zone 1e8,-1e8,1e8,-1e8", 2,
       "afm import-log: error: the map grid would have too many cells: the --zone (north -1e+08 to 1e+08 m, east "
       "-1e+08 to 1e+08 m) at a cell size of 10 m would be 20000000 rows by 20000000 columns, 400000000000000 "
       "cells, more than the limit of 10000000; give a smaller --zone, or a --cell-size-m of at least 64000 m"},
      {"fix", header + "0,0,0,0,1,0,1\n20,0,20,0,1,0,1\n", "--level 7 --fixes bad_fixes.csv", 6,
       "afm import-log: error: bad_fixes.csv:3: the fix at 45 s lies outside the log's time span 0–20 s by more "
       "than its logging interval of 20 s; give fixes within it, on the log's clock"},
      {"tide", header + "0,0,0,0,1,0,1\n20,0,20,0,1,0,1\n", "--level 7 --tide tide_short.csv", 6,
       "afm import-log: error: tide_short.csv: its heights span t = 0 to 10 s, but the log bad_tide.csv runs from "
       "t = 0 to 20 s; give heights over the whole log, on the log's clock"},
      {"tidefile", header + "0,0,0,0,1,0,1\n20,0,20,0,1,0,1\n", "--level 7 --tide tide_empty.csv", 4,
       "afm import-log: error: tide_empty.csv:3: height_m is empty or not a finite number"},
  };
  writeText(dir_ / "bad_fixes.csv", "t,north,east,sigma_m\n0,0,0,3\n45,0,45,3\n");
  writeText(dir_ / "tide_short.csv", "t,height_m\n0,1\n10,1.5\n");
  writeText(dir_ / "tide_empty.csv", "t,height_m\n0,1\n20,\n");
  for (const auto& c : cases) {
    const std::string log = "bad_" + c.tag + ".csv";
    writeText(dir_ / log, c.log);
    const auto r = run("bad_" + c.tag, "import-log " + log + " " + c.args + " -o out/bad_" + c.tag);
    EXPECT_EQ(r.code, c.code) << c.tag << ": " << r.err;
    ASSERT_EQ(r.errLines().size(), 1u) << c.tag << ": " << r.err;
    if (!c.message.empty()) {
      EXPECT_EQ(r.errLines()[0], c.message) << c.tag;
    } else {
      EXPECT_EQ(r.errLines()[0].rfind("afm import-log: error: --crs 'EPSG:999999'", 0), 0u) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "out" / ("bad_" + c.tag))) << c.tag;
  }
  if (fs::exists(dir_ / "out")) {
    EXPECT_TRUE(filesIn(dir_ / "out").empty());
  }
}

//! The Lake 227 soundings (latitude, longitude, negative depth) as a boat's log, one sounding
//! a ping at 1 m/s along the transects, at the surface, the sounding as the altitude; the
//! first six points, 3.6 km from the lake, left out.
void writeLake227Log(const fs::path& out) {
  std::ifstream in(dataDir() / "ela_lake227" / "227_LA.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::array<double, 3>> p;
  while (std::getline(in, line)) {
    std::array<double, 3> v{};
    char comma = 0;
    std::istringstream(line) >> v[0] >> comma >> v[1] >> comma >> v[2];
    p.push_back(v);
  }
  std::ofstream o(out);
  o.precision(10);
  o << "t,lon,lat,heading_deg,speed_mps,depth_m,altitude_m\n";
  double t = 0;
  for (std::size_t i = 6; i < p.size(); ++i) {
    const double c = std::cos(p[i][0] * std::numbers::pi / 180);
    if (i > 6) t += std::max(0.1, std::hypot(p[i][0] - p[i - 1][0], (p[i][1] - p[i - 1][1]) * c) * 111320.0);
    double h =
        i + 1 < p.size() ? std::atan2((p[i + 1][1] - p[i][1]) * c, p[i + 1][0] - p[i][0]) * 180 / std::numbers::pi : 0;
    if (h < 0) h += 360;
    o << t << "," << p[i][1] << "," << p[i][0] << "," << h << ",1,0," << -p[i][2] << "\n";
  }
}

TEST_F(CliImportLog, Lake227TransectsGiveTheLakesFiveMetreIsobath) {
  writeLake227Log(dir_ / "lake227_log.csv");
  auto r = run("lake_import", "import-log lake227_log.csv --level 5 --filter-window 1 -o lake");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = json(r);
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32615");
  const std::string origin = std::to_string(report.at("origin").at("x").get<double>()) + "," +
                             std::to_string(report.at("origin").at("y").get<double>());
  r = run("lake_contour", "contour lake -o lake_5m.gpkg");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(json(r).at("methods").at("edgels").at("edgels").get<int>(), 30);
  // The reference: the TIN of the same soundings, in the same frame, and its 5 m isobath.
  r = run("lake_tin", "import " + shellQuote((dataDir() / "ela_lake227" / "227_LA.csv").string()) +
                          " --s-srs EPSG:4326 --z-positive up --max-edge-m 60 --origin " + origin + " -o lake.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("lake_compare", "contour-compare lake_5m.gpkg --truth lake.afmtin --level 5 --zone lake");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto c = json(r);
  // Measured: p95 5.2 m from the TIN's isobath, 88 % of it found.
  EXPECT_LT(c.at("recon_to_truth").at("p95_m").get<double>(), 10);
  EXPECT_GT(c.at("completeness").get<double>(), 0.75);
  EXPECT_GT(c.at("correctness").get<double>(), 0.85);
  // The survey drawn under the imported run: a TIN in the run's CRS, whatever its origin (this
  // one keeps afm import's own, the centre of all the soundings).
  r = run("lake_tin_own", "import " + shellQuote((dataDir() / "ela_lake227" / "227_LA.csv").string()) +
                              " --s-srs EPSG:4326 --z-positive up --max-edge-m 60 -o lake_own.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(json(r).at("origin").at("x").get<double>(), report.at("origin").at("x").get<double>());
  r = run("lake_plot", "plot lake --truth lake_own.afmtin --kind track -o lake.png");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(json(r).at("isobaths").at("main").get<int>(), 0);
}

}  // namespace
}  // namespace afm::test
