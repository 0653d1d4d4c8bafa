// Soundings from GDAL rasters (every valid cell centre) and OGR vector layers (points with a
// depth, and the vertices of depth contours).
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "afm/core/Error.hpp"
#include "afm/core/Option.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::terrain {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

geo::Crs crsOf(const OGRSpatialReference* srs, const std::string& what) {
  if (srs == nullptr) return {};
  char* wkt = nullptr;
  const char* opts[] = {"FORMAT=WKT2_2019", nullptr};
  if (srs->exportToWkt(&wkt, opts) != OGRERR_NONE || wkt == nullptr) {
    CPLFree(wkt);
    return {};
  }
  std::string s(wkt);
  CPLFree(wkt);
  return geo::Crs::fromWkt(s, what);
}

std::string lowerCopy(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void readRaster(GDALDataset& ds, const std::string& path, const ImportOptions& options, RawPoints& pts) {
  const int bands = ds.GetRasterCount();
  if (options.band < 1 || options.band > bands) {
    throw UsageError("value of " + option("band") + " is " + std::to_string(options.band) + ", but " + path + " has " +
                     std::to_string(bands) + " band" + (bands == 1 ? "" : "s") + "; use 1 to " + std::to_string(bands));
  }
  GDALRasterBand* band = ds.GetRasterBand(options.band);
  double gt[6];
  if (ds.GetGeoTransform(gt) != CE_None) {
    throw ParseError(path + " has no geotransform, so its cells have no position; georeference it first");
  }
  int hasNodata = 0;
  const double nodata = band->GetNoDataValue(&hasNodata);
  const std::string driver = ds.GetDriver() != nullptr ? ds.GetDriver()->GetDescription() : "";
  bool flip = options.zPositive == ZPositive::Up;
  if (options.zPositive == ZPositive::Auto) flip = driver == "BAG";
  const int nx = ds.GetRasterXSize();
  const int ny = ds.GetRasterYSize();
  // Checked before a cell is read: each valid cell becomes a sounding (24 bytes, and several
  // times that in the TIN), so a raster larger than the limit would exhaust the memory.
  const auto cells = static_cast<std::uint64_t>(std::max(nx, 0)) * static_cast<std::uint64_t>(std::max(ny, 0));
  if (cells > kMaxRasterCells) {
    throw UsageError(path + " is " + std::to_string(nx) + " × " + std::to_string(ny) + " cells, more than the " +
                     std::to_string(kMaxRasterCells) +
                     " afm imports from a raster; cut it to the area needed or coarsen it first (gdal_translate "
                     "-srcwin or -tr)");
  }
  std::vector<double> row(static_cast<std::size_t>(nx));
  std::uint64_t nodataCells = 0;
  for (int r = 0; r < ny; ++r) {
    if (band->RasterIO(GF_Read, 0, r, nx, 1, row.data(), nx, 1, GDT_Float64, 0, 0) != CE_None) {
      throw IoError("cannot read row " + std::to_string(r + 1) + " of " + path + ": " + geo::takeGdalError());
    }
    for (int c = 0; c < nx; ++c) {
      const double v = row[static_cast<std::size_t>(c)];
      if ((hasNodata != 0 && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) || !std::isfinite(v)) {
        ++nodataCells;
        continue;
      }
      const double px = c + 0.5;
      const double py = r + 0.5;
      pts.x.push_back(gt[0] + px * gt[1] + py * gt[2]);
      pts.y.push_back(gt[3] + px * gt[4] + py * gt[5]);
      pts.depth.push_back(flip ? -v : v);
    }
  }
  pts.info["format"] = "raster";
  pts.info["driver"] = driver;
  pts.info["band"] = options.band;
  pts.info["size"] = {nx, ny};
  pts.info["cell_size"] = {std::hypot(gt[1], gt[4]), std::hypot(gt[2], gt[5])};
  pts.info["points"] = pts.x.size();
  pts.info["rejected"] = {{"nodata_cells", nodataCells}};
  pts.info["z_positive"] = flip ? "up" : "down";
}

void readVector(GDALDataset& ds, const std::string& path, const std::string& layerFromPath,
                const ImportOptions& options, RawPoints& pts) {
  std::vector<OGRLayer*> layers;
  std::vector<std::string> wanted = options.layers;
  if (!layerFromPath.empty()) wanted = {layerFromPath};
  for (const auto& name : wanted) {
    OGRLayer* l = ds.GetLayerByName(name.c_str());
    if (l == nullptr) {
      std::string names;
      for (auto* ly : ds.GetLayers()) names += (names.empty() ? "" : ", ") + std::string(ly->GetName());
      throw UsageError(path + " has no layer '" + name + "'; its layers are: " + names);
    }
    layers.push_back(l);
  }
  const bool all = layers.empty();
  if (all) {
    for (auto* l : ds.GetLayers()) layers.push_back(l);
  }
  const bool flip = options.zPositive == ZPositive::Up;
  geo::Crs layerCrs;
  nlohmann::json layerInfo = nlohmann::json::array();
  for (OGRLayer* layer : layers) {
    OGRFeatureDefn* defn = layer->GetLayerDefn();
    int field = -1;
    if (options.depthField) {
      field = defn->GetFieldIndex(options.depthField->c_str());
      if (field < 0 && !all) {
        throw UsageError("layer '" + std::string(layer->GetName()) + "' of " + path + " has no field '" +
                         *options.depthField + "' for --depth-field");
      }
    } else {
      for (const char* cand : {"DEPTH", "VALDCO", "depth_m", "Z"}) {
        for (int i = 0; i < defn->GetFieldCount() && field < 0; ++i) {
          if (lowerCopy(defn->GetFieldDefn(i)->GetNameRef()) == lowerCopy(cand)) field = i;
        }
      }
    }
    std::uint64_t used = 0;
    std::uint64_t noDepth = 0;
    std::uint64_t skippedGeometry = 0;
    std::vector<double> lx, ly, ld;
    layer->ResetReading();
    for (auto& feature : *layer) {
      const OGRGeometry* g = feature->GetGeometryRef();
      if (g == nullptr) continue;
      std::optional<double> attr;
      if (field >= 0 && feature->IsFieldSetAndNotNull(field)) attr = feature->GetFieldAsDouble(field);
      const bool is3d = g->Is3D() != 0;
      auto addPoint = [&](double x, double y, double z, bool hasZ, bool isLineVertex) {
        std::optional<double> d;
        if (isLineVertex) {
          d = attr ? attr : (hasZ ? std::optional<double>(z) : std::nullopt);
        } else if (options.depthField) {
          d = attr;
        } else {
          d = hasZ ? std::optional<double>(z) : attr;
        }
        if (!d || !std::isfinite(*d) || !std::isfinite(x) || !std::isfinite(y)) {
          ++noDepth;
          return;
        }
        lx.push_back(x);
        ly.push_back(y);
        ld.push_back(flip ? -*d : *d);
        ++used;
      };
      const OGRwkbGeometryType t = wkbFlatten(g->getGeometryType());
      if (t == wkbPoint) {
        const auto* p = g->toPoint();
        addPoint(p->getX(), p->getY(), p->getZ(), is3d, false);
      } else if (t == wkbMultiPoint) {
        for (const OGRPoint* p : *g->toMultiPoint()) addPoint(p->getX(), p->getY(), p->getZ(), is3d, false);
      } else if (t == wkbLineString) {
        if (!attr && !is3d) {
          ++noDepth;
          continue;
        }
        for (const auto& p : *g->toLineString()) addPoint(p.getX(), p.getY(), p.getZ(), is3d, true);
      } else if (t == wkbMultiLineString) {
        if (!attr && !is3d) {
          ++noDepth;
          continue;
        }
        for (const OGRLineString* ls : *g->toMultiLineString()) {
          for (const auto& p : *ls) addPoint(p.getX(), p.getY(), p.getZ(), is3d, true);
        }
      } else {
        ++skippedGeometry;
      }
    }
    if (used == 0) {
      if (!all) {
        throw ParseError("layer '" + std::string(layer->GetName()) + "' of " + path +
                         " has no point or line with a depth; name the depth attribute with " + option("depth_field"));
      }
      continue;
    }
    geo::Crs c = crsOf(layer->GetSpatialRef(), path + " layer " + layer->GetName());
    if (!pts.x.empty() && !c.equivalentTo(layerCrs)) {
      throw CrsError("the layers of " + path + " have different CRSs; import them one layer at a time with FILE:LAYER");
    }
    layerCrs = c;
    pts.x.insert(pts.x.end(), lx.begin(), lx.end());
    pts.y.insert(pts.y.end(), ly.begin(), ly.end());
    pts.depth.insert(pts.depth.end(), ld.begin(), ld.end());
    layerInfo.push_back({{"layer", layer->GetName()},
                         {"points", used},
                         {"depth_field", field >= 0 ? defn->GetFieldDefn(field)->GetNameRef() : "geometry Z"},
                         {"rejected", {{"no_depth", noDepth}, {"other_geometry", skippedGeometry}}}});
  }
  if (pts.x.empty()) {
    throw ParseError(path + " has no point or line with a depth in any layer; choose a layer with " + option("layer") +
                     " and its depth attribute with " + option("depth_field"));
  }
  pts.crs = layerCrs;
  pts.info["format"] = "vector";
  pts.info["driver"] = ds.GetDriver() != nullptr ? ds.GetDriver()->GetDescription() : "";
  pts.info["layers"] = layerInfo;
  pts.info["points"] = pts.x.size();
  pts.info["z_positive"] = flip ? "up" : "down";
}

}  // namespace

