#include "afm/io/GeoTiff.hpp"

#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/io/RunModel.hpp"

namespace afm::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, Closer>;

Dataset open(const std::filesystem::path& p) {
  geo::ensureGdal();
  Dataset ds(GDALDataset::Open(p.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  EXPECT_TRUE(ds) << "cannot open " << p;
  return ds;
}

geo::LocalFrame utm19() {
  geo::LocalFrame f;
  f.crs = geo::Crs::fromUserText("EPSG:32619", "test");
  f.originX = 500000;
  f.originY = 4700000;
  return f;
}

// 3 rows (south → north) × 4 columns (west → east), 2 m cells; value = 100·row + col + 0.5,
// except the NaN at row 1, col 2.
mapping::GridSpec smallGrid() {
  return {10.0, -6.0, 2.0, 3, 4};
}
std::vector<double> smallValues() {
  std::vector<double> v(12);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) v[static_cast<std::size_t>(r * 4 + c)] = 100.0 * r + c + 0.5;
  }
  v[1 * 4 + 2] = kNaN;
  return v;
}

std::vector<float> readFloat(GDALDataset& ds) {
  const int w = ds.GetRasterXSize();
  const int h = ds.GetRasterYSize();
  std::vector<float> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  EXPECT_EQ(ds.GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, px.data(), w, h, GDT_Float32, 0, 0, nullptr), CE_None);
  return px;
}

std::string structure(GDALDataset& ds, const char* key) {
  const char* v = ds.GetMetadataItem(key, "IMAGE_STRUCTURE");
  return v != nullptr ? v : "";
}

TEST(GeoTiff, WritesGeoreferencedFloatGridNorthUp) {
  test::ScratchDir dir;
  const auto path = dir / "depth.tif";
  RasterMeta meta;
  meta.layerName = "mean_depth_m";
  meta.tags = {{"AFM_VERSION", "0.1.0"}, {"level_m", "50"}};
  meta.nodata = -9999;
  meta.type = RasterType::Float32;
  writeGridGeoTiff(path, smallGrid(), smallValues(), utm19(), meta);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"depth.tif"});  // no temporary file, no sidecar

  Dataset ds = open(path);
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetDriver()->GetDescription(), "GTiff");
  ASSERT_EQ(ds->GetRasterXSize(), 4);
  ASSERT_EQ(ds->GetRasterYSize(), 3);
  ASSERT_EQ(ds->GetRasterCount(), 1);
  EXPECT_EQ(ds->GetRasterBand(1)->GetRasterDataType(), GDT_Float32);

  const OGRSpatialReference* srs = ds->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  ASSERT_NE(srs->GetAuthorityCode(nullptr), nullptr);
  EXPECT_STREQ(srs->GetAuthorityCode(nullptr), "32619");

  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_DOUBLE_EQ(gt[0], 500000.0 - 6.0);  // west edge
  EXPECT_DOUBLE_EQ(gt[1], 2.0);
  EXPECT_DOUBLE_EQ(gt[2], 0.0);
  EXPECT_DOUBLE_EQ(gt[3], 4700000.0 + 16.0);  // north edge: south 10 + 3 rows of 2 m
  EXPECT_DOUBLE_EQ(gt[4], 0.0);
  EXPECT_DOUBLE_EQ(gt[5], -2.0);

  int hasNodata = 0;
  EXPECT_DOUBLE_EQ(ds->GetRasterBand(1)->GetNoDataValue(&hasNodata), -9999.0);
  EXPECT_TRUE(hasNodata);

  const std::vector<float> px = readFloat(*ds);
  // The row flip, explicitly: the south-west grid cell is the bottom-left pixel, the
  // north-west one the top-left pixel.
  EXPECT_FLOAT_EQ(px[2 * 4 + 0], 0.5f);
  EXPECT_FLOAT_EQ(px[0 * 4 + 0], 200.5f);
  EXPECT_FLOAT_EQ(px[0 * 4 + 3], 203.5f);
  const std::vector<double> v = smallValues();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      const int gridRow = 2 - i;
      const double expected = gridRow == 1 && j == 2 ? -9999.0 : v[static_cast<std::size_t>(gridRow * 4 + j)];
      EXPECT_FLOAT_EQ(px[static_cast<std::size_t>(i * 4 + j)], static_cast<float>(expected))
          << "pixel row " << i << " col " << j;
    }
  }
  // The geotransform puts each pixel's centre on its grid cell's centre.
  const mapping::GridSpec g = smallGrid();
  const Point2 sw = g.centre({0, 0});
  const double pixX = (500000 + sw.east - gt[0]) / gt[1];
  const double pixY = (4700000 + sw.north - gt[3]) / gt[5];
  EXPECT_DOUBLE_EQ(pixX, 0.5);
  EXPECT_DOUBLE_EQ(pixY, 2.5);

  EXPECT_STREQ(ds->GetMetadataItem("AFM_VERSION"), "0.1.0");
  EXPECT_STREQ(ds->GetMetadataItem("level_m"), "50");
  EXPECT_STREQ(ds->GetMetadataItem("LAYER"), "mean_depth_m");
  EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "mean_depth_m");

  EXPECT_EQ(structure(*ds, "COMPRESSION"), "DEFLATE");
  EXPECT_EQ(structure(*ds, "PREDICTOR"), "3");
  int bx = 0;
  int by = 0;
  ds->GetRasterBand(1)->GetBlockSize(&bx, &by);
  EXPECT_EQ(bx, 256);
  EXPECT_EQ(by, 256);
  EXPECT_NE(structure(*ds, "LAYOUT"), "COG");
}

