// afm contour on a run directory, afm contour-compare and afm export-vector as a user runs them:
// outputs opened with GDAL (CRS, layers, a known point at origin + local), reports, exit codes,
// and one-line errors that leave no output behind.
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {

namespace fs = std::filesystem;

struct DsCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
using Dataset = std::unique_ptr<GDALDataset, DsCloser>;

Dataset openVector(const fs::path& path) {
  GDALAllRegister();
  return Dataset(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
}

//! The EPSG code GDAL identifies for a layer's CRS, or "" when it has none.
std::string epsgOf(OGRLayer* layer) {
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  if (srs == nullptr) return "";
  OGRSpatialReference s(*srs);
  s.AutoIdentifyEPSG();
  const char* code = s.GetAuthorityCode(nullptr);
  return code == nullptr ? "" : code;
}

//! A CSV file as rows of fields (header first).
std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::size_t start = 0;
    while (true) {
      const auto c = line.find(',', start);
      f.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
      if (c == std::string::npos) break;
      start = c + 1;
    }
    rows.push_back(f);
  }
  return rows;
}

std::size_t col(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class CliVector : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-vector");
    auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    // trench_finder for 25 minutes: maps, and the 7 m isobath crossed a few times.
    r = runAfm(dir_, "sim",
               "simulate " + shellQuote((dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string()) +
                   " --terrain basin.afmtin -o run_tf --set mission_timer.time=1500",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    // A lawnmower without maps or a feature level.
    writeText(dir_ / "lm.msn",
              "P_state: one\nsensor: real_x(m) 600\nsensor: real_y(m) 1000\nsensor: real_u(m/s) 1.4\n"
              "behavior: mission_timer 1\nb_arg: time(s) 1500\n"
              "behavior: lawnmower 2\nb_arg: north_lim(m) 800\nb_arg: south_lim(m) 500\nb_arg: east_lim(m) 1300\n"
              "b_arg: west_lim(m) 900\nb_arg: lane_spacing(m) 10\n"
              "behavior: setpoint 3\nb_arg: depth(m) 1.5\nb_arg: speed(m/s) 1.2\n");
    r = runAfm(dir_, "simlm", "simulate lm.msn --terrain basin.afmtin -o run_lm", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto summary = nlohmann::json::parse(slurp(dir_ / "run_tf" / "summary.json"));
    originX_ = summary["frame"]["origin"]["x"].get<double>();
    originY_ = summary["frame"]["origin"]["y"].get<double>();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  //! The first crossing of `level` between consecutive valid pings of a run, in map coordinates,
  //! computed here from pings.csv.
  static std::array<double, 2> firstEdgel(const std::string& run, double level) {
    const auto rows = readCsv(dir_ / run / "pings.csv");
    const auto& h = rows.at(0);
    const auto cn = col(h, "nav_north"), ce = col(h, "nav_east"), cd = col(h, "filtered_depth_m"),
               cs = col(h, "status");
    bool have = false;
    double pn = 0, pe = 0, pd = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i][cs] != "valid" || rows[i][cd].empty()) continue;
      const double n = std::stod(rows[i][cn]), e = std::stod(rows[i][ce]), d = std::stod(rows[i][cd]);
      if (have && ((pd >= level) != (d >= level))) {
        const double f = (level - pd) / (d - pd);
        return {originX_ + pe + f * (e - pe), originY_ + pn + f * (n - pn)};
      }
      have = true;
      pn = n;
      pe = e;
      pd = d;
    }
    ADD_FAILURE() << "no crossing of " << level << " in " << run;
    return {0, 0};
  }

  //! Runs a failing command and checks: the exit code, one line on stderr, no output left.
  static void expectError(const std::string& tag, const std::string& args, int code, const std::string& output,
                          const std::string& expectedLine = "") {
    const auto r = runAfm(dir_, tag, args, dir_);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    ASSERT_EQ(r.errLines().size(), 1U) << r.err;
    if (!expectedLine.empty()) {
      EXPECT_EQ(r.errLines()[0], expectedLine);
    }
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (!output.empty()) {
      EXPECT_FALSE(fs::exists(dir_ / output)) << output;
    }
    for (const auto& f : filesIn(dir_)) EXPECT_EQ(f.find(".afmtmp-"), std::string::npos) << f;
  }

  static fs::path dir_;
  static double originX_, originY_;
};
fs::path CliVector::dir_;
double CliVector::originX_ = 0;
double CliVector::originY_ = 0;

