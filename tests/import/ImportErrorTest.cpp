// Bad inputs to afm import: each throws the documented afm error type, with a message that
// names the file (and the line, for text), as docs/errors.md lists them.
#include <gdal_priv.h>

#include <memory>
#include <string>
#include <vector>

#include "EndlessLine.hpp"
#include "ImportTestUtil.hpp"
#include "TestSupport.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::test {
namespace {

using terrain::ImportOptions;
using terrain::importTin;

//! The message of the error importTin throws for `path` (with --s-srs EPSG:32619 unless null).
template <typename E>
std::string importError(const std::filesystem::path& path, const char* sourceSrs = "EPSG:32619") {
  const ImportOptions o = optionsFor(path, sourceSrs);
  return thrownMessage<E>([&] { (void)importTin(o); });
}

TEST(ImportErrors, MalformedLineIsAParseErrorNamingFileAndLine) {
  ScratchDir dir;
  const auto path = dir / "malformed.csv";
  writeText(path, "x,y,z\n0,0,1\n10,0,2\n0,10,abc\n10,10,4\n");
  EXPECT_EQ(importError<ParseError>(path), path.string() + ":4: z value 'abc' is not a number");

  // With --skip-bad-lines it is counted instead, and the rest imports.
  auto o = optionsFor(path);
  o.skipBadLines = true;
  const auto result = importTin(o);
  EXPECT_EQ(result.report.at("inputs")[0].at("rejected").at("malformed_lines"), 1);
  EXPECT_EQ(result.report.at("vertices"), 3);
}

TEST(ImportErrors, ARasterOfTenToTheSixSquaredCellsIsRefusedBeforeACellIsRead) {
  ScratchDir dir;
  // A VRT of 10^6 x 10^6 cells is a few hundred bytes: reading it would take 10^12 cells.
  const auto path = dir / "huge.vrt";
  writeText(path,
            "<VRTDataset rasterXSize=\"1000000\" rasterYSize=\"1000000\">\n"
            "  <GeoTransform>500000, 1, 0, 4600000, 0, -1</GeoTransform>\n"
            "  <VRTRasterBand dataType=\"Float32\" band=\"1\"><NoDataValue>-9999</NoDataValue></VRTRasterBand>\n"
            "</VRTDataset>\n");
  EXPECT_EQ(importError<UsageError>(path),
            path.string() +
                " is 1000000 × 1000000 cells, more than the 100000000 afm imports from a raster; cut it to the area "
                "needed or coarsen it first (gdal_translate -srcwin or -tr)");
}

TEST(ImportErrors, ATenGigabyteLineIsAParseErrorAfterAboutAMebibyteRead) {
  ScratchDir dir;
  EndlessLine line(dir / "endless.xyz", "0 0 1\n10 0 2\n");
  EXPECT_EQ(
      importError<ParseError>(line.path()),
      line.path().string() + ":3: the line is longer than 1048576 bytes, the longest afm reads; is this a text file?");
  EXPECT_LT(line.written(), 8U << 20);
}

TEST(ImportErrors, DecimalCommasAreAParseErrorNamingFileAndLine) {
  ScratchDir dir;
  // In the depth only (as docs/errors.md shows it), from the first line on.
  const auto depth = dir / "depth-comma.xyz";
  writeText(depth, "0.0 0.0 3,5\n10.0 0.0 4,0\n0.0 10.0 2,5\n");
  EXPECT_EQ(importError<ParseError>(depth),
            depth.string() +
                ":1: z value '3,5' has a decimal comma; afm reads numbers with a decimal point, whatever the locale");
  // In every column, blank-separated.
  const auto all = dir / "all-comma.xyz";
  writeText(all, "0,5 0,5 3,5\n10,5 0,5 4,5\n");
  EXPECT_EQ(importError<ParseError>(all),
            all.string() +
                ":1: x value '0,5' has a decimal comma; afm reads numbers with a decimal point, whatever the locale");
  // Semicolon-separated after a header, on line 3.
  const auto semi = dir / "semicolon-comma.csv";
  writeText(semi, "x;y;z\n0.5;0.5;3.5\n10,5;0,5;4,5\n");
  EXPECT_EQ(importError<ParseError>(semi),
            semi.string() +
                ":3: x value '10,5' has a decimal comma; afm reads numbers with a decimal point, whatever the locale");
}

TEST(ImportErrors, TwoColumnLineIsAParseErrorNamingFileAndLine) {
  ScratchDir dir;
  const auto later = dir / "two-later.csv";
  writeText(later, "x,y,z\n0,0,1\n10,0,2\n5,5\n0,10,3\n");
  EXPECT_EQ(importError<ParseError>(later),
            later.string() + ":4: the line has 2 comma-separated columns, but column 3 is needed for x, y and z");
  // On the first line, a line of two numbers is data with a column missing, not a header.
  const auto first = dir / "two-first.xyz";
  writeText(first, "1.0 2.0\n0 0 1\n");
  EXPECT_EQ(importError<ParseError>(first),
            first.string() + ":1: the line has 2 blank-separated columns, but column 3 is needed for x, y and z");
}

TEST(ImportErrors, NanDepthIsAParseErrorNamingFileAndLine) {
  ScratchDir dir;
  for (const char* value : {"nan", "NaN", "inf"}) {
    const auto path = dir / (std::string("depth-") + value + ".xyz");
    writeText(path, std::string("0 0 1\n10 0 2\n\n0 10 ") + value + "\n10 10 3\n");
    EXPECT_EQ(importError<ParseError>(path), path.string() + ":4: z value '" + value +
                                                 "' is not a finite number; remove the line or use skip_bad_lines");
  }
  // A NaN coordinate is as bad as a NaN depth.
  const auto coord = dir / "coord-nan.xyz";
  writeText(coord, "0 0 1\nnan 0 2\n");
  EXPECT_EQ(importError<ParseError>(coord),
            coord.string() + ":2: x value 'nan' is not a finite number; remove the line or use skip_bad_lines");
}

TEST(ImportErrors, EmptyFilesAreParseErrorsNamingTheFile) {
  ScratchDir dir;
  const auto empty = dir / "empty.xyz";
  writeText(empty, "");
  EXPECT_EQ(importError<ParseError>(empty),
            empty.string() + " holds no points; give a file with one x, y, z point a line");
  // Comments and a header only: still no points.
  const auto headerOnly = dir / "header-only.csv";
  writeText(headerOnly, "# crs: EPSG:32619\nx,y,z\n\n");
  EXPECT_EQ(importError<ParseError>(headerOnly),
            headerOnly.string() + " holds no points; give a file with one x, y, z point a line");
  // An empty file of a GDAL format.
  const auto tif = dir / "empty.tif";
  writeText(tif, "");
  const auto msg = importError<ParseError>(tif);
  EXPECT_NE(msg.find(tif.string()), std::string::npos) << msg;
}

TEST(ImportErrors, MissingFilesAreIoErrorsNamingTheFile) {
  ScratchDir dir;
  const auto text = dir / "missing.xyz";
  EXPECT_EQ(importError<IoError>(text), "cannot open '" + text.string() + "': no such file");
  const auto raster = dir / "missing.bag";
  EXPECT_EQ(importError<IoError>(raster), "cannot open '" + raster.string() + "': no such file");
  // A polygon file for --clip that is not there.
  const auto good = dir / "good.xyz";
  writeText(good, "0 0 1\n10 0 2\n0 10 3\n");
  auto o = optionsFor(good);
  o.clip = {(dir / "water.gpkg").string() + ":DEPARE"};
  const auto msg = thrownMessage<IoError>([&] { (void)importTin(o); });
  EXPECT_NE(msg.find((dir / "water.gpkg").string()), std::string::npos) << msg;
}

TEST(ImportErrors, CollinearPointsAreAGeometryErrorNamingTheFile) {
  ScratchDir dir;
  const auto path = dir / "collinear.xyz";
  writeText(path, "0 0 1\n10 10 2\n20 20 3\n30 30 4\n10 10 5\n");
  const auto msg = importError<GeometryError>(path);
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("one line"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4 distinct points"), std::string::npos) << msg;  // the repeated (10, 10) merged

  const auto two = dir / "two-points.xyz";
  writeText(two, "0 0 1\n10 10 2\n0 0 3\n");
  const auto fewMsg = importError<GeometryError>(two);
  EXPECT_NE(fewMsg.find(two.string()), std::string::npos) << fewMsg;
  EXPECT_NE(fewMsg.find("only 2 distinct points"), std::string::npos) << fewMsg;
}

//! Writes a 4 x 3 GeoTIFF of depths, with or without a CRS. Cell (row r, column c) holds
//! 10 r + c + 1, except the nodata cell (1, 2).
void writeGeoTiff(const std::filesystem::path& path, bool withCrs) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  struct Closer {
    void operator()(GDALDataset* d) const { GDALClose(d); }
  };
  std::unique_ptr<GDALDataset, Closer> ds(driver->Create(path.c_str(), 4, 3, 1, GDT_Float32, nullptr));
  ASSERT_NE(ds, nullptr);
  double gt[6] = {330000.0, 10.0, 0.0, 4690030.0, 0.0, -10.0};
  ASSERT_EQ(ds->SetGeoTransform(gt), CE_None);
  if (withCrs) {
    OGRSpatialReference srs;
    srs.importFromEPSG(32619);
    ASSERT_EQ(ds->SetSpatialRef(&srs), CE_None);
  }
  std::vector<float> cells(12);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) cells[static_cast<std::size_t>(r * 4 + c)] = static_cast<float>(10 * r + c + 1);
  }
  cells[1 * 4 + 2] = -9999.0F;
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(-9999.0);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, 4, 3, cells.data(), 4, 3, GDT_Float32, 0, 0), CE_None);
}