TEST(GeoTiff, WritesUInt16WithNodataForNaN) {
  test::ScratchDir dir;
  const auto path = dir / "visits.tif";
  RasterMeta meta;
  meta.layerName = "visits";
  meta.nodata = 0;
  meta.type = RasterType::UInt16;
  std::vector<double> v = {1, 2, 3.4, 70000, kNaN, 6, 7, 8, 9, 10, 11, 12};
  writeGridGeoTiff(path, smallGrid(), v, utm19(), meta);
  Dataset ds = open(path);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetRasterBand(1)->GetRasterDataType(), GDT_UInt16);
  std::vector<std::uint16_t> px(12);
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 4, 3, px.data(), 4, 3, GDT_UInt16, 0, 0, nullptr), CE_None);
  // Bottom pixel row = grid row 0: rounded, clamped; top row = grid row 2.
  EXPECT_EQ(px[8], 1);
  EXPECT_EQ(px[9], 2);
  EXPECT_EQ(px[10], 3);
  EXPECT_EQ(px[11], 65535);
  EXPECT_EQ(px[4], 0);  // grid (1, 0) was NaN
  EXPECT_EQ(px[0], 9);
  EXPECT_EQ(px[3], 12);
  EXPECT_EQ(structure(*ds, "COMPRESSION"), "DEFLATE");
  EXPECT_EQ(structure(*ds, "PREDICTOR"), "2");
}

TEST(GeoTiff, NoInfinityReachesTheFile) {
  test::ScratchDir dir;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> v = {1, inf, -inf, 1e300, -1e39, 6, 7, 8, 9, 10, 11, 12};
  RasterMeta meta;
  meta.nodata = -9999;
  writeGridGeoTiff(dir / "f.tif", smallGrid(), v, utm19(), meta);
  Dataset f = open(dir / "f.tif");
  ASSERT_TRUE(f);
  const auto px = readFloat(*f);
  for (const float p : px) EXPECT_TRUE(std::isfinite(p)) << p;
  // Bottom pixel row = grid row 0.
  EXPECT_EQ(px[8], 1.0F);
  for (int i = 9; i < 12; ++i) EXPECT_EQ(px[static_cast<std::size_t>(i)], -9999.0F) << i;
  EXPECT_EQ(px[4], -9999.0F);  // -1e39 is beyond float's range
  meta.type = RasterType::UInt16;
  meta.nodata = 0;
  writeGridGeoTiff(dir / "u.tif", smallGrid(), v, utm19(), meta);
  Dataset u = open(dir / "u.tif");
  ASSERT_TRUE(u);
  std::vector<std::uint16_t> q(12);
  ASSERT_EQ(u->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 4, 3, q.data(), 4, 3, GDT_UInt16, 0, 0, nullptr), CE_None);
  EXPECT_EQ(q[8], 1);
  EXPECT_EQ(q[9], 0);       // +inf: nodata, not 65535
  EXPECT_EQ(q[10], 0);      // -inf
  EXPECT_EQ(q[11], 65535);  // 1e300 is finite: clamped as before
}

TEST(GeoTiff, WritesCloudOptimisedGeoTiff) {
  test::ScratchDir dir;
  const auto path = dir / "cog.tif";
  RasterMeta meta;
  meta.layerName = "mean_depth_m";
  meta.tags = {{"mission", "m1"}};
  meta.nodata = kNaN;
  meta.type = RasterType::Float32;
  meta.cog = true;
  writeGridGeoTiff(path, smallGrid(), smallValues(), utm19(), meta);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"cog.tif"});
  Dataset ds = open(path);
  ASSERT_TRUE(ds);
  EXPECT_EQ(structure(*ds, "LAYOUT"), "COG");
  EXPECT_EQ(structure(*ds, "COMPRESSION"), "DEFLATE");
  EXPECT_EQ(structure(*ds, "PREDICTOR"), "3");
  EXPECT_STREQ(ds->GetMetadataItem("mission"), "m1");
  EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "mean_depth_m");
  int hasNodata = 0;
  EXPECT_TRUE(std::isnan(ds->GetRasterBand(1)->GetNoDataValue(&hasNodata)));
  EXPECT_TRUE(hasNodata);
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_DOUBLE_EQ(gt[0], 499994.0);
  EXPECT_DOUBLE_EQ(gt[3], 4700016.0);
  ASSERT_NE(ds->GetSpatialRef(), nullptr);
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32619");
  const std::vector<float> px = readFloat(*ds);
  EXPECT_FLOAT_EQ(px[8], 0.5f);    // bottom-left = south-west cell
  EXPECT_FLOAT_EQ(px[0], 200.5f);  // top-left = north-west cell
  EXPECT_TRUE(std::isnan(px[1 * 4 + 2]));
}

