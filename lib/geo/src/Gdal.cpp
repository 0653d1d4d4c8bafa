#include "afm/geo/Gdal.hpp"

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>

#include "Kml.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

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
    // The same inputs give the same bytes: GeoPackage stamps each table's last change with
    // the time of writing, so afm pins it (docs/formats.md) unless the user sets it.
    if (CPLGetConfigOption("OGR_CURRENT_DATE", nullptr) == nullptr) {
      CPLSetConfigOption("OGR_CURRENT_DATE", "2000-01-01T00:00:00.000Z");
    }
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

namespace {

//! A vector file opened from FILE or FILE:LAYER (the colon only splits when FILE alone
//! does not exist), with the named layer or all of them. `what` names the file in errors
//! ("polygon file", or "" for a plain one).
struct OpenedLayers {
  std::unique_ptr<GDALDataset, GdalDatasetCloser> ds;
  std::string file;
  std::vector<OGRLayer*> layers;
};

OpenedLayers openLayers(const std::string& spec, const std::string& what) {
  ensureGdal();
  OpenedLayers o;
  o.file = spec;
  std::string layerName;
  std::error_code ec;
  if (!std::filesystem::exists(o.file, ec)) {
    auto colon = spec.rfind(':');
    if (colon != std::string::npos && colon > 0) {
      o.file = spec.substr(0, colon);
      layerName = spec.substr(colon + 1);
    }
  }
  if (!std::filesystem::exists(o.file, ec)) {
    throw IoError("cannot open " + (what.empty() ? "" : what + " ") + "'" + o.file + "': no such file");
  }
  if (std::filesystem::is_directory(o.file, ec)) {
    throw IoError("cannot open " + (what.empty() ? "" : what + " ") + "'" + o.file +
                  "': it is a directory; give a vector file (.gpkg, .geojson, .shp, .kml)");
  }
  if (std::filesystem::is_regular_file(o.file, ec) && std::filesystem::file_size(o.file, ec) == 0) {
    throw ParseError("'" + o.file + "' is empty; give a vector file (.gpkg, .geojson, .shp, .kml)");
  }
  o.ds.reset(GDALDataset::Open(o.file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!o.ds) {
    const std::string why = takeGdalError();
    throw IoError("cannot open '" + o.file +
                  "' as a vector file: " + (why.empty() ? std::string("it is in no vector format GDAL reads") : why));
  }
  if (!layerName.empty()) {
    OGRLayer* l = o.ds->GetLayerByName(layerName.c_str());
    if (l == nullptr) {
      std::string names;
      for (auto* ly : o.ds->GetLayers()) names += (names.empty() ? "" : ", ") + std::string(ly->GetName());
      throw UsageError("'" + o.file + "' has no layer '" + layerName + "'; its layers are: " + names);
    }
    o.layers.push_back(l);
  } else {
    for (auto* l : o.ds->GetLayers()) o.layers.push_back(l);
  }
  return o;
}

// A vertex read from a vector file is a finite number, or the file is refused: GDAL's text
// drivers read "nan" and "inf" (and 1e999) as coordinates, which no comparison can use.
void requireFinite(double x, double y, const std::string& file, OGRLayer& layer, const OGRFeature& feature) {
  if (std::isfinite(x) && std::isfinite(y)) return;
  throw GeometryError("'" + file + "' layer '" + layer.GetName() + "', feature " + std::to_string(feature.GetFID()) +
                      ": a vertex is (" + formatDouble(x) + ", " + formatDouble(y) +
                      "), but coordinates should be finite numbers");
}

}  // namespace

std::vector<Polygon> readPolygons(const std::string& spec, const Crs& target) {
  const OpenedLayers opened = openLayers(spec, "polygon file");
  const std::vector<OGRLayer*>& layers = opened.layers;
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
          for (const auto& pt : *r) {
            requireFinite(pt.getX(), pt.getY(), spec, *layer, *feature);
            ring.push_back({pt.getX(), pt.getY()});
          }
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

std::string multiLayerDriverFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".kml") return "KML";  // written by afm itself (Kml.cpp)
  if (ext == ".gpkg" || ext == ".geojson" || ext == ".json") return vectorDriverFor(path);
  throw UsageError("cannot write vector file '" + path.string() + "': the extension '" + ext +
                   "' is not supported; use .gpkg, .geojson or .kml");
}

