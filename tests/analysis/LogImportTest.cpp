// importVehicleLog and runVehicleLog: a log over a plane whose isobaths are known lines gives a
// run directory whose mapped contour lies on them; the bundled Lake 227 transects, imported as a
// log of positions and depths, give a 5 m isobath inside the lake; a run exported and imported
// again keeps its pings and maps; and bad options and fixes are refused with nothing written.
#include "afm/analysis/LogImport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "TestSupport.hpp"
#include "afm/analysis/RunNavCorrection.hpp"
#include "afm/analysis/RunProducts.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/mission/Mission.hpp"

namespace afm::analysis {
namespace {
namespace fs = std::filesystem;
using test::messageOf;
using test::ScratchDir;
using test::writeFile;

//! A vehicle running east at 1 m/s along north = 15 at 1.5 m depth, 5 pings a second, over a
//! plane whose depth is 4 + 0.01·east: the 7 m isobath is the line east = 300. Time starts at
//! 1000 s (a vehicle's clock), every tenth ping has no return.
std::string planeLog(int seconds = 400) {
  std::ostringstream s;
  s << "t,north,east,heading_deg,speed_mps,depth_m,altitude_m,extra\n";
  for (int i = 0; i <= seconds * 5; ++i) {
    const double t = 1000 + i * 0.2, east = i * 0.2;
    const double bottom = 4 + 0.01 * east;
    s << t << ",15," << east << ",90,1,1.5,";
    if (i % 10 != 9) s << bottom - 1.5;
    s << ",x\n";
  }
  return s.str();
}

TEST(LogImport, FilterIsTheMovingWindowOfTheReturns) {
  io::VehicleLog log;
  for (double alt : {1.0, std::nan(""), 3.0, 5.0, 7.0}) log.rows.push_back({0, 0, 0, 0, 1, 1.0, alt, std::nan(""), 0});
  log.rows.insert(log.rows.begin(), io::VehicleLogRow{0, 0, 0, 0, 1, 1.0, std::nan(""), std::nan(""), 0});
  const auto f = filteredBottomDepths(log, 2);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_TRUE(std::isnan(f[0]));  // before any return
  EXPECT_DOUBLE_EQ(f[1], 2.0);    // depth 1 + altitude 1
  EXPECT_DOUBLE_EQ(f[2], 2.0);    // no return: the filter holds
  EXPECT_DOUBLE_EQ(f[3], 3.0);    // (2 + 4) / 2
  EXPECT_DOUBLE_EQ(f[4], 5.0);    // (4 + 6) / 2
  EXPECT_DOUBLE_EQ(f[5], 7.0);    // (6 + 8) / 2
  EXPECT_EQ(messageOf([&] { (void)filteredBottomDepths(log, 0); }),
            "filter_window is 0, but should be a whole number of at least 1");
}

TEST(LogImport, PlaneLogMapsItsKnownIsobath) {
  ScratchDir dir;
  writeFile(dir / "plane.csv", planeLog());
  LogImportOptions o;
  o.levelM = 7;
  o.filterWindow = 1;  // the bottom depth as pinged: the crossing lies exactly on the isobath
  const auto report = importVehicleLog(dir / "plane.csv", dir / "run", o);
  EXPECT_EQ(report.at("rows"), 2001);
  EXPECT_EQ(report.at("returns"), 2001 - 200);
  EXPECT_DOUBLE_EQ(report.at("duration_s").get<double>(), 400);
  EXPECT_DOUBLE_EQ(report.at("time_offset_s").get<double>(), 1000);
  // The zone is the track's bounding box in whole 10 m cells.
  EXPECT_DOUBLE_EQ(report.at("zone").at("south_m").get<double>(), 10);
  EXPECT_DOUBLE_EQ(report.at("zone").at("north_m").get<double>(), 20);
  EXPECT_DOUBLE_EQ(report.at("zone").at("west_m").get<double>(), 0);
  EXPECT_DOUBLE_EQ(report.at("zone").at("east_m").get<double>(), 400);
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"plane.csv", "run"}));

  const io::RunDirectory run = io::openRunDirectory(dir / "run");
  EXPECT_TRUE(run.isImportedLog());
  EXPECT_EQ(run.featureLevelM(), 7.0);
  EXPECT_TRUE(run.frame.crs.empty());
  // The mission script is one afm reads (correct-nav rebuilds the maps from it).
  const mission::Mission m = mission::loadMission(run.file("mission.msn"));
  ASSERT_EQ(m.behaviors.size(), 2u);
  EXPECT_EQ(m.behaviors[1].type, "trench_finder");
  EXPECT_DOUBLE_EQ(m.behaviors[1].number("detect_thresh"), 7);
  EXPECT_DOUBLE_EQ(m.behaviors[1].number("east_lim"), 400);
  const auto zone = runZone(run);
  ASSERT_TRUE(zone);
  EXPECT_DOUBLE_EQ(zone->east, 400);

  // One edgel, on the isobath, at the time the vehicle crossed it.
  const RunContour c = reconstructRunContour(run, {});
  EXPECT_EQ(c.edgels, 1u);
  EXPECT_EQ(c.isolatedEdgels, 1u);
  const auto edgels = findEdgels(validPings(run), 7, 30);
  ASSERT_EQ(edgels.size(), 1u);
  EXPECT_NEAR(edgels[0].east, 300, 1e-6);
  EXPECT_NEAR(edgels[0].north, 15, 1e-9);
  EXPECT_NEAR(edgels[0].t, 300, 1e-6);
  // The feature cells: those the ±2 cm dead band about 7 m reaches (east 298 to 302 m), in row 0.
  std::vector<int> cols;
  for (const auto& cell : run.cells()) {
    if (cell.featureCount == 0) continue;
    EXPECT_EQ(cell.row, 0);
    cols.push_back(cell.col);
  }
  EXPECT_EQ(cols, (std::vector<int>{29, 30}));
  EXPECT_EQ(run.summary.at("mapping").at("cells_visited"), 40);
  // No truth: the true columns are empty, and what needs the truth says so.
  const auto track = run.track();
  EXPECT_TRUE(std::isnan(track.numbers("north")[0]));
  EXPECT_DOUBLE_EQ(track.numbers("compass_deg")[0], 90);
  EXPECT_DOUBLE_EQ(track.numbers("speed_log_mps")[0], 1);
  EXPECT_EQ(messageOf([&] { requireSimulatedRun(run, "afm metrics", "do this"); }),
            "the run " + run.dir.string() +
                " was imported from a vehicle log (afm import-log) and has no truth (true track, terrain), which afm "
                "metrics needs; do this");
}