TEST(ImportErrors, RasterWithoutCrsNeedsSSrs) {
  ScratchDir dir;
  const auto path = dir / "no-crs.tif";
  writeGeoTiff(path, false);
  EXPECT_EQ(importError<CrsError>(path, nullptr),
            path.string() + " carries no CRS; give its CRS with source_srs (for example source_srs EPSG:32619)");

  // With --s-srs it imports: cell centres, nodata left out, depths as stored (positive down).
  const auto result = importTin(optionsFor(path));
  expectValidTin(result.tin, path.string());
  EXPECT_EQ(result.report.at("crs").at("code"), "EPSG:32619");
  EXPECT_EQ(result.report.at("vertices"), 11);
  EXPECT_EQ(result.report.at("inputs")[0].at("rejected").at("nodata_cells"), 1);
  EXPECT_EQ(result.report.at("bounds_map").at("x"), nlohmann::json({330005.0, 330035.0}));
  EXPECT_EQ(result.report.at("bounds_map").at("y"), nlohmann::json({4690005.0, 4690025.0}));
  EXPECT_EQ(result.report.at("depth_range_m"), nlohmann::json({1.0, 24.0}));
  terrain::TinTerrain terrain(result.tin);
  const auto& f = result.tin.frame;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (r == 1 && c == 2) continue;
      terrain::TerrainHint hint;
      const auto d =
          terrain.depthAt(4690030.0 - 10.0 * (r + 0.5) - f.originY, 330000.0 + 10.0 * (c + 0.5) - f.originX, hint);
      ASSERT_TRUE(d.has_value()) << "cell " << r << "," << c;
      EXPECT_NEAR(*d, 10 * r + c + 1, 1e-9) << "cell " << r << "," << c;
    }
  }

  // A raster with its own CRS needs no --s-srs.
  const auto withCrs = dir / "utm.tif";
  writeGeoTiff(withCrs, true);
  EXPECT_EQ(importTin(optionsFor(withCrs, nullptr)).report.at("crs").at("code"), "EPSG:32619");
}