namespace {

OGRFieldType ogrType(FieldDef::Type t) {
  return t == FieldDef::Type::Real ? OFTReal : t == FieldDef::Type::Integer ? OFTInteger : OFTString;
}

OGRwkbGeometryType ogrGeometry(VectorLayer::Geometry g, bool measured) {
  switch (g) {
    case VectorLayer::Geometry::Point:
      return measured ? wkbPointM : wkbPoint;
    case VectorLayer::Geometry::LineString:
      return measured ? wkbLineStringM : wkbLineString;
    case VectorLayer::Geometry::SimplePolygon:
      return measured ? wkbPolygonM : wkbPolygon;
  }
  return wkbUnknown;
}

std::unique_ptr<OGRGeometry> makeGeometry(VectorLayer::Geometry g, const Feature& f, bool measured) {
  const bool withM = measured && f.m.size() == f.points.size();
  auto fillCurve = [&](OGRSimpleCurve& c) {
    if (withM) c.setMeasured(TRUE);
    c.setNumPoints(static_cast<int>(f.points.size()), FALSE);
    for (size_t k = 0; k < f.points.size(); ++k) {
      if (withM) {
        c.setPointM(static_cast<int>(k), f.points[k].x, f.points[k].y, f.m[k]);
      } else {
        c.setPoint(static_cast<int>(k), f.points[k].x, f.points[k].y);
      }
    }
  };
  switch (g) {
    case VectorLayer::Geometry::Point: {
      auto p = std::make_unique<OGRPoint>(f.points.at(0).x, f.points.at(0).y);
      if (withM) p->setM(f.m.at(0));
      return p;
    }
    case VectorLayer::Geometry::LineString: {
      auto l = std::make_unique<OGRLineString>();
      fillCurve(*l);
      return l;
    }
    case VectorLayer::Geometry::SimplePolygon: {
      Feature ring = f;
      if (!ring.points.empty()) {
        ring.points.push_back(ring.points.front());
        if (withM) ring.m.push_back(ring.m.front());
      }
      auto r = std::make_unique<OGRLinearRing>();
      if (withM) r->setMeasured(TRUE);
      r->setNumPoints(static_cast<int>(ring.points.size()), FALSE);
      for (size_t k = 0; k < ring.points.size(); ++k) {
        if (withM) {
          r->setPointM(static_cast<int>(k), ring.points[k].x, ring.points[k].y, ring.m[k]);
        } else {
          r->setPoint(static_cast<int>(k), ring.points[k].x, ring.points[k].y);
        }
      }
      auto poly = std::make_unique<OGRPolygon>();
      poly->addRingDirectly(r.release());
      return poly;
    }
  }
  return nullptr;
}

//! One layer as OGR will see it: the layers a GeoJSON file merges, or one input layer.
struct OutLayer {
  std::string name;
  OGRwkbGeometryType type = wkbUnknown;
  std::vector<FieldDef> fields;
  // Per source layer: its index in `layers`, and for each of its fields the output field's name.
  std::vector<std::pair<size_t, std::vector<std::string>>> sources;
  bool layerField = false;  // whether a merged layer has the `layer` field
  std::string description;
};

}  // namespace

