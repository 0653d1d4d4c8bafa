// afm import, info, contour and synth run as a user runs them: the report on stdout, the
// files they write (checked with GDAL for the isobaths), and reproducible outputs.
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <clocale>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"
#include "TestSupport.hpp"

namespace afm::test {
namespace {

const std::filesystem::path kBasin = dataDir() / "synthetic" / "charles_basin.xyz";

struct CliDirs {
  ScratchDir scratch;
  std::filesystem::path out = scratch / "out";
  CliDirs() { std::filesystem::create_directories(out); }
  RunResult run(const std::string& tag, const std::string& args, const std::string& env = "") const {
    return runAfm(scratch.path(), tag, args, scratch.path(), env);
  }
  //! Imports the synthetic basin to out/NAME and returns the report.
  nlohmann::json importBasin(const std::string& name) const {
    const auto r = run("import-" + name, "import " + shellQuote(kBasin.string()) + " -o out/" + name);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    return nlohmann::json::parse(r.out, nullptr, false);
  }
};

TEST(CliImport, WritesTheTinAndAJsonReport) {
  CliDirs d;
  const auto report = d.importBasin("basin.afmtin");
  ASSERT_FALSE(report.is_discarded());
  EXPECT_EQ(filesIn(d.out), std::vector<std::string>{"basin.afmtin"}) << "a temporary file was left behind";
  EXPECT_GT(std::filesystem::file_size(d.out / "basin.afmtin"), 1000000U);

  for (const char* key : {"inputs", "crs", "origin", "bounds_map", "depth_range_m", "vertices", "triangles",
                          "masked_triangles", "merged_duplicates"}) {
    EXPECT_TRUE(report.contains(key)) << "the report has no key " << key << ": " << report.dump();
  }
  EXPECT_EQ(report.at("output"), "out/basin.afmtin");
  ASSERT_EQ(report.at("inputs").size(), 1U);
  EXPECT_EQ(report.at("inputs")[0].at("path"), kBasin.string());
  EXPECT_EQ(report.at("inputs")[0].at("points"), 52339);
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32619");
  EXPECT_EQ(report.at("origin").at("x"), 327600.0);  // from the file's "# origin:" line
  EXPECT_EQ(report.at("origin").at("y"), 4690400.0);
  EXPECT_EQ(report.at("origin").at("from"), "input");
  // The basin is 2.2 km by 1.8 km from its south-west corner, 0 to 12 m deep.
  const auto& b = report.at("bounds_map");
  EXPECT_GE(b.at("x")[0].get<double>(), 327600.0);
  EXPECT_LE(b.at("x")[1].get<double>(), 329800.0);
  EXPECT_GE(b.at("y")[0].get<double>(), 4690400.0);
  EXPECT_LE(b.at("y")[1].get<double>(), 4692200.0);
  EXPECT_GT(b.at("x")[1].get<double>() - b.at("x")[0].get<double>(), 2100.0);
  EXPECT_GT(b.at("y")[1].get<double>() - b.at("y")[0].get<double>(), 1700.0);
  EXPECT_GE(report.at("depth_range_m")[0].get<double>(), 0.0);
  EXPECT_GT(report.at("depth_range_m")[1].get<double>(), 10.0);
  EXPECT_LE(report.at("depth_range_m")[1].get<double>(), 12.5);
  const auto vertices = report.at("vertices").get<std::uint64_t>();
  EXPECT_EQ(vertices + report.at("merged_duplicates").at("count").get<std::uint64_t>(), 52339U);
  // A Delaunay triangulation of V points has about 2 V triangles.
  EXPECT_GT(report.at("triangles").get<std::uint64_t>(), vertices * 19 / 10);
  EXPECT_LT(report.at("triangles").get<std::uint64_t>(), vertices * 2);
  EXPECT_EQ(report.at("masked_triangles").at("total"), 0);

  // With --json the same report goes to the file and nothing to stdout.
  const auto r = d.run("import-json", "import " + shellQuote(kBasin.string()) + " -o out/b2.afmtin --json out/r.json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  auto fromFile = nlohmann::json::parse(slurp(d.out / "r.json"));
  fromFile["output"] = report.at("output");
  EXPECT_EQ(fromFile, report);
}

TEST(CliImport, InfoGivesTheSameCounts) {
  CliDirs d;
  const auto report = d.importBasin("basin.afmtin");
  const auto r = d.run("info", "info out/basin.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto info = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "triangles", "masked_triangles", "bounds_map", "depth_range_m"}) {
    EXPECT_EQ(info.at(key), report.at(key)) << key;
  }
  EXPECT_EQ(info.at("origin").at("x"), report.at("origin").at("x"));
  EXPECT_EQ(info.at("origin").at("y"), report.at("origin").at("y"));
  EXPECT_EQ(info.at("crs").at("code"), "EPSG:32619");
  EXPECT_EQ(info.at("file"), "out/basin.afmtin");
  // The import report travels inside the file.
  EXPECT_EQ(info.at("import").at("merged_duplicates"), report.at("merged_duplicates"));
  EXPECT_EQ(info.at("import").at("inputs"), report.at("inputs"));
}

//! Checks an isobath file written by afm contour with GDAL: layer, CRS, fields, and lines in map
//! coordinates inside the data's bounds.
void expectIsobaths(const std::filesystem::path& path, const nlohmann::json& importReport,
                    const nlohmann::json& contourReport) {
  GDALAllRegister();
  struct Closer {
    void operator()(GDALDataset* ds) const { GDALClose(ds); }
  };
  std::unique_ptr<GDALDataset, Closer> ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  ASSERT_NE(ds, nullptr) << "GDAL cannot open " << path;
  ASSERT_EQ(ds->GetLayerCount(), 1);
  OGRLayer* layer = ds->GetLayer(0);
  EXPECT_STREQ(layer->GetName(), "isobaths");
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  ASSERT_NE(srs, nullptr) << path << " has no CRS";
  OGRSpatialReference identified(*srs);
  identified.AutoIdentifyEPSG();
  ASSERT_NE(identified.GetAuthorityCode(nullptr), nullptr) << path;
  EXPECT_STREQ(identified.GetAuthorityName(nullptr), "EPSG");
  EXPECT_STREQ(identified.GetAuthorityCode(nullptr), "32619");
  OGRSpatialReference utm19;
  utm19.importFromEPSG(32619);
  EXPECT_TRUE(srs->IsSame(&utm19)) << path;

  OGRFeatureDefn* defn = layer->GetLayerDefn();
  const int level = defn->GetFieldIndex("level");
  const int closed = defn->GetFieldIndex("closed");
  const int length = defn->GetFieldIndex("length_m");
  ASSERT_GE(level, 0);
  ASSERT_GE(closed, 0);
  ASSERT_GE(length, 0);
  EXPECT_EQ(defn->GetFieldDefn(level)->GetType(), OFTReal);
  EXPECT_EQ(defn->GetFieldDefn(length)->GetType(), OFTReal);

  const auto& b = importReport.at("bounds_map");
  const double tol = 1e-3;  // the report's bounds are rounded to millimetres
  const double minX = b.at("x")[0].get<double>() - tol, maxX = b.at("x")[1].get<double>() + tol;
  const double minY = b.at("y")[0].get<double>() - tol, maxY = b.at("y")[1].get<double>() + tol;
  std::size_t features = 0, outside = 0;
  std::map<double, std::size_t> perLevel;
  for (auto& f : *layer) {
    ++features;
    const double lv = f->GetFieldAsDouble(level);
    EXPECT_TRUE(lv == 6.0 || lv == 7.0) << "level " << lv;
    ++perLevel[lv];
    const OGRGeometry* g = f->GetGeometryRef();
    ASSERT_NE(g, nullptr);
    ASSERT_EQ(wkbFlatten(g->getGeometryType()), wkbLineString);
    const auto* line = g->toLineString();
    ASSERT_GE(line->getNumPoints(), 2);
    for (const auto& p : *line) {
      if (p.getX() < minX || p.getX() > maxX || p.getY() < minY || p.getY() > maxY) ++outside;
    }
    EXPECT_NEAR(f->GetFieldAsDouble(length), line->get_Length(), 1e-6 * line->get_Length() + 1e-6);
    const int isClosed = f->GetFieldAsInteger(closed);
    EXPECT_TRUE(isClosed == 0 || isClosed == 1);
    if (isClosed == 1) {
      EXPECT_EQ(line->getX(0), line->getX(line->getNumPoints() - 1));
      EXPECT_EQ(line->getY(0), line->getY(line->getNumPoints() - 1));
    }
  }
  EXPECT_EQ(outside, 0U) << "isobath points outside the data's bounds (not in map coordinates?)";
  EXPECT_GT(features, 0U);
  for (const auto& l : contourReport.at("levels")) {
    EXPECT_EQ(perLevel[l.at("level").get<double>()], l.at("lines").get<std::size_t>()) << l.dump();
  }
}

TEST(CliContour, WritesGeoPackageAndGeoJsonThatGdalReads) {
  CliDirs d;
  const auto report = d.importBasin("basin.afmtin");
  for (const char* name : {"iso.gpkg", "iso.geojson"}) {
    SCOPED_TRACE(name);
    const auto r =
        d.run(std::string("contour-") + name, std::string("contour out/basin.afmtin --levels 6,7 -o out/") + name);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto contour = nlohmann::json::parse(r.out);
    EXPECT_EQ(contour.at("crs").at("code"), "EPSG:32619");
    ASSERT_EQ(contour.at("levels").size(), 2U);
    expectIsobaths(d.out / name, report, contour);
  }
  EXPECT_EQ(filesIn(d.out), (std::vector<std::string>{"basin.afmtin", "iso.geojson", "iso.gpkg"}));
}

TEST(CliContour, BadLevelsAreUsageErrorsOnOneLine) {
  CliDirs d;
  d.importBasin("basin.afmtin");
  auto r = d.run("letters", "contour out/basin.afmtin --levels 6,abc -o out/x.gpkg");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("afm contour: error: ", 0), 0U) << r.err;
  EXPECT_NE(r.err.find("--levels"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("abc"), std::string::npos) << r.err;

  r = d.run("nan", "contour out/basin.afmtin --levels 6,nan -o out/x.gpkg");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "afm contour: error: --levels is 'nan', but should be a number; run 'afm contour --help' for the "
            "options\n");

  r = d.run("none", "contour out/basin.afmtin -o out/x.gpkg");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "afm contour: error: no contour level given; use --levels or --interval\n");

