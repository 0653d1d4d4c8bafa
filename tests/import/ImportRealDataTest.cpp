// The bundled surveys through afm import: the Portsmouth BAG, the Boston chart points with
// their water and land polygons, and Lake 227. Each test imports once and checks the TIN
// against the input read independently (GDAL for the BAG, plain parsing for the CSVs, PROJ
// for Lake 227's reprojection).
#include <gdal_priv.h>
#include <ogrsf_frmts.h>
#include <proj.h>

#include <memory>
#include <string>
#include <vector>

#include "ImportTestUtil.hpp"
#include "TestSupport.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::test {
namespace {

using terrain::ImportOptions;
using terrain::importTin;
using terrain::Tin;

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr openDataset(const std::filesystem::path& path, unsigned kind) {
  GDALAllRegister();
  return DatasetPtr(
      static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), kind | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
}

// --- polygons, read with OGR and tested with an even-odd rule of the test's own ---------------

struct TestPolygon {
  std::vector<std::vector<MapPoint>> rings;
  Bounds box;
};

std::vector<TestPolygon> readLayerPolygons(const std::filesystem::path& gpkg, const char* layerName) {
  std::vector<TestPolygon> out;
  auto ds = openDataset(gpkg, GDAL_OF_VECTOR);
  EXPECT_NE(ds, nullptr) << gpkg;
  if (!ds) return out;
  OGRLayer* layer = ds->GetLayerByName(layerName);
  EXPECT_NE(layer, nullptr) << layerName;
  if (layer == nullptr) return out;
  auto add = [&](const OGRPolygon* p) {
    TestPolygon poly;
    for (const OGRLinearRing* r : *p) {
      std::vector<MapPoint> ring;
      for (const auto& pt : *r) {
        ring.push_back({pt.getX(), pt.getY(), 0});
        poly.box.add(pt.getX(), pt.getY());
      }
      poly.rings.push_back(std::move(ring));
    }
    out.push_back(std::move(poly));
  };
  for (auto& feature : *layer) {
    const OGRGeometry* g = feature->GetGeometryRef();
    if (g == nullptr) continue;
    const auto t = wkbFlatten(g->getGeometryType());
    if (t == wkbPolygon) add(g->toPolygon());
    if (t == wkbMultiPolygon) {
      for (const OGRPolygon* p : *g->toMultiPolygon()) add(p);
    }
  }
  return out;
}

bool inside(const std::vector<TestPolygon>& polygons, double x, double y) {
  for (const auto& p : polygons) {
    if (x < p.box.minX || x > p.box.maxX || y < p.box.minY || y > p.box.maxY) continue;
    bool in = false;
    for (const auto& ring : p.rings) {
      for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const MapPoint& a = ring[i];
        const MapPoint& b = ring[j];
        if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
      }
    }
    if (in) return true;
  }
  return false;
}

// --- Portsmouth Harbor BAG ---------------------------------------------------------------------