void writeVectorLayers(const std::filesystem::path& path, const Crs& crs, const std::vector<VectorLayer>& layers,
                       const std::string& mergedName) {
  ensureGdal();
  const std::string driverName = multiLayerDriverFor(path);
  if (driverName == "KML") {
    // KML is always WGS 84 longitude/latitude, reprojected from the horizontal part of the CRS.
    const OGRSpatialReference srs = toOsr(crs.horizontal());
    detail::writeKml(path, crs.empty() ? nullptr : &srs, layers);
    return;
  }
  const bool supportsM = driverName == "GPKG";
  std::vector<OutLayer> plan;
  if (driverName == "GeoJSON") {
    OutLayer merged;
    merged.name = mergedName;
    merged.fields.push_back({"layer", FieldDef::Type::String});
    merged.layerField = true;
    std::set<VectorLayer::Geometry> kinds;
    for (size_t i = 0; i < layers.size(); ++i) {
      kinds.insert(layers[i].geometry);
      std::vector<std::string> map;
      for (const auto& f : layers[i].fields) {
        bool known = false;
        for (const auto& m : merged.fields) {
          if (m.name != f.name) continue;
          if (m.type != f.type) {
            throw UsageError("cannot merge the layers into one GeoJSON collection: field '" + f.name +
                             "' has two types; write a .gpkg instead");
          }
          known = true;
        }
        if (!known) merged.fields.push_back(f);
        map.push_back(f.name);
      }
      merged.sources.emplace_back(i, map);
    }
    if (layers.size() == 1) merged.description = layers[0].description;
    merged.type = kinds.size() == 1 ? ogrGeometry(*kinds.begin(), false) : wkbUnknown;
    plan.push_back(std::move(merged));
  } else {
    for (size_t i = 0; i < layers.size(); ++i) {
      OutLayer one;
      one.name = layers[i].name;
      bool measured = false;
      for (const auto& f : layers[i].features) measured = measured || !f.m.empty();
      one.type = ogrGeometry(layers[i].geometry, supportsM && measured);
      one.fields = layers[i].fields;
      one.description = layers[i].description;
      std::vector<std::string> map;
      for (const auto& f : layers[i].fields) map.push_back(f.name);
      one.sources.emplace_back(i, map);
      plan.push_back(std::move(one));
    }
  }

  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driverName.c_str());
  if (driver == nullptr) throw IoError("GDAL has no " + driverName + " driver on this machine");
  // GDAL's GeoJSON writer does not check its writes, so a full disk would leave a truncated file
  // that looks written: it writes to memory, and afm writes the bytes to the file, checked.
  const bool inMemory = driverName == "GeoJSON";
  std::optional<AtomicOutput> out;
  if (!inMemory) out.emplace(path);
  static std::atomic<unsigned> memoryFiles{0};
  const std::string target =
      inMemory ? "/vsimem/afm-vector-" + std::to_string(memoryFiles++) + ".geojson" : out->tempPath().string();
  struct MemoryFileGuard {
    std::string name;
    ~MemoryFileGuard() {
      if (!name.empty()) VSIUnlink(name.c_str());
    }
  } memoryGuard{inMemory ? target : std::string()};
  (void)takeGdalError();
  // What GDAL reports while writing, or while closing (where a GeoJSON file is completed and a
  // full disk shows), names the file the user asked for, not the temporary.
  const auto failed = [&path](const std::string& what) {
    return IoError("cannot " + what + " '" + path.string() +
                   "' (is the disk full, or the folder not writable?): " + takeGdalError());
  };
  {
    std::unique_ptr<GDALDataset, GdalDatasetCloser> ds(driver->Create(target.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!ds) throw failed("create");
    // A GeoJSON file names its CRS by code only, so a compound CRS without one (a horizontal CRS
    // and a vertical datum) is written as its horizontal part rather than lost.
    const bool horizontalOnly = driverName == "GeoJSON" && crs.authorityCode().empty();
    OGRSpatialReference srs = toOsr(horizontalOnly ? crs.horizontal() : crs);
    for (const auto& pl : plan) {
      CPLStringList layerOptions;
      if (!pl.description.empty() && (driverName == "GPKG" || driverName == "GeoJSON")) {
        layerOptions.SetNameValue("DESCRIPTION", pl.description.c_str());
      }
      OGRLayer* layer = ds->CreateLayer(pl.name.c_str(), crs.empty() ? nullptr : &srs, pl.type, layerOptions.List());
      if (layer == nullptr) throw failed("create the layer '" + pl.name + "' in");
      for (const auto& f : pl.fields) {
        OGRFieldDefn defn(f.name.c_str(), ogrType(f.type));
        if (layer->CreateField(&defn) != OGRERR_NONE) throw failed("create the field '" + f.name + "' in");
      }
      // A driver may put fields of its own before afm's (a GeoPackage's fid, …), so
      // every value is set at the index the layer reports for its field's name.
      OGRFeatureDefn* defn = layer->GetLayerDefn();
      auto indexOf = [&](const std::string& name) {
        const int idx = defn->GetFieldIndex(name.c_str());
        if (idx < 0) {
          throw IoError("cannot write field '" + name + "' to layer '" + pl.name + "' of '" + path.string() +
                        "': the " + driverName + " driver does not keep the field");
        }
        return idx;
      };
      const int layerFieldIdx = pl.layerField ? indexOf("layer") : -1;
      if (driverName == "GPKG" && layer->StartTransaction() != OGRERR_NONE) {
        throw failed("start writing");
      }
      for (const auto& [src, fieldNames] : pl.sources) {
        const VectorLayer& vl = layers[src];
        std::vector<int> fieldIdx;
        for (const auto& name : fieldNames) fieldIdx.push_back(indexOf(name));
        const bool measured =
            supportsM && (pl.type == wkbPointM || pl.type == wkbLineStringM || pl.type == wkbPolygonM);
        for (const auto& vf : vl.features) {
          OGRFeature feat(defn);
          if (layerFieldIdx >= 0) feat.SetField(layerFieldIdx, vl.name.c_str());
          for (size_t i = 0; i < vl.fields.size() && i < vf.values.size(); ++i) {
            const int idx = fieldIdx[i];
            switch (vl.fields[i].type) {
              case FieldDef::Type::Real:
                if (std::isfinite(vf.values[i].number)) {
                  feat.SetField(idx, vf.values[i].number);
                } else {
                  feat.SetFieldNull(idx);
                }
                break;
              case FieldDef::Type::Integer:
                feat.SetField(idx, static_cast<int>(std::lround(vf.values[i].number)));
                break;
              case FieldDef::Type::String:
                feat.SetField(idx, vf.values[i].text.c_str());
                break;
            }
          }
          if (vf.points.empty()) throw Error("a feature of layer '" + vl.name + "' has no point");
          feat.SetGeometryDirectly(makeGeometry(vl.geometry, vf, measured).release());
          if (layer->CreateFeature(&feat) != OGRERR_NONE) {
            throw failed("write a feature to");
          }
        }
      }
      if (driverName == "GPKG" && layer->CommitTransaction() != OGRERR_NONE) {
        throw failed("finish writing");
      }
    }
    ds->FlushCache();
  }  // closes the file
  if (std::string e = takeGdalError(); !e.empty()) {
    throw IoError("cannot finish writing '" + path.string() +
                  "' (is the disk full, or the folder not writable?): " + e);
  }
  if (inMemory) {
    vsi_l_offset length = 0;
    const GByte* data = VSIGetMemFileBuffer(target.c_str(), &length, FALSE);
    if (data == nullptr) throw IoError("cannot finish writing '" + path.string() + "': GDAL kept no bytes of it");
    writeFileAtomically(path, std::string(reinterpret_cast<const char*>(data), static_cast<std::size_t>(length)));
  } else {
    out->commit();
  }
}