TEST(LogImport, DefaultFilterLagsAsTheSimulatorsDoes) {
  ScratchDir dir;
  writeFile(dir / "plane.csv", planeLog());
  LogImportOptions o;
  o.levelM = 7;
  importVehicleLog(dir / "plane.csv", dir / "run", o);
  const auto pings = io::openRunDirectory(dir / "run").pings();
  // Ping 1000 (east 200 m): the mean of the last five returns, pings 995–998 and 1000 (999 has none).
  const double want = 4 + 0.01 * (199.0 + 199.2 + 199.4 + 199.6 + 200.0) / 5;
  EXPECT_NEAR(pings.numbers("filtered_depth_m")[1000], want, 5e-4);
  EXPECT_EQ(pings.text("status")[999], "no_return");
  EXPECT_EQ(pings.text("status")[1000], "valid");
}

TEST(LogImport, ExportedRunImportsBackToTheSameMaps) {
  ScratchDir dir;
  writeFile(dir / "plane.csv", planeLog());
  LogImportOptions o;
  o.levelM = 7;
  o.cellM = 5;
  o.zone = Zone{0, 30, -10, 420};
  importVehicleLog(dir / "plane.csv", dir / "a", o);
  const auto a = io::openRunDirectory(dir / "a");
  exportVehicleLog(a, dir / "a.csv", {});
  importVehicleLog(dir / "a.csv", dir / "b", o);
  // The same cells, visits and feature samples; depths as the files keep them (to the millimetre).
  const auto ca = a.cells(), cb = io::openRunDirectory(dir / "b").cells();
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t i = 0; i < ca.size(); ++i) {
    EXPECT_EQ(ca[i].row, cb[i].row);
    EXPECT_EQ(ca[i].col, cb[i].col);
    EXPECT_EQ(ca[i].visits, cb[i].visits);
    EXPECT_EQ(ca[i].featureCount, cb[i].featureCount);
    EXPECT_NEAR(ca[i].meanDepthM, cb[i].meanDepthM, 1.5e-3);
  }
  EXPECT_EQ(readFile(dir / "a" / "pings.csv"), readFile(dir / "b" / "pings.csv"));
  EXPECT_EQ(readFile(dir / "a" / "hits.csv"), readFile(dir / "b" / "hits.csv"));
}

