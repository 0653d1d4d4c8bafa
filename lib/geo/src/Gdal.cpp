#include "afm/geo/Gdal.hpp"

#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <mutex>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"

namespace afm::geo {
namespace {

thread_local std::string gLastError;
thread_local std::vector<std::string> gWarnings;

void CPL_STDCALL afmErrorHandler(CPLErr cls, CPLErrorNum /*num*/, const char* msg) {
  std::string m = msg != nullptr ? msg : "";
  if (cls == CE_Failure || cls == CE_Fatal) {
    gLastError = m;
  } else if (cls == CE_Warning) {
    if (gWarnings.size() < 50) gWarnings.push_back(m);
  }
}

struct GdalDatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

OGRSpatialReference toOsr(const Crs& crs) {
  OGRSpatialReference srs;
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  if (!crs.empty() && srs.importFromWkt(crs.wkt().c_str()) != OGRERR_NONE) {
    throw CrsError("GDAL cannot read the CRS '" + crs.name() + "'");
  }
  return srs;
}

}  // namespace

void ensureGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    CPLSetErrorHandler(afmErrorHandler);
    GDALAllRegister();
  });
}

std::string takeGdalError() {
  std::string e = std::move(gLastError);
  gLastError.clear();
  return e;
}

std::vector<std::string> takeGdalWarnings() {
  std::vector<std::string> w = std::move(gWarnings);
  gWarnings.clear();
  return w;
}

std::string vectorDriverFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".gpkg") return "GPKG";
  if (ext == ".geojson" || ext == ".json") return "GeoJSON";
  throw UsageError("cannot write vector file '" + path.string() + "': the extension '" + ext +
                   "' is not supported; use .gpkg or .geojson");
}

std::vector<Polygon> readPolygons(const std::string& spec, const Crs& target) {
  ensureGdal();
  std::string file = spec;
  std::string layerName;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    auto colon = spec.rfind(':');
    if (colon != std::string::npos && colon > 0) {
      file = spec.substr(0, colon);
      layerName = spec.substr(colon + 1);
    }
  }
  if (!std::filesystem::exists(file, ec)) throw IoError("cannot open polygon file '" + file + "': no such file");
  std::unique_ptr<GDALDataset, GdalDatasetCloser> ds(
      GDALDataset::Open(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds) throw IoError("cannot open '" + file + "' as a vector file: " + takeGdalError());
  std::vector<OGRLayer*> layers;
  if (!layerName.empty()) {
    OGRLayer* l = ds->GetLayerByName(layerName.c_str());
    if (l == nullptr) {
      std::string names;
      for (auto* ly : ds->GetLayers()) names += (names.empty() ? "" : ", ") + std::string(ly->GetName());
      throw UsageError("'" + file + "' has no layer '" + layerName + "'; its layers are: " + names);
    }
    layers.push_back(l);
  } else {
    for (auto* l : ds->GetLayers()) layers.push_back(l);
  }
  OGRSpatialReference targetSrs = toOsr(target);
  std::vector<Polygon> out;
  for (OGRLayer* layer : layers) {
    const OGRSpatialReference* srcSrs = layer->GetSpatialRef();
    std::unique_ptr<OGRCoordinateTransformation> ct;
    if (srcSrs != nullptr && !target.empty() && !srcSrs->IsSame(&targetSrs)) {
      OGRSpatialReference src(*srcSrs);
      src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      ct.reset(OGRCreateCoordinateTransformation(&src, &targetSrs));
      if (!ct) throw CrsError("cannot transform the polygons of '" + spec + "' into the working CRS");
    }
    layer->ResetReading();
    for (auto& feature : *layer) {
      const OGRGeometry* g = feature->GetGeometryRef();
      if (g == nullptr) continue;
      std::unique_ptr<OGRGeometry> geom(g->clone());
      if (ct && geom->transform(ct.get()) != OGRERR_NONE) {
        throw CrsError("a polygon of '" + spec + "' cannot be transformed into the working CRS");
      }
      auto addPolygon = [&](const OGRPolygon* p) {
        Polygon poly;
        for (const OGRLinearRing* r : *p) {
          Ring ring;
          ring.reserve(static_cast<size_t>(r->getNumPoints()));
          for (const auto& pt : *r) ring.push_back({pt.getX(), pt.getY()});
          if (ring.size() >= 3) poly.push_back(std::move(ring));
        }
        if (!poly.empty()) out.push_back(std::move(poly));
      };
      OGRwkbGeometryType t = wkbFlatten(geom->getGeometryType());
      if (t == wkbPolygon) {
        addPolygon(geom->toPolygon());
      } else if (t == wkbMultiPolygon) {
        for (const OGRPolygon* p : *geom->toMultiPolygon()) addPolygon(p);
      }
    }
  }
  if (out.empty())
    throw GeometryError("'" + spec + "' holds no polygon; give a polygon layer such as DEPARE or LNDARE");
  return out;
}