TEST(ImportRealData, PortsmouthBagDepthsCrsAndBounds) {
  const auto bag = dataDir() / "portsmouth_harbor_sh2007" / "sh2007.bag";

  // The BAG read with GDAL: every valid cell centre of band 1 (elevation, so depth = -z).
  std::vector<MapPoint> cells;
  Bounds extent, expectedBounds;
  double minDepth = INFINITY, maxDepth = -INFINITY;
  {
    // GDAL warns that the BAG's corner points disagree with its resolution; keep that off stderr.
    CPLPushErrorHandler(CPLQuietErrorHandler);
    auto ds = openDataset(bag, GDAL_OF_RASTER);
    CPLPopErrorHandler();
    ASSERT_NE(ds, nullptr) << bag;
    double gt[6];
    ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
    GDALRasterBand* band = ds->GetRasterBand(1);
    int hasNodata = 0;
    const double nodata = band->GetNoDataValue(&hasNodata);
    ASSERT_NE(hasNodata, 0);
    const int nx = ds->GetRasterXSize();
    const int ny = ds->GetRasterYSize();
    extent.add(gt[0], gt[3]);
    extent.add(gt[0] + nx * gt[1] + ny * gt[2], gt[3] + nx * gt[4] + ny * gt[5]);
    std::vector<double> grid(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
    ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, nx, ny, grid.data(), nx, ny, GDT_Float64, 0, 0), CE_None);
    for (int r = 0; r < ny; ++r) {
      for (int c = 0; c < nx; ++c) {
        const double v = grid[static_cast<std::size_t>(r) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(c)];
        if (v == nodata || !std::isfinite(v)) continue;
        const double px = c + 0.5;  // GDAL's geotransform gives cell corners; soundings are centres
        const double py = r + 0.5;
        const MapPoint p{gt[0] + px * gt[1] + py * gt[2], gt[3] + px * gt[4] + py * gt[5], -v};
        cells.push_back(p);
        expectedBounds.add(p.x, p.y);
        minDepth = std::min(minDepth, p.depth);
        maxDepth = std::max(maxDepth, p.depth);
      }
    }
  }
  ASSERT_GT(cells.size(), 600000U);  // 69 % of 841 x 1246

  auto result = importTin(optionsFor(bag, nullptr));
  const auto& report = result.report;
  expectValidTin(result.tin, bag.string());
  // UTM 19N with the BAG's vertical datum: the TIN's CRS is compound, its horizontal part EPSG:32619.
  EXPECT_EQ(result.tin.frame.crs.horizontal().authorityCode(), "EPSG:32619");
  EXPECT_EQ(result.tin.frame.crs.verticalName(), "MLLW depth");
  EXPECT_EQ(report.at("crs").at("vertical"), "MLLW depth");
  EXPECT_NE(result.tin.frame.crs.wkt().find("COMPOUNDCRS["), std::string::npos);
  EXPECT_TRUE(result.tin.frame.crs.isProjected());
  EXPECT_EQ(report.at("inputs")[0].at("driver"), "BAG");
  EXPECT_EQ(report.at("inputs")[0].at("z_positive"), "up");
  EXPECT_EQ(report.at("points"), cells.size());
  EXPECT_EQ(report.at("merged_duplicates").at("count"), 0);
  EXPECT_EQ(result.tin.vertices.size(), cells.size());
  EXPECT_EQ(report.at("masked_triangles").at("total"), 0);

  // Bounds: those of the valid cells, inside the raster's extent.
  expectBoundsMap(report, expectedBounds);
  EXPECT_GE(expectedBounds.minX, extent.minX);
  EXPECT_LE(expectedBounds.maxX, extent.maxX);
  EXPECT_GE(expectedBounds.minY, extent.minY);
  EXPECT_LE(expectedBounds.maxY, extent.maxY);
  EXPECT_NEAR(report.at("depth_range_m")[0].get<double>(), minDepth, 6e-4);
  EXPECT_NEAR(report.at("depth_range_m")[1].get<double>(), maxDepth, 6e-4);
  EXPECT_GT(minDepth, 9.0);  // the data's elevations are -9.5 to -19.5 m
  EXPECT_LT(maxDepth, 20.0);

  const auto expected = expectShoalest(std::move(cells));
  EXPECT_EQ(expected.merged, 0U);
  terrain::TinTerrain terrain(std::move(result.tin));
  std::size_t viaDepthAt = 0;
  expectDepthsAtInputs(terrain, expected, 20070517U, 100, 0.0, viaDepthAt);
  EXPECT_EQ(viaDepthAt, 100U);  // nothing is masked, so depthAt answers everywhere
}

// --- Boston Harbor chart points, clipped to the water ---------------------------------------