//! planeLog's vehicle in water whose surface stands 0.5 + (t − 1000)/400 m above the chart
//! datum: each altitude is the datum's depth plus that height, less the vehicle's depth.
std::string tidalPlaneLog() {
  std::ostringstream s;
  s << "t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n";
  for (int i = 0; i <= 2000; ++i) {
    const double t = 1000 + i * 0.2, east = i * 0.2;
    const double height = 0.5 + (t - 1000) / 400;
    s << t << ",15," << east << ",90,1,1.5," << 4 + 0.01 * east + height - 1.5 << "\n";
  }
  return s.str();
}

TEST(LogImport, ATideFileReducesEveryDepthToTheChartDatum) {
  ScratchDir dir;
  writeFile(dir / "tidal.csv", tidalPlaneLog());
  // Heights every 210 s, on the log's clock, with a gauge's own column beside them.
  writeFile(dir / "tide.csv", "t,height_m,gauge\n990,0.475,a\n1200,1,a\n1410,1.525,a\n");
  LogImportOptions o;
  o.levelM = 7;
  o.filterWindow = 1;
  // As observed, the water's height moves the 7 m line to east 200 m (4 + 0.01 e + 0.5 + e/400 = 7).
  importVehicleLog(dir / "tidal.csv", dir / "observed", o);
  const auto observed = findEdgels(validPings(io::openRunDirectory(dir / "observed")), 7, 30);
  ASSERT_EQ(observed.size(), 1u);
  EXPECT_NEAR(observed[0].east, 200, 1e-6);
  // Reduced to the datum, it is the datum's 7 m line, east 300 m.
  o.tidePath = dir / "tide.csv";
  const auto report = importVehicleLog(dir / "tidal.csv", dir / "reduced", o);
  EXPECT_EQ(report.at("tide").at("rows"), 3);
  EXPECT_DOUBLE_EQ(report.at("tide").at("height_min_m").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(report.at("tide").at("height_max_m").get<double>(), 1.5);
  const auto run = io::openRunDirectory(dir / "reduced");
  const auto edgels = findEdgels(validPings(run), 7, 30);
  ASSERT_EQ(edgels.size(), 1u);
  EXPECT_NEAR(edgels[0].east, 300, 1e-6);
  EXPECT_EQ(run.summary.at("imported").at("tide"), (dir / "tide.csv").string());
  EXPECT_TRUE(io::openRunDirectory(dir / "observed").summary.at("imported").at("tide").is_null());
  // Ping 1000 (t = 1200 s, east 200 m, height 1 m): the vehicle 0.5 m and the bottom 6 m below
  // the datum; the depth sensor's reading stays as logged in track.csv, and so does the altitude.
  const auto pings = run.pings();
  EXPECT_NEAR(pings.numbers("depth")[1000], 0.5, 1e-9);
  EXPECT_NEAR(pings.numbers("bottom_depth_m")[1000], 6, 5e-4);
  EXPECT_NEAR(pings.numbers("filtered_depth_m")[1000], 6, 5e-4);
  const auto track = run.track();
  EXPECT_DOUBLE_EQ(track.numbers("depth_sensor_m")[1000], 1.5);
  EXPECT_NEAR(track.numbers("altitude_m")[1000], 5.5, 1e-9);
  EXPECT_NEAR(track.numbers("bottom_depth_m")[1000], 6, 5e-4);
  // The feature cells are the datum's: east 298 to 302 m, as PlaneLogMapsItsKnownIsobath's.
  std::vector<int> cols;
  for (const auto& cell : run.cells()) {
    if (cell.featureCount > 0) cols.push_back(cell.col);
  }
  EXPECT_EQ(cols, (std::vector<int>{29, 30}));
  // Exported, the log is reduced already: imported without a tide file, the same depths (to
  // the millimetre the files keep) and the same feature cells.
  exportVehicleLog(run, dir / "reduced.csv", {});
  LogImportOptions again = o;
  again.tidePath.reset();
  importVehicleLog(dir / "reduced.csv", dir / "again", again);
  const auto back = io::openRunDirectory(dir / "again");
  const auto& b0 = pings.numbers("bottom_depth_m");
  const auto backPings = back.pings();
  const auto& b1 = backPings.numbers("bottom_depth_m");
  ASSERT_EQ(b0.size(), b1.size());
  for (std::size_t i = 0; i < b0.size(); ++i) EXPECT_NEAR(b0[i], b1[i], 1.5e-3) << i;
  std::vector<int> backCols;
  for (const auto& cell : back.cells()) {
    if (cell.featureCount > 0) backCols.push_back(cell.col);
  }
  EXPECT_EQ(backCols, cols);
}

TEST(LogImport, TheVehiclesOwnFilteredDepthIsReducedByTheTideToo) {
  ScratchDir dir;
  std::string log = "t,north,east,heading_deg,speed_mps,depth_m,altitude_m,filtered_depth_m\n";
  log += "0,0,0,90,1,1,5,6.5\n10,0,10,90,1,1,5,6.4\n";
  writeFile(dir / "own.csv", log);
  writeFile(dir / "tide.csv", "t,height_m\n0,2\n10,3\n");
  LogImportOptions o;
  o.levelM = 5;
  o.tidePath = dir / "tide.csv";
  importVehicleLog(dir / "own.csv", dir / "run", o);
  const auto pings = io::openRunDirectory(dir / "run").pings();
  EXPECT_NEAR(pings.numbers("filtered_depth_m")[0], 4.5, 5e-4);
  EXPECT_NEAR(pings.numbers("filtered_depth_m")[1], 3.4, 5e-4);
  EXPECT_NEAR(pings.numbers("bottom_depth_m")[1], 3, 5e-4);
}

TEST(LogImport, ProjectedLogLandsWhereItsLocalTwinDoes) {
  ScratchDir dir;
  // The plane log in UTM 19N coordinates about the basin's origin, and as north,east with that
  // CRS and origin: the same run.
  const std::string local = planeLog(60);
  std::istringstream in(local);
  std::ostringstream xy;
  std::string line;
  std::getline(in, line);
  xy << "t,y,x,heading_deg,speed_mps,depth_m,altitude_m,extra\n";
  xy.precision(12);
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string t, n, e, rest;
    std::getline(f, t, ',');
    std::getline(f, n, ',');
    std::getline(f, e, ',');
    std::getline(f, rest);
    xy << t << "," << 4690400 + std::stod(n) << "," << 327600 + std::stod(e) << "," << rest << "\n";
  }
  writeFile(dir / "local.csv", local);
  writeFile(dir / "xy.csv", xy.str());
  LogImportOptions o;
  o.levelM = 7;
  o.crs = "EPSG:32619";
  o.origin = std::make_pair(327600.0, 4690400.0);
  importVehicleLog(dir / "local.csv", dir / "local", o);
  const auto report = importVehicleLog(dir / "xy.csv", dir / "xy", o);
  EXPECT_EQ(report.at("positions"), "x,y");
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32619");
  EXPECT_EQ(report.at("origin").at("source"), afm::option("origin"));  // spelt --origin by afm import-log
  EXPECT_EQ(readFile(dir / "local" / "pings.csv"), readFile(dir / "xy" / "pings.csv"));
  EXPECT_EQ(readFile(dir / "local" / "cells.csv"), readFile(dir / "xy" / "cells.csv"));
  // A run without a CRS has no longitudes and latitudes to export.
  writeFile(dir / "plain.csv", local);
  LogImportOptions plain;
  plain.levelM = 7;
  importVehicleLog(dir / "plain.csv", dir / "plain", plain);
  LogExportOptions ll;
  ll.position = io::LogPosition::Geographic;
  EXPECT_EQ(messageOf([&] { (void)runVehicleLog(io::openRunDirectory(dir / "plain"), ll); }),
            "the run " + (dir / "plain").string() +
                " has no CRS, so its positions cannot be given as longitude and latitude; export them as north,east");
}