void writeLineLayer(const std::filesystem::path& path, const Crs& crs, const std::string& layerName,
                    const std::vector<FieldDef>& fields, const std::vector<LineFeature>& features,
                    const std::string& description) {
  vectorDriverFor(path);  // .gpkg or .geojson only, as documented for the isobaths
  VectorLayer layer;
  layer.name = layerName;
  layer.geometry = VectorLayer::Geometry::LineString;
  layer.fields = fields;
  layer.description = description;
  layer.features.reserve(features.size());
  for (const auto& lf : features) layer.features.push_back({lf.points, {}, lf.values});
  writeVectorLayers(path, crs, {layer}, layerName);
}

std::string layerDescription(const std::string& spec) {
  const OpenedLayers opened = openLayers(spec, "");
  if (opened.layers.empty()) return "";
  const char* d = opened.layers.front()->GetMetadataItem("DESCRIPTION");
  return d != nullptr ? d : "";
}

LineSet readLines(const std::string& spec) {
  const OpenedLayers opened = openLayers(spec, "");
  const std::string& file = opened.file;
  const std::vector<OGRLayer*>& olayers = opened.layers;
  LineSet set;
  bool first = true;
  for (OGRLayer* layer : olayers) {
    const OGRSpatialReference* srs = layer->GetSpatialRef();
    Crs layerCrs;
    // A GeoPackage layer written without a CRS reads back with GPKG's placeholder, "Undefined
    // geographic SRS" (srs_id 0) or "Undefined Cartesian SRS" (-1): no CRS.
    const char* srsName = srs != nullptr ? srs->GetName() : nullptr;
    const bool undefined = srsName != nullptr && std::string_view(srsName).starts_with("Undefined ");
    if (srs != nullptr && !undefined) {
      char* wkt = nullptr;
      const char* opts[] = {"FORMAT=WKT2_2019", nullptr};
      srs->exportToWkt(&wkt, opts);
      layerCrs = Crs::fromWkt(wkt != nullptr ? wkt : "", "'" + file + "'");
      CPLFree(wkt);
    }
    if (first) {
      set.crs = layerCrs;
      first = false;
    } else if (set.crs.empty() != layerCrs.empty() || (!set.crs.empty() && !set.crs.equivalentTo(layerCrs))) {
      throw CrsError("the layers of '" + file + "' have different CRSs; name one layer as FILE:LAYER");
    }
    OGRFeatureDefn* defn = layer->GetLayerDefn();
    layer->ResetReading();
    for (auto& feature : *layer) {
      const OGRGeometry* g = feature->GetGeometryRef();
      if (g == nullptr) continue;
      ReadLine proto;
      for (int i = 0; i < defn->GetFieldCount(); ++i) {
        const OGRFieldDefn* fd = defn->GetFieldDefn(i);
        const std::string name = fd->GetNameRef();
        const bool numeric = fd->GetType() == OFTReal || fd->GetType() == OFTInteger || fd->GetType() == OFTInteger64;
        FieldValue v;
        if (!feature->IsFieldSetAndNotNull(i)) {
          v.number = std::nan("");
        } else if (numeric) {
          v.number = feature->GetFieldAsDouble(i);
        } else {
          v.text = feature->GetFieldAsString(i);
        }
        proto.attributes[name] = v;
        proto.isNumber[name] = numeric;
      }
      auto addCurve = [&](const OGRSimpleCurve* c) {
        ReadLine line = proto;
        for (const auto& pt : *c) {
          requireFinite(pt.getX(), pt.getY(), file, *layer, *feature);
          line.points.push_back({pt.getX(), pt.getY()});
        }
        if (line.points.size() >= 2) set.lines.push_back(std::move(line));
      };
      const OGRwkbGeometryType t = wkbFlatten(g->getGeometryType());
      if (t == wkbLineString) {
        addCurve(g->toLineString());
      } else if (t == wkbMultiLineString) {
        for (const OGRLineString* l : *g->toMultiLineString()) addCurve(l);
      } else if (t == wkbPolygon) {
        for (const OGRLinearRing* r : *g->toPolygon()) addCurve(r);
      } else if (t == wkbMultiPolygon) {
        for (const OGRPolygon* p : *g->toMultiPolygon())
          for (const OGRLinearRing* r : *p) addCurve(r);
      }
    }
  }
  return set;
}

}  // namespace afm::geo