TEST(ImportRealData, BostonChartPointsClippedToWaterAndOffLand) {
  const auto dir = dataDir() / "boston_harbor_enc";
  const auto points = dir / "boston_harbor_enc_points_utm19n.xyz";
  const auto layers = dir / "boston_harbor_enc_layers_utm19n.gpkg";

  std::vector<MapPoint> input;
  Bounds expectedBounds;
  for (const auto& row : readCsv(points, false)) {
    ASSERT_EQ(row.size(), 5U);
    input.push_back({number(row[0]), number(row[1]), number(row[2])});
    expectedBounds.add(input.back().x, input.back().y);
  }
  ASSERT_EQ(input.size(), 25780U);

  ImportOptions o = optionsFor(points, "EPSG:32619");
  o.clip = {layers.string() + ":DEPARE", layers.string() + ":DRGARE"};
  o.exclude = {layers.string() + ":LNDARE"};
  auto result = importTin(o);
  const auto& report = result.report;
  const Tin& tin = result.tin;
  expectValidTin(tin, points.string());
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32619");
  EXPECT_EQ(report.at("points"), input.size());
  expectBoundsMap(report, expectedBounds);

  const auto expected = expectShoalest(input);
  EXPECT_EQ(report.at("merged_duplicates").at("count"), expected.merged);
  EXPECT_EQ(report.at("merged_duplicates").at("rule"), "shoalest");
  EXPECT_GT(expected.merged, 0U);  // contour and dredged-area vertices repeat: the rule matters here
  EXPECT_EQ(tin.vertices.size(), expected.distinct);

  // The masks: some triangles are outside the water, some on land, but not all.
  const auto& masked = report.at("masked_triangles");
  EXPECT_GT(masked.at("outside_clip").get<std::uint64_t>(), 0U);
  EXPECT_GT(masked.at("excluded").get<std::uint64_t>(), 0U);
  EXPECT_EQ(masked.at("total").get<std::size_t>(), tin.maskedCount());
  EXPECT_LT(tin.maskedCount(), tin.triangles.size() / 2);

  // Each triangle's mask agrees with where its centroid lies, tested against the polygons
  // read here: no unmasked centroid on land, every unmasked one in the water.
  const auto land = readLayerPolygons(layers, "LNDARE");
  auto water = readLayerPolygons(layers, "DEPARE");
  const auto dredged = readLayerPolygons(layers, "DRGARE");
  water.insert(water.end(), dredged.begin(), dredged.end());
  ASSERT_FALSE(land.empty());
  ASSERT_FALSE(water.empty());
  std::size_t unmaskedOnLand = 0, unmaskedOutsideWater = 0, wrongExcluded = 0, wrongOutside = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const auto& tri = tin.triangles[t];
    double n = 0, e = 0;
    for (auto v : tri) {
      n += tin.vertices[static_cast<std::size_t>(v)].north;
      e += tin.vertices[static_cast<std::size_t>(v)].east;
    }
    const double x = e / 3.0 + tin.frame.originX;
    const double y = n / 3.0 + tin.frame.originY;
    const bool onLand = inside(land, x, y);
    const bool inWater = inside(water, x, y);
    const std::uint8_t m = tin.mask[t];
    if (m == 0 && onLand) ++unmaskedOnLand;
    if (m == 0 && !inWater) ++unmaskedOutsideWater;
    if (((m & terrain::kMaskExcluded) != 0) != onLand) ++wrongExcluded;
    if (((m & terrain::kMaskOutsideClip) != 0) != !inWater) ++wrongOutside;
    EXPECT_EQ(m & terrain::kMaskLongEdge, 0) << "no --max-edge-m was given";
  }
  EXPECT_EQ(unmaskedOnLand, 0U);
  EXPECT_EQ(unmaskedOutsideWater, 0U);
  EXPECT_EQ(wrongExcluded, 0U);
  EXPECT_EQ(wrongOutside, 0U);

  // Depths at 100 input points: the vertex holds the shoalest of the soundings there.
  terrain::TinTerrain terrain(std::move(result.tin));
  std::size_t viaDepthAt = 0;
  expectDepthsAtInputs(terrain, expected, 19U, 100, 0.0, viaDepthAt);
  EXPECT_GT(viaDepthAt, 50U);

  // And every merged position, since 100 random points may miss them: the shoalest is kept,
  // which differs from the first given for some of them.
  std::vector<MapPoint> sorted = expected.points;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const MapPoint& a, const MapPoint& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  std::size_t groups = 0, firstIsNotShoalest = 0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i + 1;
    double shoal = sorted[i].depth;
    while (j < sorted.size() && sorted[j].x == sorted[i].x && sorted[j].y == sorted[i].y) {
      shoal = std::min(shoal, sorted[j].depth);
      ++j;
    }
    if (j - i > 1) {
      ++groups;
      if (sorted[i].depth != shoal) ++firstIsNotShoalest;  // stable sort: [i] is the first in the file
      const auto& frame = terrain.tin().frame;
      const std::int64_t v = vertexAt(terrain, sorted[i].y - frame.originY, sorted[i].x - frame.originX, 0.0);
      ASSERT_GE(v, 0) << "merged position (" << sorted[i].x << ", " << sorted[i].y << ") is no vertex";
      EXPECT_EQ(terrain.tin().vertices[static_cast<std::size_t>(v)].depth, shoal)
          << "merged position (" << sorted[i].x << ", " << sorted[i].y << ")";
    }
    i = j;
  }
  EXPECT_GT(groups, 0U);
  EXPECT_GT(firstIsNotShoalest, 0U) << "no merged position tells the shoalest rule from 'first'";
}