TEST_F(CliVector, ContourOfARunWritesBothMethodsInMapCoordinates) {
  const auto r = runAfm(dir_, "c", "contour run_tf --method both -o c.gpkg", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["level_m"], 7.0);
  EXPECT_EQ(j["level_source"], "summary.json metrics.feature.level_m");
  EXPECT_EQ(j["max_gap_m"], 40.0);  // the tracker's chord, 4 cells of 10 m
  const auto ds = openVector(dir_ / "c.gpkg");
  ASSERT_NE(ds, nullptr);
  OGRLayer* layer = ds->GetLayerByName("isobaths");
  ASSERT_NE(layer, nullptr);
  EXPECT_EQ(epsgOf(layer), "32619");
  std::map<std::string, std::size_t> lines;
  std::size_t edgelsInLines = 0;
  const auto first = firstEdgel("run_tf", 7.0);
  bool firstFound = false;
  for (auto& f : *layer) {
    EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("level"), 7.0);
    const std::string method = f->GetFieldAsString("method");
    ++lines[method];
    const auto* line = f->GetGeometryRef()->toLineString();
    EXPECT_NEAR(f->GetFieldAsDouble("length_m"), line->get_Length(), 1e-3);
    if (method == "edgels") {
      edgelsInLines += static_cast<std::size_t>(f->GetFieldAsInteger("edgels"));
      for (const auto& p : *line) {
        firstFound = firstFound || (std::abs(p.getX() - first[0]) < 1e-6 && std::abs(p.getY() - first[1]) < 1e-6);
      }
    }
  }
  const auto& m = j["methods"];
  EXPECT_EQ(lines["edgels"], m["edgels"]["lines"].get<std::size_t>());
  EXPECT_EQ(lines["grid"], m["grid"]["lines"].get<std::size_t>());
  EXPECT_GT(lines["edgels"], 0U);
  EXPECT_GT(lines["grid"], 0U);
  EXPECT_EQ(edgelsInLines + m["edgels"]["isolated_edgels"].get<std::size_t>(),
            m["edgels"]["edgels"].get<std::size_t>());
  EXPECT_TRUE(firstFound || m["edgels"]["isolated_edgels"].get<std::size_t>() > 0)
      << "the first edgel of pings.csv is on no line";
}

TEST_F(CliVector, ContourOfARunIsByteIdenticalWhenRepeated) {
  ASSERT_EQ(runAfm(dir_, "r1", "contour run_tf --method both -o r1.geojson", dir_).code, 0);
  ASSERT_EQ(runAfm(dir_, "r2", "contour run_tf --method both -o r2.geojson", dir_).code, 0);
  EXPECT_EQ(slurp(dir_ / "r1.geojson"), slurp(dir_ / "r2.geojson"));
  // GeoPackage stamps its tables with the time of writing unless OGR_CURRENT_DATE pins it;
  // afm pins it, so a user's two runs give the same bytes too.
  ASSERT_EQ(runAfm(dir_, "g1", "contour run_tf -o g1.gpkg", dir_, "env -u OGR_CURRENT_DATE").code, 0);
  ASSERT_EQ(runAfm(dir_, "g2", "contour run_tf -o g2.gpkg", dir_, "env -u OGR_CURRENT_DATE").code, 0);
  const std::string g1 = slurp(dir_ / "g1.gpkg");
  EXPECT_EQ(g1, slurp(dir_ / "g2.gpkg"));
  EXPECT_NE(g1.find("2000-01-01T00:00:00.000Z"), std::string::npos);
}

TEST_F(CliVector, ContourOfARunWithoutMapsNeedsALevelAndTheEdgelMethod) {
  expectError("nolevel", "contour run_lm -o nl.gpkg", 2, "nl.gpkg",
              "afm contour: error: the run directory run_lm names no feature level (no metrics.feature.level_m in "
              "summary.json, no trench_finder detect_thresh in mission.msn); give one with --level, e.g. --level 7");
  expectError("nogrid", "contour run_lm --level 7 --method grid -o ng.gpkg", 2, "ng.gpkg",
              "afm contour: error: the run directory run_lm has no maps (summary.json has no 'mapping'), so --method "
              "grid cannot be used; use --method edgels, which works for any run");
  const auto r = runAfm(dir_, "lm", "contour run_lm --level 8 -o lm.geojson", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["max_gap_m"], 40.0);
  EXPECT_EQ(j["level_source"], "--level");
  EXPECT_GT(j["methods"]["edgels"]["edgels"].get<int>(), 0);
}