  r = d.run("shp", "contour out/basin.afmtin --levels 6 -o out/x.shp");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "afm contour: error: cannot write vector file 'out/x.shp': the extension '.shp' is not supported; use "
            ".gpkg or .geojson\n");

  // A level outside the data is a geometry error.
  r = d.run("deep", "contour out/basin.afmtin --levels 99 -o out/x.gpkg");
  EXPECT_EQ(r.code, 6);
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("afm contour: error: contour level 99 m lies outside the depth range", 0), 0U)
      << r.err;
  EXPECT_EQ(filesIn(d.out), std::vector<std::string>{"basin.afmtin"});
}

TEST(CliImport, SameCommandTwiceGivesByteIdenticalTins) {
  CliDirs d;
  const auto first = d.importBasin("a.afmtin");
  const auto second = d.importBasin("b.afmtin");
  const auto a = slurp(d.out / "a.afmtin");
  const auto b = slurp(d.out / "b.afmtin");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "two runs of the same import differ";
  auto withoutOutput = [](nlohmann::json j) {
    j.erase("output");
    return j;
  };
  EXPECT_EQ(withoutOutput(first), withoutOutput(second));
}

TEST(CliSynth, SynthOutputImportsToTheSameTinAsTheBundledBasin) {
  CliDirs d;
  // Both imports name their input "charles_basin.xyz", so the TINs' provenance matches too.
  const auto synthDir = d.scratch / "synth";
  std::filesystem::create_directories(synthDir);
  auto r = runAfm(d.scratch.path(), "synth", "synth -o charles_basin.xyz", synthDir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto synthReport = nlohmann::json::parse(r.out);
  EXPECT_EQ(synthReport.at("soundings"), 52339);
  EXPECT_EQ(filesIn(synthDir), std::vector<std::string>{"charles_basin.xyz"});
  EXPECT_TRUE(slurp(synthDir / "charles_basin.xyz") == slurp(kBasin))
      << "afm synth no longer reproduces data/synthetic/charles_basin.xyz";

  r = runAfm(d.scratch.path(), "import-synth",
             "import charles_basin.xyz -o " + shellQuote((d.out / "synth.afmtin").string()), synthDir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = runAfm(d.scratch.path(), "import-bundled",
             "import charles_basin.xyz -o " + shellQuote((d.out / "bundled.afmtin").string()), kBasin.parent_path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto synth = slurp(d.out / "synth.afmtin");
  ASSERT_FALSE(synth.empty());
  EXPECT_TRUE(synth == slurp(d.out / "bundled.afmtin")) << "the TIN of afm synth's output differs from the bundled one";
}

TEST(CliImport, ResultsDoNotDependOnTheLocale) {
  const char* previous = std::setlocale(LC_ALL, nullptr);
  const std::string saved = previous != nullptr ? previous : "C";
  const bool available = std::setlocale(LC_ALL, "de_DE.UTF-8") != nullptr;
  std::setlocale(LC_ALL, saved.c_str());
  if (!available) GTEST_SKIP() << "the de_DE.UTF-8 locale is not installed";

  CliDirs d;
  const std::string import = "import " + shellQuote(kBasin.string()) + " --max-edge-m 40.5 -o out/";
  const auto c = d.run("import-c", import + "c.afmtin", "LC_ALL=C");
  const auto de = d.run("import-de", import + "de.afmtin", "LC_ALL=de_DE.UTF-8");
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_EQ(de.code, 0) << de.err;
  auto cReport = nlohmann::json::parse(c.out);
  auto deReport = nlohmann::json::parse(de.out);
  EXPECT_EQ(deReport.at("max_edge_m"), 40.5);
  cReport.erase("output");
  deReport.erase("output");
  EXPECT_EQ(cReport, deReport);
  EXPECT_EQ(de.out.find("40,5"), std::string::npos) << "a decimal comma in the report";
  EXPECT_TRUE(slurp(d.out / "c.afmtin") == slurp(d.out / "de.afmtin"));

  const auto cIso = d.run("contour-c", "contour out/c.afmtin --levels 6.5 -o out/c.geojson", "LC_ALL=C");
  const auto deIso = d.run("contour-de", "contour out/c.afmtin --levels 6.5 -o out/de.geojson", "LC_ALL=de_DE.UTF-8");
  ASSERT_EQ(cIso.code, 0) << cIso.err;
  ASSERT_EQ(deIso.code, 0) << deIso.err;
  EXPECT_TRUE(slurp(d.out / "c.geojson") == slurp(d.out / "de.geojson"));

  // An error message prints its numbers with a decimal point as well.
  writeText(d.scratch / "commas.xyz", "0 0 1\n10 0 2,5\n");
  const auto bad = d.run("bad-de", "import commas.xyz --s-srs EPSG:32619 -o out/bad.afmtin", "LC_ALL=de_DE.UTF-8");
  EXPECT_EQ(bad.code, 4);
  EXPECT_EQ(bad.err,
            "afm import: error: commas.xyz:2: z value '2,5' has a decimal comma; afm reads numbers with a decimal "
            "point, whatever the locale\n");
}

TEST(CliImport, BostonChartWithRepeatedClipAndExcludeBeforeTheInput) {
  CliDirs d;
  const auto dir = dataDir() / "boston_harbor_enc";
  const std::string layers = (dir / "boston_harbor_enc_layers_utm19n.gpkg").string();
  // Options that take a file come before the input: each takes one value, and may repeat.
  const auto r =
      d.run("boston", "import --clip " + shellQuote(layers + ":DEPARE") + " --clip " + shellQuote(layers + ":DRGARE") +
                          " --exclude " + shellQuote(layers + ":LNDARE") + " --s-srs EPSG:32619 " +
                          shellQuote((dir / "boston_harbor_enc_points_utm19n.xyz").string()) + " -o out/boston.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report.at("inputs").size(), 1U);
  EXPECT_EQ(report.at("clip").size(), 2U);
  EXPECT_EQ(report.at("exclude").size(), 1U);
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32619");
  EXPECT_GT(report.at("masked_triangles").at("outside_clip").get<int>(), 0);
  EXPECT_GT(report.at("masked_triangles").at("excluded").get<int>(), 0);
  const auto info = d.run("info", "info out/boston.afmtin");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out).at("masked_triangles"), report.at("masked_triangles"));
}

TEST(CliImport, SourceSrsOverridesTheFilesOwnCrsWithAWarningAndAnUnknownOneIsRefused) {
  CliDirs d;
  const std::string basin = shellQuote(kBasin.string());  // names EPSG:32619 on a '# crs:' line
  // An unknown CRS is refused even though the file names its own.
  auto r = d.run("unknown", "import " + basin + " --s-srs EPSG:999999 -o out/u.afmtin");
  EXPECT_EQ(r.code, 5) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0],
            "afm import: error: --s-srs 'EPSG:999999' is not a known coordinate reference system; give e.g. "
            "'EPSG:32619', a WKT string or a PROJ string");
  EXPECT_FALSE(std::filesystem::exists(d.out / "u.afmtin"));
  // Another CRS overrides the file's, as GDAL's -s_srs does, and says so on stderr.
  r = d.run("other", "import " + basin + " --s-srs EPSG:32615 -o out/o.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0], "afm import: warning: " + kBasin.string() +
                                 " names its own CRS WGS 84 / UTM zone 19N, but --s-srs 'EPSG:32615' (WGS 84 / UTM "
                                 "zone 15N) overrides it");
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["crs"]["code"], "EPSG:32615");
  EXPECT_EQ(j["inputs"][0]["crs_in_file"]["name"], "WGS 84 / UTM zone 19N");
  EXPECT_EQ(j["warnings"].size(), 1U);
  // The file's own CRS given again: no warning, the same TIN as without --s-srs.
  r = d.run("same", "import " + basin + " --s-srs EPSG:32619 -o out/s.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  d.importBasin("plain.afmtin");
  EXPECT_TRUE(slurp(d.out / "s.afmtin") == slurp(d.out / "plain.afmtin"));
}

}  // namespace
}  // namespace afm::test