//! A vehicle's log of 2000 s that dives at 20° nose down over its first quarter, levelling out
//! over 50 s, at 1.2 m/s along the hull: north, a turn of 90° half-way, then east, its compass
//! reading 0.8° low. The logged position is its own navigator's, dead-reckoned over the
//! horizontal; the fixes, at launch, half-way and at the end, lie on the truth. With `pitch`
//! the log carries the attitude sensor's pitch.
void writeDivingLog(const fs::path& log, const fs::path& fixes, bool pitch) {
  constexpr double kDeg = std::numbers::pi / 180;
  constexpr int kN = 2000;
  const auto headingAt = [](double t) { return std::clamp(t - kN / 2.0, 0.0, 100.0) * 0.9 * kDeg; };
  const auto pitchAt = [](double t) { return -20 * kDeg * std::clamp((kN / 4.0 - t) / 50.0, 0.0, 1.0); };
  std::ofstream o(log), f(fixes);
  o.precision(10);
  f.precision(10);
  o << "t,north,east,heading_deg,speed_mps,depth_m,altitude_m" << (pitch ? ",pitch_deg" : "") << "\n";
  f << "t,north,east,sigma_m\n";
  double tn = 0, te = 0, nn = 0, ne = 0;
  for (int i = 0; i <= kN; ++i) {
    double compass = headingAt(i) / kDeg - 0.8;
    if (compass < 0) compass += 360;
    o << i << "," << nn << "," << ne << "," << compass << ",1.2,1.5,5";
    if (pitch) o << "," << pitchAt(i) / kDeg;
    o << "\n";
    if (i == 0 || i == kN / 2 || i == kN) f << i << "," << tn << "," << te << ",0.5\n";
    for (int k = 0; k < 20; ++k) {  // both advance by one second, every 0.05 s
      const double h = headingAt(i + (k + 0.5) * 0.05), u = 1.2 * std::cos(pitchAt(i + (k + 0.5) * 0.05)) * 0.05;
      tn += u * std::cos(h);
      te += u * std::sin(h);
      nn += u * std::cos(h - 0.8 * kDeg);
      ne += u * std::sin(h - 0.8 * kDeg);
    }
  }
}

