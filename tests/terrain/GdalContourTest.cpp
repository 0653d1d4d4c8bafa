// Cross-check of afm's isolines against GDAL's contour generator on a rasterised TIN.
#include <cpl_string.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <gtest/gtest.h>
#include <ogr_api.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "TerrainTestData.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/Synth.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {
namespace {

using Polyline = std::vector<Point2>;

//! Segments bucketed on a square grid, for nearest-distance queries.
class SegmentIndex {
 public:
  SegmentIndex(const std::vector<Polyline>& lines, double bucketM) : bucket_(bucketM) {
    for (const auto& l : lines) {
      for (std::size_t i = 1; i < l.size(); ++i) segments_.push_back({l[i - 1], l[i]});
    }
    for (std::size_t s = 0; s < segments_.size(); ++s) {
      const auto& [a, b] = segments_[s];
      const long r0 = key(std::min(a.north, b.north)), r1 = key(std::max(a.north, b.north));
      const long c0 = key(std::min(a.east, b.east)), c1 = key(std::max(a.east, b.east));
      for (long r = r0; r <= r1; ++r) {
        for (long c = c0; c <= c1; ++c) cells_[{r, c}].push_back(s);
      }
    }
  }
  [[nodiscard]] bool empty() const { return segments_.empty(); }
  //! The distance from p to the nearest segment, if one lies within `limit` (else infinity).
  [[nodiscard]] double distance(const Point2& p, double limit) const {
    double best = std::numeric_limits<double>::infinity();
    const long reach = static_cast<long>(std::ceil(limit / bucket_));
    const long r = key(p.north), c = key(p.east);
    for (long dr = -reach; dr <= reach; ++dr) {
      for (long dc = -reach; dc <= reach; ++dc) {
        auto it = cells_.find({r + dr, c + dc});
        if (it == cells_.end()) continue;
        for (std::size_t s : it->second) best = std::min(best, toSegment(p, segments_[s].first, segments_[s].second));
      }
    }
    return best;
  }