// --- Lake 227, geographic with negative depths ------------------------------------------------

TEST(ImportRealData, Lake227ReprojectedToUtm15) {
  const auto csv = dataDir() / "ela_lake227" / "227_LA.csv";
  const auto rows = readCsv(csv, true);
  ASSERT_EQ(rows.size(), 1039U);

  // Reproject with PROJ here: latitude, longitude on WGS 84 to UTM 15N, in GIS order.
  PJ_CONTEXT* ctx = proj_context_create();
  PJ* raw = proj_create_crs_to_crs(ctx, "EPSG:4326", "EPSG:32615", nullptr);
  ASSERT_NE(raw, nullptr);
  PJ* pj = proj_normalize_for_visualization(ctx, raw);
  proj_destroy(raw);
  ASSERT_NE(pj, nullptr);
  std::vector<MapPoint> input;
  Bounds expectedBounds;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 3U);
    const double lat = number(row[0]);
    const double lon = number(row[1]);
    const double z = number(row[2]);
    ASSERT_LT(z, 0.0) << "Lake 227 gives depths as negative numbers";
    const PJ_COORD c = proj_trans(pj, PJ_FWD, proj_coord(lon, lat, 0, 0));
    input.push_back({c.xy.x, c.xy.y, -z});
    expectedBounds.add(c.xy.x, c.xy.y);
  }
  proj_destroy(pj);
  proj_context_destroy(ctx);

  ImportOptions o = optionsFor(csv, "EPSG:4326");
  o.zPositive = terrain::ZPositive::Up;
  o.maxEdgeM = 60.0;
  auto result = importTin(o);
  const auto& report = result.report;
  const Tin& tin = result.tin;
  expectValidTin(tin, csv.string());
  EXPECT_EQ(report.at("crs").at("code"), "EPSG:32615");
  EXPECT_EQ(tin.frame.crs.authorityCode(), "EPSG:32615");
  EXPECT_EQ(report.at("inputs")[0].at("columns"), nlohmann::json({2, 1, 3}));  // x = lon, y = lat
  EXPECT_EQ(report.at("points"), rows.size());
  expectBoundsMap(report, expectedBounds);
  // Where the lake is: UTM 15N around 93.74 W, 49.66 N.
  EXPECT_GT(expectedBounds.minX, 400000.0);
  EXPECT_LT(expectedBounds.maxX, 500000.0);
  EXPECT_GT(expectedBounds.minY, 5480000.0);
  EXPECT_LT(expectedBounds.maxY, 5520000.0);
  EXPECT_NEAR(report.at("depth_range_m")[0].get<double>(), 0.5, 0.1);
  EXPECT_NEAR(report.at("depth_range_m")[1].get<double>(), 11.1, 0.1);

  const auto expected = expectShoalest(input);
  EXPECT_EQ(report.at("merged_duplicates").at("count"), expected.merged);
  EXPECT_EQ(tin.vertices.size(), expected.distinct);

  // --max-edge-m 60: exactly the triangles with a longer edge are masked (the far-off first points).
  std::size_t longMasked = 0, wrong = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    double longest = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& a = tin.vertices[static_cast<std::size_t>(tin.triangles[t][i])];
      const auto& b = tin.vertices[static_cast<std::size_t>(tin.triangles[t][(i + 1) % 3])];
      longest = std::max(longest, std::hypot(a.north - b.north, a.east - b.east));
    }
    const bool isMasked = (tin.mask[t] & terrain::kMaskLongEdge) != 0;
    if (isMasked != (longest > 60.0)) ++wrong;
    if (isMasked) ++longMasked;
  }
  EXPECT_EQ(wrong, 0U);
  EXPECT_GT(longMasked, 0U);
  EXPECT_EQ(report.at("masked_triangles").at("long_edge"), longMasked);
  EXPECT_EQ(report.at("max_edge_m"), 60.0);

  terrain::TinTerrain terrain(std::move(result.tin));
  std::size_t viaDepthAt = 0;
  expectDepthsAtInputs(terrain, expected, 227U, 100, 1e-6, viaDepthAt);
  EXPECT_GT(viaDepthAt, 50U);
}

}  // namespace
}  // namespace afm::test