TEST_F(CliVector, ContourErrorsAreOneLineAndLeaveNoFile) {
  expectError("outside", "contour run_tf --level 99 -o o.gpkg", 6, "o.gpkg");
  expectError("ext", "contour run_tf -o c.shp", 2, "c.shp",
              "afm contour: error: cannot write vector file 'c.shp': the extension '.shp' is not supported; use .gpkg "
              "or .geojson");
  fs::create_directories(dir_ / "run_broken");
  for (const char* f : {"summary.json", "mission.msn", "track.csv", "fixes.csv"}) {
    fs::copy_file(dir_ / "run_tf" / f, dir_ / "run_broken" / f, fs::copy_options::overwrite_existing);
  }
  expectError("missing", "contour run_broken -o m.gpkg", 3, "m.gpkg",
              "afm contour: error: the run directory run_broken has no pings.csv; give a complete run directory "
              "written by afm simulate or afm import-log");
  expectError("missingx", "export-vector run_broken -o m.gpkg", 3, "m.gpkg");
  expectError("levels", "contour run_tf --levels 6,7 -o l.gpkg", 2, "l.gpkg");
}

TEST_F(CliVector, CompareATinContourWithItsTinIsExact) {
  ASSERT_EQ(runAfm(dir_, "t", "contour basin.afmtin --levels 6,7 -o truth.gpkg", dir_).code, 0);
  const auto r = runAfm(dir_, "cmp", "contour-compare truth.gpkg --truth basin.afmtin --level 7 --json rep.json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");  // --json FILE: the report goes to the file alone
  const auto j = nlohmann::json::parse(slurp(dir_ / "rep.json"));
  EXPECT_EQ(j["afm_version"], "0.1.0");
  EXPECT_DOUBLE_EQ(j["hausdorff_m"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["completeness"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["correctness"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["length_ratio"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["tolerance_m"].get<double>(), 5.35);
  EXPECT_EQ(j["tolerance_source"], "IHO S-44 (6th edition) order 1a THU at 7 m: 5 m + 5 % of depth");
  EXPECT_EQ(j["signed"]["shoal_violations"], 0);
  EXPECT_EQ(j["recon_to_truth"]["samples"], j["truth_to_recon"]["samples"]);
  EXPECT_TRUE(j["pass"].get<bool>());
  // A vector truth has no depths: the signed part says so.
  const auto v =
      runAfm(dir_, "cmpv", "contour-compare truth.gpkg --truth truth.gpkg --level 6 --s44-order special", dir_);
  ASSERT_EQ(v.code, 0) << v.err;
  const auto k = nlohmann::json::parse(v.out);
  EXPECT_TRUE(k["signed"].is_null());
  EXPECT_TRUE(k["signed_unavailable"].is_string());
  EXPECT_DOUBLE_EQ(k["tolerance_m"].get<double>(), 2.0);
}

TEST_F(CliVector, CompareARunReconAgainstTheTruthAndItsThresholds) {
  ASSERT_EQ(runAfm(dir_, "c2", "contour run_tf --method both -o recon.gpkg", dir_).code, 0);
  auto r = runAfm(dir_, "cmp2", "contour-compare recon.gpkg --truth basin.afmtin --method grid", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["recon"]["method"], "grid");
  EXPECT_EQ(j["level_source"], "the recon's level attribute");
  // A 25-minute mission maps a small part of the isobath: its recon lies close to the truth
  // (correctness) but covers little of it (completeness).
  EXPECT_GT(j["correctness"].get<double>(), 0.9);
  EXPECT_LT(j["completeness"].get<double>(), 0.5);
  const double p95 = std::max(j["recon_to_truth"]["p95_m"].get<double>(), j["truth_to_recon"]["p95_m"].get<double>());
  r = runAfm(dir_, "cmp3",
             "contour-compare recon.gpkg --truth basin.afmtin --min-completeness 0.9 --max-p95-m 1e6 --json f.json",
             dir_);
  EXPECT_EQ(r.code, 1) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("afm contour-compare: no: the completeness ", 0), 0U) << r.err;
  EXPECT_NE(r.errLines()[0].find("is below --min-completeness 0.9"), std::string::npos) << r.err;
  j = nlohmann::json::parse(slurp(dir_ / "f.json"));  // the report is written even when the answer is no
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_TRUE(j["thresholds"]["max_p95_m"]["pass"].get<bool>());
  EXPECT_TRUE(fs::exists(dir_ / "f.json"));
  r = runAfm(dir_, "cmp4", "contour-compare recon.gpkg --truth basin.afmtin --max-p95-m " + std::to_string(p95 / 2),
             dir_);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("exceeds --max-p95-m"), std::string::npos) << r.err;
}

TEST_F(CliVector, CompareInsideARunsZoneClipsTruthAndRecon) {
  ASSERT_EQ(runAfm(dir_, "cz0", "contour run_tf -o reconz.gpkg", dir_).code, 0);
  auto r = runAfm(dir_, "cz1", "contour-compare reconz.gpkg --truth basin.afmtin", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto whole = nlohmann::json::parse(r.out);
  EXPECT_TRUE(whole["zone"].is_null());
  r = runAfm(dir_, "cz2", "contour-compare reconz.gpkg --truth basin.afmtin --zone run_tf", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto in = nlohmann::json::parse(r.out);
  const auto& z = in["zone"];
  EXPECT_EQ(z["source"], "run_tf (mission.msn trench_finder limits)");
  EXPECT_DOUBLE_EQ(z["north_m"].get<double>(), 1600);
  EXPECT_DOUBLE_EQ(z["west_m"].get<double>(), 200);
  EXPECT_DOUBLE_EQ(z["map_bounds"]["min_x"].get<double>(), originX_ + 200);
  EXPECT_DOUBLE_EQ(z["map_bounds"]["max_y"].get<double>(), originY_ + 1600);
  // The basin's 7 m isobath lies wholly inside the appendix A zone: nothing changes.
  EXPECT_DOUBLE_EQ(z["truth_length_in_zone_m"].get<double>(), z["truth_length_m"].get<double>());
  EXPECT_EQ(in["completeness"], whole["completeness"]);
  // The same zone given as limits in the TIN's local frame.
  r = runAfm(dir_, "cz3", "contour-compare reconz.gpkg --truth basin.afmtin --zone 1600,200,2000,200", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["completeness"], in["completeness"]);
  // The western half of the zone, where the 25-minute run started: only the truth there is judged.
  r = runAfm(dir_, "cz5", "contour-compare reconz.gpkg --truth basin.afmtin --zone 1600,200,1100,200", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto west = nlohmann::json::parse(r.out);
  EXPECT_LT(west["zone"]["truth_length_in_zone_m"].get<double>(), 0.8 * z["truth_length_m"].get<double>());
  EXPECT_DOUBLE_EQ(west["truth_to_recon"]["length_m"].get<double>(),
                   west["zone"]["truth_length_in_zone_m"].get<double>());
  EXPECT_GT(west["completeness"].get<double>(), whole["completeness"].get<double>());
  // A zone the recon never reaches: nothing of the truth there is mapped.
  r = runAfm(dir_, "cz4", "contour-compare reconz.gpkg --truth basin.afmtin --zone 1500,1100,1900,1400", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto far = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(far["completeness"].get<double>(), 0.0);
  EXPECT_EQ(far["recon_to_truth"]["samples"], 0);
  expectError("zonenone", "contour-compare reconz.gpkg --truth basin.afmtin --zone 10,60,60,10 --json q.json", 2,
              "q.json",
              "afm contour-compare: error: --zone '10,60,60,10' is not a zone: give N,S,E,W with north > south and "
              "east > west (m)");
  expectError("zonedry", "contour-compare reconz.gpkg --truth basin.afmtin --zone 60,10,60,20 --json q.json", 6,
              "q.json",
              "afm contour-compare: error: the true isobath at 7 m of 'basin.afmtin' does not enter the zone N 60, S "
              "10, E 60, W 20 m; give a zone or level where it does");
  expectError("zonevec", "contour-compare reconz.gpkg --truth reconz.gpkg --zone 1600,200,2000,200", 2, "",
              "afm contour-compare: error: --zone N,S,E,W is in the local frame of a TIN, but the truth "
              "'reconz.gpkg' is a vector file; give the truth as a .afmtin, or the zone as a run directory");
}

TEST_F(CliVector, CompareReprojectsTheReconAndRejectsAMissingCrs) {
  ASSERT_EQ(runAfm(dir_, "t7", "contour basin.afmtin --levels 7 -o t7.gpkg", dir_).code, 0);
  // The same lines in longitude/latitude (KML is always WGS 84) and without any CRS (a shapefile with no .prj).
  auto src = openVector(dir_ / "t7.gpkg");
  ASSERT_NE(src, nullptr);
  OGRLayer* in = src->GetLayer(0);
  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(in->GetSpatialRef(), &wgs84));
  ASSERT_NE(ct, nullptr);
  for (const char* name : {"t7_lonlat.geojson", "t7_nocrs.shp"}) {
    const bool lonlat = std::string(name).find("lonlat") != std::string::npos;
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(lonlat ? "GeoJSON" : "ESRI Shapefile");
    Dataset out(drv->Create((dir_ / name).c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    ASSERT_NE(out, nullptr);
    OGRLayer* l = out->CreateLayer("lines", lonlat ? &wgs84 : nullptr, wkbLineString, nullptr);
    in->ResetReading();
    for (auto& f : *in) {
      OGRFeature g(l->GetLayerDefn());
      std::unique_ptr<OGRGeometry> geom(f->GetGeometryRef()->clone());
      if (lonlat) {
        ASSERT_EQ(geom->transform(ct.get()), OGRERR_NONE);
      }
      g.SetGeometry(geom.get());
      ASSERT_EQ(l->CreateFeature(&g), OGRERR_NONE);
    }
  }
  auto r = runAfm(dir_, "reproj", "contour-compare t7_lonlat.geojson --truth basin.afmtin --level 7", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["recon"]["reprojected"].get<bool>());
  EXPECT_EQ(j["recon"]["crs"]["code"], "EPSG:4326");
  EXPECT_LT(j["hausdorff_m"].get<double>(), 0.01);  // GeoJSON keeps 15 digits: far below a millimetre in degrees
  EXPECT_DOUBLE_EQ(j["completeness"].get<double>(), 1.0);
  expectError(
      "nocrs", "contour-compare t7_nocrs.shp --truth basin.afmtin --level 7 --json x.json", 5, "x.json",
      "afm contour-compare: error: 't7_nocrs.shp' carries no CRS but 'basin.afmtin' is in EPSG:32619; write both "
      "files with their CRS");
  // A site grid (an engineering CRS) cannot be transformed into UTM.
  for (const char* ext : {".shp", ".shx", ".dbf"}) {
    fs::copy_file(dir_ / (std::string("t7_nocrs") + ext), dir_ / (std::string("t7_local") + ext));
  }
  writeText(dir_ / "t7_local.prj",
            "LOCAL_CS[\"site grid\",UNIT[\"Meter\",1.0],AXIS[\"Easting\",EAST],AXIS[\"Northing\",NORTH]]");
  expectError("local", "contour-compare t7_local.shp --truth basin.afmtin --level 7 --json z.json", 5, "z.json");
  expectError(
      "nolevel", "contour-compare t7.gpkg --truth basin.afmtin --level 9.5 --json y.json", 6, "y.json",
      "afm contour-compare: error: the recon 't7.gpkg' has no line at level 9.5 m (its levels: 7); give --level "
      "one of its levels");
  expectError("outside", "contour-compare t7_nocrs.shp --truth basin.afmtin --level 99", 6, "");
  expectError("order", "contour-compare t7.gpkg --truth basin.afmtin --s44-order 3", 2, "",
              "afm contour-compare: error: --s44-order '3' is not an IHO S-44 order; give exclusive, special, 1a, 1b "
              "or 2");
}

TEST_F(CliVector, CompareSaysWhatIsWrongWithAnEmptyOrTruncatedFileOrADirectory) {
  ASSERT_EQ(runAfm(dir_, "rt", "contour run_tf -o rt.gpkg", dir_).code, 0);
  const std::string tin = slurp(dir_ / "basin.afmtin");
  writeText(dir_ / "cut.afmtin", tin.substr(0, 1000));
  expectError("cut", "contour-compare rt.gpkg --truth cut.afmtin --level 7 --json c.json", 4, "c.json",
              "afm contour-compare: error: 'cut.afmtin' is truncated: 1000 bytes of the " + std::to_string(tin.size()) +
                  " its header announces");
  writeText(dir_ / "empty.gpkg", "");
  expectError("empty", "contour-compare empty.gpkg --truth basin.afmtin --level 7 --json e.json", 4, "e.json",
              "afm contour-compare: error: 'empty.gpkg' is empty; give a vector file (.gpkg, .geojson, .shp, .kml)");
  fs::create_directories(dir_ / "adir");
  expectError("dir", "contour-compare adir --truth basin.afmtin --level 7 --json d.json", 3, "d.json",
              "afm contour-compare: error: cannot open 'adir': it is a directory; give a vector file (.gpkg, "
              ".geojson, .shp, .kml)");
}

TEST_F(CliVector, CompareRefusesAVertexThatIsNotAFiniteNumber) {
  // GDAL's text drivers read "nan" and 1e999 as coordinates; afm refuses the file, naming the
  // feature, rather than comparing with NaN distances.
  writeText(dir_ / "nan.kml",
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document>"
            "<Placemark><name>a</name><LineString><coordinates>-70.9,42.3 nan,nan -70.8,42.3</coordinates>"
            "</LineString></Placemark></Document></kml>\n");
  writeText(dir_ / "inf.geojson",
            "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"properties\":{\"level\":7},"
            "\"geometry\":{\"type\":\"LineString\",\"coordinates\":[[-70.9,42.3],[1e999,42.3]]}}]}\n");
  expectError("nan", "contour-compare nan.kml --truth basin.afmtin --level 7 --json n.json", 6, "n.json",
              "afm contour-compare: error: 'nan.kml' layer 'nan', feature 1: a vertex is (nan, nan), but coordinates "
              "should be finite numbers");
  expectError("inf", "contour-compare inf.geojson --truth basin.afmtin --level 7 --json i.json", 6, "i.json",
              "afm contour-compare: error: 'inf.geojson' layer 'inf', feature 0: a vertex is (inf, 42.3), but "
              "coordinates should be finite numbers");
}

TEST_F(CliVector, ExportVectorWritesEveryLayerAtTheRightPlace) {
  const auto r = runAfm(dir_, "ev", "export-vector run_tf -o run.gpkg", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto ds = openVector(dir_ / "run.gpkg");
  ASSERT_NE(ds, nullptr);
  for (const char* name : {"track_true", "track_nav", "pings", "edgels", "fixes", "zone"}) {
    OGRLayer* l = ds->GetLayerByName(name);
    ASSERT_NE(l, nullptr) << name;
    EXPECT_EQ(epsgOf(l), "32619") << name;
    EXPECT_EQ(static_cast<std::size_t>(l->GetFeatureCount()), j["layers"][name].get<std::size_t>()) << name;
  }
  // The navigated track carries time as M and starts where pings.csv's first ping was navigated.
  OGRLayer* nav = ds->GetLayerByName("track_nav");
  EXPECT_EQ(nav->GetGeomType(), wkbLineStringM);
  nav->ResetReading();
  std::unique_ptr<OGRFeature> f(nav->GetNextFeature());
  const auto* line = f->GetGeometryRef()->toLineString();
  EXPECT_DOUBLE_EQ(line->getM(0), 0.0);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("start_t"), 0.0);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("end_t"), 1500.0);
  EXPECT_DOUBLE_EQ(line->getM(line->getNumPoints() - 1), 1500.0);
  const auto track = readCsv(dir_ / "run_tf" / "track.csv");
  EXPECT_NEAR(line->getX(1), originX_ + std::stod(track[2][col(track[0], "nav_east")]), 1e-6);
  EXPECT_NEAR(line->getY(1), originY_ + std::stod(track[2][col(track[0], "nav_north")]), 1e-6);
  // The first edgel lies where pings.csv puts it.
  OGRLayer* edgels = ds->GetLayerByName("edgels");
  edgels->ResetReading();
  std::unique_ptr<OGRFeature> e(edgels->GetNextFeature());
  const auto expected = firstEdgel("run_tf", 7.0);
  EXPECT_NEAR(e->GetGeometryRef()->toPoint()->getX(), expected[0], 1e-6);
  EXPECT_NEAR(e->GetGeometryRef()->toPoint()->getY(), expected[1], 1e-6);
  EXPECT_DOUBLE_EQ(e->GetFieldAsDouble("level"), 7.0);
  // The zone is the trench_finder's limits: north 200–1600, east 200–2000.
  OGRLayer* zone = ds->GetLayerByName("zone");
  OGREnvelope env;
  ASSERT_EQ(zone->GetExtent(&env), OGRERR_NONE);
  EXPECT_DOUBLE_EQ(env.MinX, originX_ + 200);
  EXPECT_DOUBLE_EQ(env.MaxX, originX_ + 2000);
  EXPECT_DOUBLE_EQ(env.MinY, originY_ + 200);
  EXPECT_DOUBLE_EQ(env.MaxY, originY_ + 1600);
}

TEST_F(CliVector, ExportVectorAsGeoJsonAndKml) {
  ASSERT_EQ(runAfm(dir_, "evj", "export-vector run_tf -o run.geojson", dir_).code, 0);
  const auto j = nlohmann::json::parse(slurp(dir_ / "run.geojson"));
  std::map<std::string, std::size_t> perLayer;
  for (const auto& f : j["features"]) ++perLayer[f["properties"]["layer"].get<std::string>()];
  EXPECT_EQ(perLayer.size(), 6U);
  EXPECT_EQ(perLayer["track_true"], 1U);
  const auto first = firstEdgel("run_tf", 7.0);
  for (const auto& f : j["features"]) {
    if (f["properties"]["layer"] != "edgels") continue;
    EXPECT_NEAR(f["geometry"]["coordinates"][0].get<double>(), first[0], 1e-6);
    EXPECT_NEAR(f["geometry"]["coordinates"][1].get<double>(), first[1], 1e-6);
    break;
  }
  const auto ds = openVector(dir_ / "run.geojson");
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(epsgOf(ds->GetLayer(0)), "32619");

  ASSERT_EQ(runAfm(dir_, "evk", "export-vector run_tf -o run.kml", dir_).code, 0);
  const auto kml = openVector(dir_ / "run.kml");
  ASSERT_NE(kml, nullptr);
  OGRLayer* edgels = kml->GetLayerByName("edgels");
  ASSERT_NE(edgels, nullptr);
  EXPECT_EQ(epsgOf(edgels), "4326");
  edgels->ResetReading();
  std::unique_ptr<OGRFeature> e(edgels->GetNextFeature());
  OGRSpatialReference utm;
  utm.importFromEPSG(32619);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRGeometry> g(e->GetGeometryRef()->clone());
  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  g->assignSpatialReference(&wgs84);
  ASSERT_EQ(g->transformTo(&utm), OGRERR_NONE);
  EXPECT_NEAR(g->toPoint()->getX(), first[0], 0.01);  // KML keeps about 1e-10 degrees
  EXPECT_NEAR(g->toPoint()->getY(), first[1], 0.01);
  // The same run gives the same KML, byte for byte.
  ASSERT_EQ(runAfm(dir_, "evk2", "export-vector run_tf -o run2.kml", dir_).code, 0);
  EXPECT_EQ(slurp(dir_ / "run.kml"), slurp(dir_ / "run2.kml"));
  expectError(
      "evx", "export-vector run_tf -o run.txt", 2, "run.txt",
      "afm export-vector: error: cannot write vector file 'run.txt': the extension '.txt' is not supported; use "
      ".gpkg, .geojson or .kml");
}

//! One expected attribute: a number (NaN: null) or a text.
struct Expected {
  bool isText = false;
  double number = 0;
  std::string text;
};
using ExpectedFeature = std::map<std::string, Expected>;

Expected num(const std::string& csvField) {
  return {false, csvField.empty() ? std::nan("") : std::stod(csvField), {}};
}
Expected num(double v) {
  return {false, v, {}};
}
Expected txt(const std::string& v) {
  return {true, 0, v};
}

//! Every attribute of every feature of `layer` (of a GeoJSON merge: those whose `layer` field
//! names it) against `expected`, in order.
void expectAttributes(OGRLayer* ogr, const std::string& layer, bool merged,
                      const std::vector<ExpectedFeature>& expected, const std::string& format) {
  ASSERT_NE(ogr, nullptr) << format << " " << layer;
  std::size_t k = 0;
  ogr->ResetReading();
  for (auto& f : *ogr) {
    if (merged && std::string(f->GetFieldAsString("layer")) != layer) continue;
    ASSERT_LT(k, expected.size()) << format << " " << layer << ": more features than the run's files give";
    for (const auto& [name, want] : expected[k]) {
      const int idx = f->GetFieldIndex(name.c_str());
      ASSERT_GE(idx, 0) << format << " " << layer << " has no field " << name;
      const std::string where = format + " " + layer + " feature " + std::to_string(k) + " field " + name;
      if (want.isText) {
        EXPECT_EQ(std::string(f->GetFieldAsString(idx)), want.text) << where;
      } else if (std::isnan(want.number)) {
        EXPECT_FALSE(f->IsFieldSetAndNotNull(idx)) << where;
      } else {
        ASSERT_TRUE(f->IsFieldSetAndNotNull(idx)) << where;
        EXPECT_NEAR(f->GetFieldAsDouble(idx), want.number, 1e-9 * std::max(1.0, std::abs(want.number))) << where;
      }
    }
    ++k;
  }
  EXPECT_EQ(k, expected.size()) << format << " " << layer;
}

TEST_F(CliVector, ExportVectorRoundTripsEveryAttributeInKmlGeoPackageAndGeoJson) {
  // What each layer must hold, from the run's CSV files.
  std::map<std::string, std::vector<ExpectedFeature>> want;
  const auto track = readCsv(dir_ / "run_tf" / "track.csv");
  const auto ct = col(track[0], "t");
  const ExpectedFeature span = {{"start_t", num(track[1][ct])}, {"end_t", num(track.back()[ct])}};
  want["track_true"] = {span};
  want["track_nav"] = {span};
  const auto pings = readCsv(dir_ / "run_tf" / "pings.csv");
  {
    const auto& h = pings[0];
    const auto t = col(h, "t"), st = col(h, "status"), fd = col(h, "filtered_depth_m"), bd = col(h, "bottom_depth_m"),
               n = col(h, "north"), e = col(h, "east"), nn = col(h, "nav_north"), ne = col(h, "nav_east");
    // The edgels: crossings of 7 m between consecutive valid pings at most 30 m apart.
    bool have = false;
    double pt = 0, pn = 0, pe = 0, pd = 0;
    for (std::size_t i = 1; i < pings.size(); ++i) {
      const auto& r = pings[i];
      if (r[nn].empty() || r[ne].empty()) continue;
      want["pings"].push_back({{"t", num(r[t])},
                               {"status", txt(r[st])},
                               {"filtered_depth_m", num(r[fd])},
                               {"bottom_depth_m", num(r[bd])},
                               {"true_x", num(originX_ + std::stod(r[e]))},
                               {"true_y", num(originY_ + std::stod(r[n]))}});
      if (r[st] != "valid" || r[fd].empty()) continue;
      const double ti = std::stod(r[t]), ni = std::stod(r[nn]), ei = std::stod(r[ne]), di = std::stod(r[fd]);
      if (have && (pd >= 7.0) != (di >= 7.0) && std::hypot(ni - pn, ei - pe) <= 30.0) {
        const double f = (7.0 - pd) / (di - pd);
        want["edgels"].push_back(
            {{"t", num(pt + f * (ti - pt))}, {"level", num(7.0)}, {"deepening", num(di >= 7.0 ? 1.0 : 0.0)}});
      }
      have = true;
      pt = ti;
      pn = ni;
      pe = ei;
      pd = di;
    }
  }
  const auto fixes = readCsv(dir_ / "run_tf" / "fixes.csv");
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    const auto& h = fixes[0];
    const auto& r = fixes[i];
    if (r[col(h, "north")].empty() || r[col(h, "east")].empty()) continue;
    want["fixes"].push_back({{"t", num(r[col(h, "t")])},
                             {"kind", txt(r[col(h, "kind")])},
                             {"status", txt(r[col(h, "status")])},
                             {"error_m", num(r[col(h, "error_m")])}});
  }
  want["zone"] = {{{"source", txt("mission.msn trench_finder limits")}}};
  ASSERT_GT(want["pings"].size(), 1000U);
  ASSERT_GT(want["edgels"].size(), 2U);
  ASSERT_GT(want["fixes"].size(), 0U);

  for (const std::string ext : {"kml", "gpkg", "geojson"}) {
    const std::string out = "rt." + ext;
    const auto r = runAfm(dir_, "rt" + ext, "export-vector run_tf --pings -o " + out, dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto ds = openVector(dir_ / out);
    ASSERT_NE(ds, nullptr) << out;
    for (const auto& [layer, features] : want) {
      const bool merged = ext == "geojson";
      expectAttributes(merged ? ds->GetLayer(0) : ds->GetLayerByName(layer.c_str()), layer, merged, features, ext);
    }
  }
  // With --pings a KML file holds a placemark a ping: many times the size of one without.
  ASSERT_EQ(runAfm(dir_, "rtnop", "export-vector run_tf -o rt_nopings.kml", dir_).code, 0);
  EXPECT_GT(fs::file_size(dir_ / "rt.kml"), 5 * fs::file_size(dir_ / "rt_nopings.kml"));
}

TEST_F(CliVector, ExportVectorStylesEachKmlLayerApartAndLeavesThePingsOutByDefault) {
  auto r = runAfm(dir_, "sty", "export-vector run_tf -o styled.kml", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["layers"].contains("pings"));
  EXPECT_NE(j["omitted"]["pings"].get<std::string>().find("--pings"), std::string::npos);
  const std::string kml = slurp(dir_ / "styled.kml");
  // One shared style per layer, each different, and every placemark of a layer refers to its own.
  std::set<std::string> looks;
  for (const std::string layer : {"track_true", "track_nav", "edgels", "fixes", "zone"}) {
    const std::string open = "<Style id=\"" + layer + "\">";
    const auto at = kml.find(open);
    ASSERT_NE(at, std::string::npos) << layer;
    const auto end = kml.find("</Style>", at);
    ASSERT_NE(end, std::string::npos) << layer;
    looks.insert(kml.substr(at + open.size(), end - at - open.size()));
    EXPECT_NE(kml.find("<styleUrl>#" + layer + "</styleUrl>"), std::string::npos) << layer;
  }
  EXPECT_EQ(looks.size(), 5U) << "two layers look the same";
  // The true track black, the navigated one orange (KML colours are aabbggrr).
  const auto block = [&](const std::string& layer) {
    const auto at = kml.find("<Style id=\"" + layer + "\">");
    return kml.substr(at, kml.find("</Style>", at) - at);
  };
  EXPECT_NE(block("track_true").find("<color>ff000000</color>"), std::string::npos) << block("track_true");
  EXPECT_NE(block("track_nav").find("<color>ff0066ff</color>"), std::string::npos) << block("track_nav");
  EXPECT_NE(block("zone").find("<PolyStyle>"), std::string::npos) << block("zone");
  EXPECT_EQ(kml.find("<name>pings</name>"), std::string::npos);

  // Other formats keep the pings unless told otherwise.
  r = runAfm(dir_, "nop", "export-vector run_tf --no-pings -o nopings.gpkg", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto ds = openVector(dir_ / "nopings.gpkg");
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetLayerByName("pings"), nullptr);
}

}  // namespace
}  // namespace afm::test