 private:
  [[nodiscard]] long key(double v) const { return static_cast<long>(std::floor(v / bucket_)); }
  static double toSegment(const Point2& p, const Point2& a, const Point2& b) {
    const double dn = b.north - a.north, de = b.east - a.east;
    const double len2 = dn * dn + de * de;
    double t = len2 > 0 ? ((p.north - a.north) * dn + (p.east - a.east) * de) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(p.north - (a.north + t * dn), p.east - (a.east + t * de));
  }
  double bucket_;
  std::vector<std::pair<Point2, Point2>> segments_;
  std::map<std::pair<long, long>, std::vector<std::size_t>> cells_;
};

struct Raster {
  double minNorth = 0, minEast = 0, cell = 1;
  int rows = 0, cols = 0;  // row 0 is the northernmost
  std::vector<double> depth;
};

constexpr double kNoData = -9999.0;

//! depthAt at the centre of every cell; no data outside the TIN or in a masked triangle.
Raster rasterise(const TinTerrain& terrain, double cell) {
  Raster r;
  double maxNorth = -1e300, maxEast = -1e300;
  r.minNorth = r.minEast = 1e300;
  for (const auto& v : terrain.tin().vertices) {
    r.minNorth = std::min(r.minNorth, v.north);
    r.minEast = std::min(r.minEast, v.east);
    maxNorth = std::max(maxNorth, v.north);
    maxEast = std::max(maxEast, v.east);
  }
  r.cell = cell;
  r.rows = static_cast<int>(std::ceil((maxNorth - r.minNorth) / cell));
  r.cols = static_cast<int>(std::ceil((maxEast - r.minEast) / cell));
  r.depth.assign(static_cast<std::size_t>(r.rows) * static_cast<std::size_t>(r.cols), kNoData);
  TerrainHint hint;
  for (int i = 0; i < r.rows; ++i) {
    const double north = r.minNorth + (r.rows - i - 0.5) * cell;
    for (int j = 0; j < r.cols; ++j) {
      const double east = r.minEast + (j + 0.5) * cell;
      if (auto d = terrain.depthAt(north, east, hint)) {
        r.depth[static_cast<std::size_t>(i) * static_cast<std::size_t>(r.cols) + static_cast<std::size_t>(j)] = *d;
      }
    }
  }
  return r;
}

//! GDAL's contours of the raster at `level`, in the local frame.
std::vector<Polyline> gdalContours(const Raster& r, double level) {
  GDALAllRegister();
  GDALDriverH mem = GDALGetDriverByName("MEM");
  GDALDriverH memVector = GDALGetDriverByName("Memory");
  EXPECT_NE(mem, nullptr);
  EXPECT_NE(memVector, nullptr);
  if (mem == nullptr || memVector == nullptr) return {};
  GDALDatasetH ds = GDALCreate(mem, "", r.cols, r.rows, 1, GDT_Float64, nullptr);
  double gt[6] = {r.minEast, r.cell, 0.0, r.minNorth + r.rows * r.cell, 0.0, -r.cell};
  GDALSetGeoTransform(ds, gt);
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALSetRasterNoDataValue(band, kNoData);
  EXPECT_EQ(GDALRasterIO(band, GF_Write, 0, 0, r.cols, r.rows, const_cast<double*>(r.depth.data()), r.cols, r.rows,
                         GDT_Float64, 0, 0),
            CE_None);
  GDALDatasetH vds = GDALCreate(memVector, "", 0, 0, 0, GDT_Unknown, nullptr);
  OGRLayerH layer = GDALDatasetCreateLayer(vds, "contour", nullptr, wkbLineString, nullptr);
  OGRFieldDefnH field = OGR_Fld_Create("elev", OFTReal);
  OGR_L_CreateField(layer, field, TRUE);
  OGR_Fld_Destroy(field);
  char** options = nullptr;
  const std::string levelText = std::to_string(level);
  options = CSLSetNameValue(options, "FIXED_LEVELS", levelText.c_str());
  options = CSLSetNameValue(options, "ELEV_FIELD", "0");
  options = CSLSetNameValue(options, "NODATA", std::to_string(kNoData).c_str());
  EXPECT_EQ(GDALContourGenerateEx(band, layer, options, nullptr, nullptr), CE_None);
  CSLDestroy(options);
  std::vector<Polyline> lines;
  OGR_L_ResetReading(layer);
  while (OGRFeatureH f = OGR_L_GetNextFeature(layer)) {
    EXPECT_DOUBLE_EQ(OGR_F_GetFieldAsDouble(f, 0), level);
    OGRGeometryH g = OGR_F_GetGeometryRef(f);
    Polyline line;
    for (int k = 0; g != nullptr && k < OGR_G_GetPointCount(g); ++k)
      line.push_back({OGR_G_GetY(g, k), OGR_G_GetX(g, k)});
    if (line.size() >= 2) lines.push_back(std::move(line));
    OGR_F_Destroy(f);
  }
  GDALClose(vds);
  GDALClose(ds);
  return lines;
}

struct Comparison {
  double worstAfmToGdal = 0;  // the farthest afm vertex from GDAL's lines
  double worstGdalToAfm = 0;  // and the other way round
  double afmLength = 0, gdalLength = 0;
  std::size_t afmVertices = 0, gdalVertices = 0;
};

double lengthOf(const std::vector<Polyline>& lines) {
  double s = 0;
  for (const auto& l : lines) {
    for (std::size_t i = 1; i < l.size(); ++i) s += std::hypot(l[i].north - l[i - 1].north, l[i].east - l[i - 1].east);
  }
  return s;
}

Comparison compare(const TinTerrain& terrain, const Raster& raster, double level) {
  std::vector<Polyline> afmLines;
  for (auto& l : isolines(terrain.tin(), {level})) afmLines.push_back(l.points);
  const auto gdalLines = gdalContours(raster, level);
  Comparison c;
  c.afmLength = lengthOf(afmLines);
  c.gdalLength = lengthOf(gdalLines);
  const double limit = 10 * raster.cell;
  const SegmentIndex gdalIndex(gdalLines, 4 * raster.cell);
  const SegmentIndex afmIndex(afmLines, 4 * raster.cell);
  for (const auto& l : afmLines) {
    for (const auto& p : l) {
      ++c.afmVertices;
      c.worstAfmToGdal = std::max(c.worstAfmToGdal, gdalIndex.distance(p, limit));
    }
  }
  for (const auto& l : gdalLines) {
    for (const auto& p : l) {
      ++c.gdalVertices;
      c.worstGdalToAfm = std::max(c.worstGdalToAfm, afmIndex.distance(p, limit));
    }
  }
  return c;
}

TEST(GdalContour, ATiltedPlaneGivesTheSameLineAsGdal) {
  // On a plane both the TIN and GDAL's interpolation between cell centres are exact, so GDAL's
  // line is afm's line, except within a cell of the edge of the data, where GDAL extends the
  // border cells' values. (The levels miss the cell values, which GDAL would nudge.)
  auto planeDepth = [](double n, double e) { return 4.0 + 0.02 * n + 0.03 * e; };
  const TinTerrain terrain(
      triangulate(test::jitteredGrid(0, 200, 0, 300, 10, 0.35, 31, planeDepth), DuplicateRule::Shoalest));
  const double cell = 2.0;
  const Raster raster = rasterise(terrain, cell);
  for (double level : {6.0137, 8.5371, 11.0917}) {
    SCOPED_TRACE("level " + std::to_string(level));
    const auto gdal = gdalContours(raster, level);
    ASSERT_EQ(gdal.size(), 1U);
    std::size_t inside = 0;
    for (const auto& p : gdal.front()) {
      if (std::min({p.north, 200 - p.north, p.east, 300 - p.east}) < cell) continue;
      ++inside;
      EXPECT_NEAR(planeDepth(p.north, p.east), level, 1e-9) << p.north << ", " << p.east;
    }
    EXPECT_GT(inside, 50U);
    const Comparison c = compare(terrain, raster, level);
    EXPECT_LT(c.worstGdalToAfm, cell);
    EXPECT_LT(c.worstAfmToGdal, cell);
  }
}

TEST(GdalContour, TheSyntheticBasinGivesTheSameIsobathsAsGdal) {
  const auto soundings = synthSoundings(SynthOptions{});
  const TinTerrain terrain(triangulate(soundings, DuplicateRule::Shoalest));
  const double cell = 2.0;
  const Raster raster = rasterise(terrain, cell);
  // Levels on the banks and on the trench walls, half a centimetre off the soundings'
  // centimetres: a raster cannot resolve a level that runs through soundings exactly (GDAL
  // nudges such cell values) nor the sub-metre pockets of the flat floor (4-6 m) and trench
  // bottoms (10 m); there afm's exact lines legitimately differ from the raster's.
  for (double level : {2.005, 5.005, 8.005, 11.005}) {
    SCOPED_TRACE("level " + std::to_string(level));
    const Comparison c = compare(terrain, raster, level);
    std::printf(
        "level %.3f: afm %zu vertices, %.0f m; GDAL %zu vertices, %.0f m; farthest afm vertex %.3f m, "
        "farthest GDAL vertex %.3f m\n",
        level, c.afmVertices, c.afmLength, c.gdalVertices, c.gdalLength, c.worstAfmToGdal, c.worstGdalToAfm);
    EXPECT_GT(c.afmVertices, 100U);
    EXPECT_LT(c.worstAfmToGdal, cell);
    EXPECT_LT(c.worstGdalToAfm, cell);
    EXPECT_NEAR(c.afmLength, c.gdalLength, 0.05 * c.gdalLength);
  }
}

}  // namespace
}  // namespace afm::terrain