TEST(LogImport, ALoggedPitchReachesCorrectNavAsTheNavigatorUsedIt) {
  ScratchDir dir;
  LogImportOptions o;
  o.levelM = 7;
  RunCorrectionOptions c;
  c.ties = false;
  c.params = {"heading", "scale"};
  // The pitch logged: the re-integrated log follows the vehicle's navigator over the dive,
  // and the fixes give the compass's 0.8° with no speed scale.
  writeDivingLog(dir / "dive.csv", dir / "fixes.csv", true);
  o.fixesPath = dir / "fixes.csv";
  importVehicleLog(dir / "dive.csv", dir / "run", o);
  const auto r = correctRunNavigation(io::openRunDirectory(dir / "run"), dir / "out", c);
  EXPECT_NEAR(r.at("theta").at("heading_bias_deg").get<double>(), 0.8, 2e-3);
  EXPECT_NEAR(r.at("theta").at("speed_scale").get<double>(), 0.0, 2e-4);
  EXPECT_LT(r.at("residuals").at("after").at("fix_rms_m").get<double>(), 0.1);
  // Without the column the log is re-integrated as level: 6 % too far over the dive, which
  // no heading bias and scale put back on the fixes.
  writeDivingLog(dir / "level.csv", dir / "fixes.csv", false);
  importVehicleLog(dir / "level.csv", dir / "level", o);
  const auto l = correctRunNavigation(io::openRunDirectory(dir / "level"), dir / "level_out", c);
  EXPECT_GT(l.at("residuals").at("after").at("fix_rms_m").get<double>(), 1.0);
}