TEST(GeoTiff, CogOfALargerGridHasOverviews) {
  test::ScratchDir dir;
  const auto path = dir / "big.tif";
  const mapping::GridSpec grid{0, 0, 1, 600, 700};
  std::vector<double> v(grid.cellCount());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i % 977);
  RasterMeta meta;
  meta.layerName = "visits";
  meta.nodata = 65535;
  meta.type = RasterType::UInt16;
  meta.cog = true;
  writeGridGeoTiff(path, grid, v, utm19(), meta);
  Dataset ds = open(path);
  ASSERT_TRUE(ds);
  EXPECT_EQ(structure(*ds, "LAYOUT"), "COG");
  EXPECT_GT(ds->GetRasterBand(1)->GetOverviewCount(), 0);
  EXPECT_EQ(structure(*ds, "PREDICTOR"), "2");
  int bx = 0;
  int by = 0;
  ds->GetRasterBand(1)->GetBlockSize(&bx, &by);
  EXPECT_EQ(bx, 256);
  EXPECT_EQ(by, 256);
}

TEST(GeoTiff, OverwritesAnExistingFile) {
  test::ScratchDir dir;
  const auto path = dir / "depth.tif";
  RasterMeta meta;
  meta.layerName = "a";
  meta.nodata = -1;
  writeGridGeoTiff(path, smallGrid(), std::vector<double>(12, 1.0), utm19(), meta);
  writeGridGeoTiff(path, smallGrid(), std::vector<double>(12, 2.0), utm19(), meta);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"depth.tif"});
  Dataset ds = open(path);
  ASSERT_TRUE(ds);
  EXPECT_FLOAT_EQ(readFloat(*ds)[5], 2.0f);
}

TEST(GeoTiff, MissingDirectoryGivesIoErrorAndNoFile) {
  test::ScratchDir dir;
  const auto path = dir / "missing" / "depth.tif";
  RasterMeta meta;
  meta.nodata = -9999;
  for (bool cog : {false, true}) {
    meta.cog = cog;
    try {
      writeGridGeoTiff(path, smallGrid(), smallValues(), utm19(), meta);
      FAIL() << "expected IoError";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_EQ(e.code(), ExitCode::Io);
    }
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(dir.files().empty());
}

TEST(GeoTiff, RejectsMismatchedValuesAndBadNodata) {
  test::ScratchDir dir;
  RasterMeta meta;
  meta.nodata = -9999;
  EXPECT_THROW(writeGridGeoTiff(dir / "a.tif", smallGrid(), std::vector<double>(11), utm19(), meta), Error);
  meta.type = RasterType::UInt16;  // -9999 does not fit
  EXPECT_THROW(writeGridGeoTiff(dir / "a.tif", smallGrid(), smallValues(), utm19(), meta), UsageError);
  EXPECT_TRUE(dir.files().empty());
}

TEST(GeoTiff, ARunsDepthLayerNamesWhatItsDepthsAreBelow) {
  const geo::Crs utm = geo::Crs::fromUserText("EPSG:32619", "test");
  const geo::Crs mllw = geo::Crs::fromUserText("EPSG:32619+5866", "test");
  const std::string what = "mean filtered bottom depth per cell";
  // A simulated run: the TIN's datum, as depthBandDescription says.
  EXPECT_EQ(runDepthBandDescription(what, utm, std::nullopt), depthBandDescription(what, utm));
  EXPECT_EQ(runDepthBandDescription(what, mllw, std::nullopt), what + ", metres, positive down, below MLLW");
  // A vehicle's log without a tide file: below the surface as sounded, whatever the CRS names.
  ImportedLog log;
  log.logPath = "log.csv";
  for (const geo::Crs& crs : {utm, mllw}) {
    EXPECT_EQ(runDepthBandDescription(what, crs, log),
              what + " below the water surface when sounded (not reduced to a datum), metres, positive down");
  }
  // Reduced by a tide file: below its datum, named when the CRS names it.
  log.tidePath = "gauge.csv";
  EXPECT_EQ(runDepthBandDescription(what, utm, log),
            what + " below the chart datum of the tide heights, metres, positive down");
  EXPECT_EQ(runDepthBandDescription(what, mllw, log), what + ", metres, positive down, below MLLW");
}

}  // namespace
}  // namespace afm::io
