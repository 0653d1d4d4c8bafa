// afm export-geotiff as a user runs it: each layer of a short trench_finder run and a TIN
// rasterised, read back with GDAL (CRS, geotransform, nodata, values at known cells and
// map coordinates), byte-identical reruns, and one-line errors that leave no file behind.
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CliTestUtil.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::test {
namespace {

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, Closer>;

Dataset openRaster(const std::filesystem::path& p) {
  GDALAllRegister();
  return Dataset(GDALDataset::Open(p.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
}

std::vector<double> readBand(GDALDataset& ds) {
  const int w = ds.GetRasterXSize();
  const int h = ds.GetRasterYSize();
  std::vector<double> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  EXPECT_EQ(ds.GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, px.data(), w, h, GDT_Float64, 0, 0, nullptr), CE_None);
  return px;
}

std::string epsgOf(GDALDataset& ds) {
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  if (srs == nullptr || srs->GetAuthorityCode(nullptr) == nullptr) return "";
  return srs->GetAuthorityCode(nullptr);
}

// A 900 s trench_finder run from the appendix A script (LBL timing noise off) over the basin.
class CliExportGeoTiff : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-export-geotiff");
    auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    std::string script = slurp(dataDir().parent_path() / "examples" / "thesis_appendix_a.msn");
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"time(s) 24000.0", "time(s) 900"},
                                   {"real_lbl_timing_noise(mSec) 3", "real_lbl_timing_noise(mSec) 0"}}) {
      for (auto p = script.find(from); p != std::string::npos; p = script.find(from))
        script.replace(p, from.size(), to);
    }
    writeText(dir_ / "tf.msn", script);
    r = runAfm(dir_, "sim", "simulate tf.msn --terrain basin.afmtin -o run", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    summary_ = nlohmann::json::parse(slurp(dir_ / "run" / "summary.json"));
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  //! Runs afm; on failure checks the one-line error and that no output or temporary was left.
  static RunResult exportExpectingFailure(const std::string& tag, const std::string& args, int code) {
    const auto before = filesIn(dir_);
    auto r = runAfm(dir_, tag, "export-geotiff " + args, dir_);
    EXPECT_EQ(r.code, code) << tag << ": " << r.err;
    EXPECT_EQ(r.errLines().size(), 1U) << tag << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << tag;
    EXPECT_EQ(filesIn(dir_), before) << tag;
    return r;
  }

  //! cells.csv as (row, col) → its fields by column name.
  static std::map<std::pair<int, int>, std::map<std::string, std::string>> cells() {
    std::ifstream in(dir_ / "run" / "cells.csv");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
    std::map<std::pair<int, int>, std::map<std::string, std::string>> out;
    while (std::getline(in, line)) {
      std::map<std::string, std::string> f;
      std::stringstream s(line);
      for (const auto& h : header) {
        std::string v;
        std::getline(s, v, ',');
        f[h] = v;
      }
      out[{std::stoi(f["row"]), std::stoi(f["col"])}] = f;
    }
    return out;
  }

  static std::filesystem::path dir_;
  static nlohmann::json summary_;
};
std::filesystem::path CliExportGeoTiff::dir_;
nlohmann::json CliExportGeoTiff::summary_;