//! The Lake 227 soundings (latitude, longitude, negative depth) as a boat's log: one sounding a
//! ping, at 1 m/s along the transects, at the surface, the depth as the altitude. The first six
//! points, 3.6 km from the lake, are left out.
void writeLake227Log(const fs::path& out) {
  std::ifstream in(test::dataDir() / "ela_lake227" / "227_LA.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::array<double, 3>> p;
  while (std::getline(in, line)) {
    std::array<double, 3> v{};
    std::istringstream s(line);
    char comma = 0;
    s >> v[0] >> comma >> v[1] >> comma >> v[2];
    p.push_back(v);
  }
  std::ofstream o(out);
  o.precision(10);
  o << "lat,lon,t,heading_deg,speed_mps,depth_m,altitude_m\n";
  double t = 0;
  constexpr double kM = 111320.0;  // metres per degree of latitude, near enough for a heading
  for (std::size_t i = 6; i < p.size(); ++i) {
    if (i > 6) {
      const double dn = (p[i][0] - p[i - 1][0]) * kM;
      const double de = (p[i][1] - p[i - 1][1]) * kM * std::cos(p[i][0] * std::numbers::pi / 180);
      t += std::max(0.1, std::hypot(dn, de));
    }
    const std::size_t j = std::min(i + 1, p.size() - 1), k = j == i ? i - 1 : i;
    const double dn = p[j][0] - p[k][0], de = (p[j][1] - p[k][1]) * std::cos(p[i][0] * std::numbers::pi / 180);
    double h = std::atan2(de, dn) * 180 / std::numbers::pi;
    if (h < 0) h += 360;
    o << p[i][0] << "," << p[i][1] << "," << t << "," << h << ",1,0," << -p[i][2] << "\n";
  }
}

TEST(LogImport, Lake227TransectsGiveAFiveMetreIsobathInsideTheLake) {
  ScratchDir dir;
  writeLake227Log(dir / "lake227.csv");
  LogImportOptions o;
  o.levelM = 5;
  o.filterWindow = 1;  // an echo sounder's soundings, already reduced
  const auto report = importVehicleLog(dir / "lake227.csv", dir / "run", o);
  EXPECT_EQ(report.at("rows"), 1033);
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32615");  // UTM 15N, as afm import picks for these soundings
  const io::RunDirectory run = io::openRunDirectory(dir / "run");
  const RunContour c = reconstructRunContour(run, {});
  ASSERT_FALSE(c.edgelLines.empty());
  double longest = 0, total = 0;
  for (const auto& l : c.edgelLines) {
    longest = std::max(longest, l.lengthM);
    total += l.lengthM;
  }
  // The lake is 263 × 251 m; its 5 m isobath, from the TIN of the same soundings, is 734 m long
  // (afm contour): the transects cross it often enough to draw most of it (605 m here).
  EXPECT_GT(longest, 150);
  EXPECT_GT(total, 400);
  EXPECT_LT(total, 900);
  const auto zone = runZone(run);
  ASSERT_TRUE(zone);
  EXPECT_LT(zone->north - zone->south, 300);
  EXPECT_LT(zone->east - zone->west, 300);
  for (const auto& l : c.edgelLines) {
    for (const auto& pt : l.points) {
      EXPECT_GE(pt.north, zone->south);
      EXPECT_LE(pt.north, zone->north);
      EXPECT_GE(pt.east, zone->west);
      EXPECT_LE(pt.east, zone->east);
    }
  }
  EXPECT_GT(run.summary.at("mapping").at("feature_cells").get<int>(), 10);
}

class LogImportErrors : public ::testing::Test {
 protected:
  void SetUp() override { writeFile(dir_ / "plane.csv", planeLog(20)); }
  std::string error(const LogImportOptions& o, const std::string& log = "plane.csv") {
    const std::string m = messageOf([&] { importVehicleLog(dir_ / log, dir_ / "out", o); });
    EXPECT_FALSE(fs::exists(dir_ / "out")) << m;
    std::string s = m;
    const std::string prefix = dir_.path().string() + "/";
    for (auto at = s.find(prefix); at != std::string::npos; at = s.find(prefix)) s.erase(at, prefix.size());
    return s;
  }
  LogImportOptions level7() {
    LogImportOptions o;
    o.levelM = 7;
    return o;
  }
  ScratchDir dir_;
};

TEST_F(LogImportErrors, Options) {
  EXPECT_EQ(error({}), "level is required: the depth of the feature to map (m)");
  auto o = level7();
  o.zone = Zone{10, 5, 0, 100};
  EXPECT_EQ(error(o),
            "zone is north 5, south 10, east 100, west 0: north should be greater than south and east "
            "greater than west");
  o = level7();
  o.targetCrs = "EPSG:32619";
  EXPECT_EQ(error(o),
            "target_srs applies to a log of lon,lat or x,y positions; a north,east log is in its own local "
            "frame: give that frame's projected CRS with crs");
  o = level7();
  o.crs = "EPSG:4326";
  EXPECT_EQ(error(o),
            "crs 'EPSG:4326' is not a projected CRS; the north,east of a log are metres in a projected "
            "CRS, e.g. a UTM zone such as EPSG:32615");
  writeFile(dir_ / "xy.csv", "t,x,y,heading_deg,speed_mps,depth_m,altitude_m\n0,327600,4690400,0,1,0,2\n");
  EXPECT_EQ(error(level7(), "xy.csv"),
            "the log gives x,y positions, whose CRS afm cannot guess; give it with crs (for example crs "
            "EPSG:32615)");
  fs::create_directories(dir_ / "out");
  writeFile(dir_ / "out" / "keep.txt", "mine");
  EXPECT_EQ(messageOf([&] { importVehicleLog(dir_ / "plane.csv", dir_ / "out", level7()); }),
            "'" + (dir_ / "out").string() +
                "' exists and is not an afm run directory; give a new path, or remove it "
                "first");
  EXPECT_EQ(readFile(dir_ / "out" / "keep.txt"), "mine");
  fs::remove_all(dir_ / "out");
}

TEST_F(LogImportErrors, AZoneOfTooManyMapCells) {
  // One stray position 100 000 km out makes the track's bounding box, the default zone, far
  // too large a grid: refused before the maps are allocated, naming the position and its time.
  std::string log = planeLog(20);
  log.insert(log.find("1000.2,"), "1000.1,1e8,1e8,90,1,1.5,2,x\n");
  writeFile(dir_ / "stray.csv", log);
  EXPECT_EQ(error(level7(), "stray.csv"),
            "the map grid would have too many cells: the track's bounding box (north 10 to 1e+08 m, east 0 to 1e+08 "
            "m) at a cell size of 10 m would be 9999999 rows by 10000000 columns, 99999990000000 cells, more than the "
            "limit of 10000000; give the area to map with zone (the position farthest from the track's median, "
            "north 1e+08 m and east 1e+08 m, is logged at t = 1000.1 s), or a cell_size_m of at least 32000 m");
  auto o = level7();
  o.zone = Zone{-1e5, 1e5, -1e5, 1e5};
  EXPECT_EQ(error(o),
            "the map grid would have too many cells: the zone (north -1e+05 to 1e+05 m, east -1e+05 to 1e+05 m) at a "
            "cell size of 10 m would be 20000 rows by 20000 columns, 400000000 cells, more than the limit of "
            "10000000; give a smaller zone, or a cell_size_m of at least 64 m");
}

TEST_F(LogImportErrors, Fixes) {
  auto o = level7();
  o.fixesPath = dir_ / "fixes.csv";
  writeFile(dir_ / "fixes.csv", "t,north,east,sigma_m\n1000,15,0,2\n1030,15,30,2\n");
  EXPECT_EQ(error(o),
            "fixes.csv:3: the fix at 1030 s lies outside the log's time span 1000–1020 s by more than its "
            "logging interval of 0.2 s; give fixes within it, on the log's clock");
  writeFile(dir_ / "fixes.csv", "t,north,east,sigma_m\n1000,15,0,2\n1010,15\n");
  EXPECT_EQ(error(o), "fixes.csv:3: 2 fields, but the header names 4");
  writeFile(dir_ / "fixes.csv", "t,north,east,sigma_m\n1000,15,0,0\n");
  EXPECT_EQ(error(o), "fixes.csv:2: sigma_m is 0, but should be greater than 0 (the fix's 1σ, m)");
  writeFile(dir_ / "fixes.csv", "t,lon,lat,sigma_m\n1000,15,0,2\n");
  EXPECT_EQ(error(o),
            "fixes.csv:1: the header has no column 'north'; a fixes file needs t, north, east and sigma_m, and may "
            "give kind (docs/formats.md)");
  // A good fixes file: on the run's clock, in its frame, with the navigated position before it.
  writeFile(dir_ / "fixes.csv", "t,north,east,sigma_m,kind\n1000,15.5,0.5,2,gps_launch\n1010.1,16,10,3,\n");
  importVehicleLog(dir_ / "plane.csv", dir_ / "run", o);
  const auto f = io::openRunDirectory(dir_ / "run").fixes();
  ASSERT_EQ(f.rows(), 2u);
  EXPECT_EQ(f.text("kind")[0], "gps_launch");
  EXPECT_EQ(f.text("kind")[1], "fix");
  EXPECT_EQ(f.text("status")[1], "ok");
  EXPECT_DOUBLE_EQ(f.numbers("t")[1], 10.1);
  EXPECT_DOUBLE_EQ(f.numbers("north")[1], 16);
  EXPECT_DOUBLE_EQ(f.numbers("prior_east")[1], 10.1);
  EXPECT_DOUBLE_EQ(f.numbers("sigma_m")[1], 3);
}

TEST_F(LogImportErrors, Tide) {
  auto o = level7();
  o.tidePath = dir_ / "tide.csv";
  // The log runs from t = 1000 to 1020 s.
  writeFile(dir_ / "tide.csv", "t,height_m\n1000,1\n1010,1.2\n");
  EXPECT_EQ(error(o),
            "tide.csv: its heights span t = 1000 to 1010 s, but the log plane.csv runs from t = 1000 to 1020 s; "
            "give heights over the whole log, on the log's clock");
  writeFile(dir_ / "tide.csv", "t,height\n1000,1\n1030,1.2\n");
  EXPECT_EQ(error(o),
            "tide.csv:1: the header has no column 'height_m'; a tide file needs t (s, the log's clock) and height_m "
            "(m above the chart datum) (docs/formats.md)");
  writeFile(dir_ / "tide.csv", "t,height_m\n1000,1\n1030,\n");
  EXPECT_EQ(error(o), "tide.csv:3: height_m is empty or not a finite number");
  writeFile(dir_ / "tide.csv", "t,height_m\n1000,1\n1000,1.1\n1030,1.2\n");
  EXPECT_EQ(error(o),
            "tide.csv:3: t is 1000 s, but should be later than the row before (1000 s): heights in time order, one "
            "per time");
  writeFile(dir_ / "tide.csv", "t,height_m\n1000,1\n");
  EXPECT_EQ(error(o), "tide.csv has 1 row of heights, but a tide file needs at least two, spanning the log's time");
  writeFile(dir_ / "tide.csv", "t,height_m\n1000,1\n1030,x\n");
  EXPECT_EQ(error(o), "tide.csv:3: column 'height_m' is 'x', which is not a number");
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(LogImportErrors, AFixWithinOneLoggingIntervalOfTheEndIsTakenThereWithItsSigmaGrown) {
  // The log runs 1000–1020 s every 0.2 s at 1 m/s: a recovery fix 0.15 s after its last row
  // is taken at that row, 0.15 m of travel added to its 1σ; 0.25 s after it is refused.
  auto o = level7();
  o.fixesPath = dir_ / "fixes.csv";
  writeFile(dir_ / "fixes.csv", "t,north,east,sigma_m\n1000,15,0,2\n1020.15,15,20.15,0.2\n");
  importVehicleLog(dir_ / "plane.csv", dir_ / "run", o);
  const auto f = io::openRunDirectory(dir_ / "run").fixes();
  ASSERT_EQ(f.rows(), 2u);
  EXPECT_NEAR(f.numbers("t")[1], 20, 1e-9);
  EXPECT_NEAR(f.numbers("sigma_m")[1], 0.25, 1e-3);
  fs::remove_all(dir_ / "run");
  writeFile(dir_ / "fixes.csv", "t,north,east,sigma_m\n1000,15,0,2\n1020.25,15,20.25,0.2\n");
  EXPECT_EQ(error(o),
            "fixes.csv:3: the fix at 1020.25 s lies outside the log's time span 1000–1020 s by more than its "
            "logging interval of 0.2 s; give fixes within it, on the log's clock");
}

TEST_F(LogImportErrors, ARunsOwnFixesFileIsReadItsTextColumnsIgnoredAndRowsNotOkLeftOut) {
  auto o = level7();
  o.fixesPath = dir_ / "fixes.csv";
  writeFile(dir_ / "fixes.csv",
            "t,kind,status,north,east,note,sigma_m\n1000,gps_launch,ok,15,0,at the pier,3\n1005,lbl,rejected,15,"
            "5,,4\n1010,gps_surface,ok,15,10,,3\n");
  importVehicleLog(dir_ / "plane.csv", dir_ / "run", o);
  const auto f = io::openRunDirectory(dir_ / "run").fixes();
  ASSERT_EQ(f.rows(), 2u);
  EXPECT_EQ(f.text("kind")[1], "gps_surface");
  EXPECT_DOUBLE_EQ(f.numbers("t")[1], 10);
}

}  // namespace
}  // namespace afm::analysis