void writeLineLayer(const std::filesystem::path& path, const Crs& crs, const std::string& layerName,
                    const std::vector<FieldDef>& fields, const std::vector<LineFeature>& features) {
  ensureGdal();
  const std::string driverName = vectorDriverFor(path);
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driverName.c_str());
  if (driver == nullptr) throw IoError("GDAL has no " + driverName + " driver on this machine");
  AtomicOutput out(path);
  {
    std::unique_ptr<GDALDataset, GdalDatasetCloser> ds(
        driver->Create(out.tempPath().c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!ds) throw IoError("cannot create '" + path.string() + "': " + takeGdalError());
    OGRSpatialReference srs = toOsr(crs);
    OGRLayer* layer = ds->CreateLayer(layerName.c_str(), crs.empty() ? nullptr : &srs, wkbLineString, nullptr);
    if (layer == nullptr) throw IoError("cannot create layer '" + layerName + "' in '" + path.string() + "'");
    for (const auto& f : fields) {
      OGRFieldType t = f.type == FieldDef::Type::Real      ? OFTReal
                       : f.type == FieldDef::Type::Integer ? OFTInteger
                                                           : OFTString;
      OGRFieldDefn defn(f.name.c_str(), t);
      if (layer->CreateField(&defn) != OGRERR_NONE) throw IoError("cannot create field '" + f.name + "'");
    }
    if (driverName == "GPKG" && layer->StartTransaction() != OGRERR_NONE) {
      throw IoError("cannot start writing '" + path.string() + "': " + takeGdalError());
    }
    for (const auto& lf : features) {
      OGRFeature feat(layer->GetLayerDefn());
      for (size_t i = 0; i < fields.size() && i < lf.values.size(); ++i) {
        const int idx = static_cast<int>(i);
        switch (fields[i].type) {
          case FieldDef::Type::Real:
            feat.SetField(idx, lf.values[i].number);
            break;
          case FieldDef::Type::Integer:
            feat.SetField(idx, static_cast<int>(std::lround(lf.values[i].number)));
            break;
          case FieldDef::Type::String:
            feat.SetField(idx, lf.values[i].text.c_str());
            break;
        }
      }
      OGRLineString line;
      line.setNumPoints(static_cast<int>(lf.points.size()), FALSE);
      for (size_t k = 0; k < lf.points.size(); ++k) line.setPoint(static_cast<int>(k), lf.points[k].x, lf.points[k].y);
      feat.SetGeometry(&line);
      if (layer->CreateFeature(&feat) != OGRERR_NONE) {
        throw IoError("cannot write a feature to '" + path.string() + "': " + takeGdalError());
      }
    }
    if (driverName == "GPKG" && layer->CommitTransaction() != OGRERR_NONE) {
      throw IoError("cannot finish writing '" + path.string() + "': " + takeGdalError());
    }
    ds->FlushCache();
  }
  out.commit();
}

}  // namespace afm::geo