RawPoints readGdalPoints(const std::string& spec, const ImportOptions& options) {
  geo::ensureGdal();
  std::string path = spec;
  std::string layer;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    auto colon = spec.rfind(':');
    if (colon != std::string::npos && colon > 0 && std::filesystem::exists(spec.substr(0, colon), ec)) {
      path = spec.substr(0, colon);
      layer = spec.substr(colon + 1);
    } else {
      throw IoError("cannot open '" + spec + "': no such file");
    }
  }
  if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read '" + path + "': it is a directory");
  if (std::filesystem::file_size(path, ec) == 0) throw ParseError("'" + path + "' is empty; it holds no points");
  // S-57 charts: soundings as single points with their depth, updates applied.
  if (CPLGetConfigOption("OGR_S57_OPTIONS", nullptr) == nullptr) {
    CPLSetConfigOption("OGR_S57_OPTIONS", "SPLIT_MULTIPOINT=ON,ADD_SOUNDG_DEPTH=ON,UPDATES=APPLY");
  }
  const unsigned kind = layer.empty() ? (GDAL_OF_RASTER | GDAL_OF_VECTOR) : GDAL_OF_VECTOR;
  DatasetPtr ds(
      static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), kind | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) {
    throw ParseError("'" + path + "' is not a raster or vector format GDAL can read" +
                     std::string(layer.empty() ? "" : " with layers") +
                     "; afm reads XYZ/CSV text (.xyz .csv .txt .tsv .dat), GDAL rasters and OGR vector files");
  }
  RawPoints pts;
  pts.info["path"] = spec;
  if (ds->GetRasterCount() > 0 && layer.empty()) {
    readRaster(*ds, path, options, pts);
    pts.crs = crsOf(ds->GetSpatialRef(), path);
  } else if (ds->GetLayerCount() > 0) {
    readVector(*ds, path, layer, options, pts);
  } else {
    throw ParseError("'" + path + "' holds neither a raster band nor a vector layer");
  }
  if (pts.crs.empty() && options.sourceSrs) pts.crs = geo::Crs::fromUserText(*options.sourceSrs, option("source_srs"));
  auto warnings = geo::takeGdalWarnings();
  if (!warnings.empty()) pts.info["gdal_warnings"] = warnings;
  return pts;
}

}  // namespace afm::terrain