TEST(ImportErrors, CrsProblems) {
  ScratchDir dir;
  const auto path = dir / "good.xyz";
  writeText(path, "0 0 1\n10 0 2\n0 10 3\n");
  // A text file without a '# crs:' line and no --s-srs.
  EXPECT_EQ(importError<CrsError>(path, nullptr),
            path.string() + " carries no CRS; give its CRS with source_srs (for example source_srs EPSG:32619)");
  // An unknown --s-srs.
  EXPECT_NE(importError<CrsError>(path, "EPSG:999999").find("'EPSG:999999'"), std::string::npos);
  // An unknown '# crs:' line names the file.
  const auto badLine = dir / "bad-crs.xyz";
  writeText(badLine, "# crs: EPSG:999999\n0 0 1\n10 0 2\n0 10 3\n");
  EXPECT_NE(importError<CrsError>(badLine, nullptr).find(badLine.string()), std::string::npos);
  // A geographic --t-srs is a usage error (docs/errors.md).
  auto o = optionsFor(path);
  o.targetSrs = "EPSG:4326";
  const auto msg = thrownMessage<UsageError>([&] { (void)importTin(o); });
  EXPECT_NE(msg.find("target_srs 'EPSG:4326' is not a projected CRS"), std::string::npos) << msg;
}

TEST(ImportErrors, FileThatGdalCannotReadIsAParseError) {
  ScratchDir dir;
  const auto path = dir / "notes.bag";
  writeText(path, "this is not a BAG file\n");
  const auto msg = importError<ParseError>(path);
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
}

}  // namespace
}  // namespace afm::test