TEST_F(CliExportGeoTiff, EveryRunLayerLandsOnTheRunsGridWithItsValues) {
  const auto& m = summary_["mapping"];
  const int rows = m["rows"];
  const int cols = m["cols"];
  const double cell = m["cell_size_m"];
  const double x0 = summary_["frame"]["origin"]["x"].get<double>() + m["west_m"].get<double>();
  const double y1 = summary_["frame"]["origin"]["y"].get<double>() + m["south_m"].get<double>() + rows * cell;
  const auto known = cells();
  ASSERT_GE(known.size(), 20U);
  struct Layer {
    const char* name;
    const char* band;    // the LAYER item
    const char* column;  // nullptr: visitation (1 where visited)
    const char* description;
    const char* unit;
    GDALDataType type;
    double nodata;
    double unvisited;  // NaN: nodata
  };
  const double nan = std::nan("");
  // The basin's soundings name no vertical datum.
  for (const Layer& l :
       {Layer{"feature", "feature", "feature_count",
              "feature samples per cell (a count; 0 = visited, not a feature cell)", "", GDT_UInt16, 65535, nan},
        Layer{"feature-depth", "feature_depth", "feature_mean_depth_m",
              "mean depth of the feature samples per cell below the survey's datum, metres, positive down", "metre",
              GDT_Float32, -9999, nan},
        Layer{"visitation", "visitation", nullptr, "visited cells (1 = visited, 0 = not visited)", "", GDT_UInt16,
              65535, 0},
        Layer{"count", "count", "visits", "pings per cell (a count)", "", GDT_UInt16, 65535, 0},
        Layer{"depth", "depth", "mean_depth_m",
              "mean filtered bottom depth per cell below the survey's datum, metres, positive down", "metre",
              GDT_Float32, -9999, nan},
        Layer{"first-visit", "first_visit", "first_visit_s", "time of the first visit, seconds since launch", "s",
              GDT_Float32, -9999, nan}}) {
    const std::string out = std::string(l.name) + ".tif";
    const auto r = runAfm(dir_, l.name, "export-geotiff run --layer " + std::string(l.name) + " -o " + out, dir_);
    ASSERT_EQ(r.code, 0) << l.name << ": " << r.err;
    const auto report = nlohmann::json::parse(r.out);
    EXPECT_EQ(report["layer"], l.name);
    Dataset ds = openRaster(dir_ / out);
    ASSERT_TRUE(ds) << out;
    EXPECT_EQ(epsgOf(*ds), "32619") << l.name;
    ASSERT_EQ(ds->GetRasterXSize(), cols);
    ASSERT_EQ(ds->GetRasterYSize(), rows);
    std::array<double, 6> gt{};
    ASSERT_EQ(ds->GetGeoTransform(gt.data()), CE_None);
    EXPECT_DOUBLE_EQ(gt[0], x0) << l.name;
    EXPECT_DOUBLE_EQ(gt[1], cell);
    EXPECT_DOUBLE_EQ(gt[2], 0.0);
    EXPECT_DOUBLE_EQ(gt[3], y1) << l.name;
    EXPECT_DOUBLE_EQ(gt[4], 0.0);
    EXPECT_DOUBLE_EQ(gt[5], -cell);
    GDALRasterBand* band = ds->GetRasterBand(1);
    EXPECT_EQ(band->GetRasterDataType(), l.type) << l.name;
    int has = 0;
    EXPECT_EQ(band->GetNoDataValue(&has), l.nodata) << l.name;
    EXPECT_TRUE(has);
    EXPECT_STREQ(ds->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE"), "DEFLATE");
    const char* predictor = ds->GetMetadataItem("PREDICTOR", "IMAGE_STRUCTURE");
    EXPECT_STREQ(predictor, l.type == GDT_Float32 ? "3" : "2") << l.name;
    EXPECT_STREQ(ds->GetMetadataItem("LAYER"), l.band) << l.name;
    EXPECT_STREQ(band->GetDescription(), l.description) << l.name;
    EXPECT_STREQ(band->GetUnitType(), l.unit) << l.name;
    EXPECT_STREQ(ds->GetMetadataItem("AFM_MISSION_HASH"), summary_["mission"]["hash"].get<std::string>().c_str());
    EXPECT_STREQ(ds->GetMetadataItem("AFM_LEVEL_M"), "7");
    EXPECT_STREQ(ds->GetMetadataItem("AFM_CELL_SIZE_M"), "10");
    EXPECT_STREQ(ds->GetMetadataItem("AFM_VERSION"), "0.1.0");

    const auto px = readBand(*ds);
    std::size_t checked = 0;
    for (int row = 0; row < rows; ++row) {
      for (int col = 0; col < cols; ++col) {
        const double v = px[static_cast<std::size_t>((rows - 1 - row) * cols + col)];
        const auto it = known.find({row, col});
        double expected = l.unvisited;
        if (it != known.end()) {
          const std::string field = l.column == nullptr ? "1" : it->second.at(l.column);
          expected = field.empty() ? nan : std::stod(field);
        }
        if (std::isnan(expected)) {
          ASSERT_EQ(v, l.nodata) << l.name << " row " << row << " col " << col;
        } else {
          ASSERT_NEAR(v, expected, 1e-4) << l.name << " row " << row << " col " << col;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 0U) << l.name;
  }
}

TEST_F(CliExportGeoTiff, AVisitedCellIsFoundAtItsMapCoordinates) {
  ASSERT_EQ(runAfm(dir_, "cnt", "export-geotiff run --layer count -o count_at.tif", dir_).code, 0);
  Dataset ds = openRaster(dir_ / "count_at.tif");
  ASSERT_TRUE(ds);
  std::array<double, 6> gt{};
  ASSERT_EQ(ds->GetGeoTransform(gt.data()), CE_None);
  const auto px = readBand(*ds);
  const double ox = summary_["frame"]["origin"]["x"];
  const double oy = summary_["frame"]["origin"]["y"];
  for (const auto& [rc, f] : cells()) {
    // X = origin.x + east, Y = origin.y + north of the cell centre, through the inverse geotransform.
    const double x = ox + std::stod(f.at("east"));
    const double y = oy + std::stod(f.at("north"));
    const int i = static_cast<int>(std::floor((y - gt[3]) / gt[5]));
    const int j = static_cast<int>(std::floor((x - gt[0]) / gt[1]));
    ASSERT_GE(i, 0);
    ASSERT_GE(j, 0);
    EXPECT_EQ(px[static_cast<std::size_t>(i * ds->GetRasterXSize() + j)], std::stod(f.at("visits")))
        << rc.first << "," << rc.second;
  }
}

TEST_F(CliExportGeoTiff, SameRunGivesAByteIdenticalFileAndCogIsACog) {
  ASSERT_EQ(runAfm(dir_, "a", "export-geotiff run --layer depth -o same_a.tif", dir_).code, 0);
  ASSERT_EQ(runAfm(dir_, "b", "export-geotiff run --layer depth -o same_b.tif", dir_).code, 0);
  EXPECT_EQ(slurp(dir_ / "same_a.tif"), slurp(dir_ / "same_b.tif"));
  ASSERT_EQ(runAfm(dir_, "c", "export-geotiff run --layer depth --cog -o cog.tif", dir_).code, 0);
  Dataset ds = openRaster(dir_ / "cog.tif");
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  EXPECT_EQ(readBand(*ds), readBand(*openRaster(dir_ / "same_a.tif")));
}

TEST_F(CliExportGeoTiff, ATinIsRasterisedAtPixelCentresOnItsCellGrid) {
  const auto r = runAfm(dir_, "tin", "export-geotiff basin.afmtin --cell-size-m 5 -o tin5.tif", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  Dataset ds = openRaster(dir_ / "tin5.tif");
  ASSERT_TRUE(ds);
  EXPECT_EQ(epsgOf(*ds), "32619");
  EXPECT_EQ(ds->GetRasterBand(1)->GetRasterDataType(), GDT_Float32);
  int has = 0;
  EXPECT_EQ(ds->GetRasterBand(1)->GetNoDataValue(&has), -9999.0);
  EXPECT_TRUE(has);
  EXPECT_STREQ(ds->GetMetadataItem("LAYER"), "depth");
  EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(),
               "depth of the TIN below the survey's datum, metres, positive down");
  EXPECT_STREQ(ds->GetRasterBand(1)->GetUnitType(), "metre");
  EXPECT_STREQ(ds->GetMetadataItem("AFM_CELL_SIZE_M"), "5");
  std::array<double, 6> gt{};
  ASSERT_EQ(ds->GetGeoTransform(gt.data()), CE_None);
  const terrain::TinTerrain tin(terrain::readTin(dir_ / "basin.afmtin"));
  const auto& f = tin.tin().frame;
  // The pixel edges are whole multiples of 5 m in the local frame.
  EXPECT_DOUBLE_EQ(std::fmod(f.toEast(gt[0]), 5.0), 0.0);
  EXPECT_DOUBLE_EQ(std::fmod(f.toNorth(gt[3]), 5.0), 0.0);
  EXPECT_DOUBLE_EQ(gt[1], 5.0);
  EXPECT_DOUBLE_EQ(gt[5], -5.0);
  const int w = ds->GetRasterXSize();
  const int h = ds->GetRasterYSize();
  EXPECT_EQ(w, r.out.empty() ? 0 : nlohmann::json::parse(r.out)["cols"].get<int>());
  const auto px = readBand(*ds);
  // Every 7th pixel: the TIN's depth at the pixel centre (as Float32), or nodata where it has none.
  std::size_t valid = 0, none = 0;
  terrain::TerrainHint hint;
  for (int i = 0; i < h; i += 7) {
    for (int j = 0; j < w; j += 7) {
      const double x = gt[0] + (j + 0.5) * gt[1];
      const double y = gt[3] + (i + 0.5) * gt[5];
      const auto d = tin.depthAt(f.toNorth(y), f.toEast(x), hint);
      const double v = px[static_cast<std::size_t>(i * w + j)];
      if (d) {
        ASSERT_EQ(v, static_cast<double>(static_cast<float>(*d))) << i << "," << j;
        ++valid;
      } else {
        ASSERT_EQ(v, -9999.0) << i << "," << j;
        ++none;
      }
    }
  }
  EXPECT_GT(valid, 1000U);
  EXPECT_GT(none, 0U);  // the grid overhangs the hull
}

TEST_F(CliExportGeoTiff, ATinCogHasOverviews) {
  ASSERT_EQ(runAfm(dir_, "tincog", "export-geotiff basin.afmtin --cell-size-m 4 --cog -o tin4.tif", dir_).code, 0);
  Dataset ds = openRaster(dir_ / "tin4.tif");
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  EXPECT_GE(ds->GetRasterBand(1)->GetOverviewCount(), 1);
}

TEST_F(CliExportGeoTiff, BadInputsGiveOneLineAndNoFile) {
  // A run without maps (its summary has no `mapping`), and a run missing cells.csv.
  std::filesystem::copy(dir_ / "run", dir_ / "run_lm", std::filesystem::copy_options::recursive);
  auto plain = summary_;
  plain.erase("mapping");
  writeText(dir_ / "run_lm" / "summary.json", plain.dump(2));
  std::filesystem::copy(dir_ / "run", dir_ / "run_nocells", std::filesystem::copy_options::recursive);
  std::filesystem::remove(dir_ / "run_nocells" / "cells.csv");
  writeText(dir_ / "corrupt.afmtin", slurp(dir_ / "basin.afmtin").substr(0, 200));

  auto r = exportExpectingFailure("nomaps", "run_lm --layer depth -o x.tif", 3);
  EXPECT_EQ(r.errLines().at(0),
            "afm export-geotiff: error: the run directory run_lm has no maps (its summary.json has no 'mapping'); only "
            "a run whose mission builds a feature map (trench_finder, or a lawnmower given a detect_thresh) has layers "
            "to export");
  r = exportExpectingFailure("nocells", "run_nocells --layer depth -o x.tif", 3);
  EXPECT_NE(r.err.find("run_nocells has no cells.csv"), std::string::npos) << r.err;
  r = exportExpectingFailure("layer", "run --layer features -o x.tif", 2);
  EXPECT_EQ(r.errLines().at(0),
            "afm export-geotiff: error: --layer 'features' is not a layer of a run; use one of feature, "
            "feature-depth, visitation, count, depth, first-visit");
  r = exportExpectingFailure("nolayer", "run -o x.tif", 2);
  EXPECT_EQ(r.errLines().at(0),
            "afm export-geotiff: error: --layer is required for a run directory; use one of feature, feature-depth, "
            "visitation, count, depth, first-visit");
  r = exportExpectingFailure("ext", "run --layer depth -o x.png", 2);
  EXPECT_EQ(r.errLines().at(0),
            "afm export-geotiff: error: --output 'x.png' does not end in .tif or .tiff; afm export-geotiff writes "
            "GeoTIFF only");
  r = exportExpectingFailure("cell0", "basin.afmtin --cell-size-m 0 -o x.tif", 2);
  EXPECT_EQ(r.errLines().at(0), "afm export-geotiff: error: --cell-size-m is 0, but should be a number greater than 0");
  (void)exportExpectingFailure("cellneg", "basin.afmtin --cell-size-m -1 -o x.tif", 2);
  (void)exportExpectingFailure("nocell", "basin.afmtin -o x.tif", 2);
  r = exportExpectingFailure("huge", "basin.afmtin --cell-size-m 0.05 -o x.tif", 2);
  EXPECT_NE(r.err.find("more than the limit of 40000000; use a cell size of at least"), std::string::npos) << r.err;
  (void)exportExpectingFailure("cellrun", "run --layer depth --cell-size-m 2 -o x.tif", 2);
  (void)exportExpectingFailure("tinlayer", "basin.afmtin --layer count --cell-size-m 2 -o x.tif", 2);
  r = exportExpectingFailure("corrupt", "corrupt.afmtin --cell-size-m 5 -o x.tif", 4);
  r = exportExpectingFailure("missing", "missing.afmtin --cell-size-m 5 -o x.tif", 3);
  EXPECT_EQ(r.errLines().at(0), "afm export-geotiff: error: cannot open 'missing.afmtin': no such file");
  // A missing directory is created; a file in its way is an I/O error.
  writeText(dir_ / "blocker", "a file\n");
  (void)exportExpectingFailure("blocked", "basin.afmtin --cell-size-m 5 -o blocker/x.tif", 3);
}

// The Portsmouth BAG is UTM 19N + MLLW depth: the TIN, its contours, its GeoTIFF and a run
// over it keep the vertical datum; the horizontal work still happens in UTM 19N.
TEST_F(CliExportGeoTiff, ABagKeepsItsVerticalDatumThroughTinContoursGeoTiffAndRuns) {
  const std::string bag = shellQuote((dataDir() / "portsmouth_harbor_sh2007" / "sh2007.bag").string());
  auto r = runAfm(dir_, "bag", "import " + bag + " --max-edge-m 1.5 -o bag.afmtin", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["crs"]["vertical"], "MLLW depth");
  const terrain::Tin tin = terrain::readTin(dir_ / "bag.afmtin");
  EXPECT_EQ(tin.frame.crs.verticalName(), "MLLW depth");
  EXPECT_EQ(tin.frame.crs.horizontal().authorityCode(), "EPSG:32619");
  EXPECT_NE(tin.frame.crs.wkt().find("COMPOUNDCRS["), std::string::npos);

  r = runAfm(dir_, "baginfo", "info bag.afmtin", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("MLLW"), std::string::npos) << r.out;

  // The GeoTIFF: compound CRS read back by GDAL, band unit and description.
  r = runAfm(dir_, "bagtif", "export-geotiff bag.afmtin --cell-size-m 10 -o bag.tif", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  {
    Dataset ds = openRaster(dir_ / "bag.tif");
    ASSERT_TRUE(ds);
    const OGRSpatialReference* srs = ds->GetSpatialRef();
    ASSERT_NE(srs, nullptr);
    EXPECT_TRUE(srs->IsCompound());
    EXPECT_TRUE(srs->IsProjected());
    ASSERT_NE(srs->GetAuthorityCode("PROJCS"), nullptr);
    EXPECT_STREQ(srs->GetAuthorityCode("PROJCS"), "32619");
    char* wkt = nullptr;
    srs->exportToWkt(&wkt);
    EXPECT_NE(std::string(wkt).find("MLLW"), std::string::npos) << wkt;
    CPLFree(wkt);
    EXPECT_STREQ(ds->GetRasterBand(1)->GetUnitType(), "metre");
    EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "depth of the TIN, metres, positive down, below MLLW");
  }

  // The contours carry the compound CRS too.
  r = runAfm(dir_, "bagiso", "contour bag.afmtin --levels 12 -o bagiso.gpkg", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  {
    GDALAllRegister();
    std::unique_ptr<GDALDataset> ds(
        GDALDataset::Open((dir_ / "bagiso.gpkg").c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    ASSERT_TRUE(ds);
    const OGRSpatialReference* srs = ds->GetLayer(0)->GetSpatialRef();
    ASSERT_NE(srs, nullptr);
    EXPECT_TRUE(srs->IsCompound());
    EXPECT_STREQ(srs->GetAuthorityCode("PROJCS"), "32619");
  }

  // A short run over it: the run's frame and its maps keep the datum.
  writeText(dir_ / "bag.msn",
            "P_state: one\nsensor: real_x(m) 0\nsensor: real_y(m) 0\nsensor: real_u(m/s) 1.0\n"
            "behavior: mission_timer 1\nb_arg: time(s) 60\n"
            "behavior: setpoint 2\nb_arg: depth(m) 1.5\nb_arg: speed(m/s) 1.0\n");
  r = runAfm(dir_, "bagsim", "simulate bag.msn --terrain bag.afmtin -o bagrun", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir_ / "bagrun" / "summary.json"));
  EXPECT_NE(summary["frame"]["crs"]["wkt"].get<std::string>().find("MLLW"), std::string::npos);
  r = runAfm(dir_, "bagmet", "metrics bagrun --truth bag.afmtin --level 12", dir_);
  EXPECT_NE(r.code, 2) << r.err;  // the run's own TIN is not refused
}

}  // namespace
}  // namespace afm::test
