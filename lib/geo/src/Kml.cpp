// afm's KML writer. GDAL's LIBKML driver before GDAL 3.9.1 (Debian 12 has 3.6) takes time
// quadratic in the number of placemarks (GDAL issue 10138: 56 s for the 7 500 pings of a
// 25-minute run, hours for an 8-hour one), and GDAL's KML driver writes no style for points
// and no fill for polygons. KML itself is a small XML format, so afm writes it directly, in
// one pass: one shared style a layer (from the layer's OGR style string, parsed by OGR), one
// Schema a layer with typed fields, and one Placemark a feature in WGS 84 longitude/latitude
// (reprojected by OGR). GDAL reads the result back with either of its KML drivers.
#include "Kml.hpp"

#include <ogr_featurestyle.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::geo::detail {
namespace {

std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// An OGR colour (#RRGGBB or #RRGGBBAA) as KML's aabbggrr.
std::string kmlColour(OGRStyleTool& tool, const char* ogrColour) {
  int r = 0, g = 0, b = 0, a = 255;
  if (ogrColour == nullptr || tool.GetRGBFromString(ogrColour, r, g, b, a) == FALSE) return "ff000000";
  char buf[9];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x%02x", a & 0xff, b & 0xff, g & 0xff, r & 0xff);
  return buf;
}

// The KML <Style> body of an OGR style string: PEN gives LineStyle, BRUSH PolyStyle and
// SYMBOL IconStyle; a polygon without BRUSH is an outline only.
std::string kmlStyle(const std::string& ogrStyle, VectorLayer::Geometry geometry) {
  OGRStyleMgr mgr;
  if (mgr.InitStyleString(ogrStyle.c_str()) == FALSE) {
    throw Error("the KML style '" + ogrStyle + "' is not an OGR style string");
  }
  std::string line, poly, icon;
  for (int i = 0; i < mgr.GetPartCount(); ++i) {
    std::unique_ptr<OGRStyleTool> tool(mgr.GetPart(i));
    if (!tool) continue;
    GBool isNull = FALSE;
    tool->SetUnit(OGRSTUPixel);
    switch (tool->GetType()) {
      case OGRSTCPen: {
        auto& pen = static_cast<OGRStylePen&>(*tool);
        line = "<LineStyle><color>" + kmlColour(pen, pen.Color(isNull)) + "</color>";
        const double w = pen.Width(isNull);
        if (isNull == FALSE && w > 0) line += "<width>" + formatDouble(w) + "</width>";
        line += "</LineStyle>";
        break;
      }
      case OGRSTCBrush: {
        auto& brush = static_cast<OGRStyleBrush&>(*tool);
        poly = "<PolyStyle><color>" + kmlColour(brush, brush.ForeColor(isNull)) + "</color><fill>1</fill></PolyStyle>";
        break;
      }
      case OGRSTCSymbol: {
        auto& sym = static_cast<OGRStyleSymbol&>(*tool);
        icon = "<IconStyle><color>" + kmlColour(sym, sym.Color(isNull)) + "</color>";
        // afm's point styles give the icon's scale as the symbol size (s:0.3): read it in the
        // unit of a bare number in an OGR style string, millimetres, so it comes back as written.
        tool->SetUnit(OGRSTUMM);
        const double s = sym.Size(isNull);
        if (isNull == FALSE && s > 0) icon += "<scale>" + formatDouble(s) + "</scale>";
        const char* id = sym.Id(isNull);
        if (isNull == FALSE && id != nullptr && *id != '\0') {
          icon += "<Icon><href>" + xmlEscape(id) + "</href></Icon>";
        }
        icon += "</IconStyle>";
        break;
      }
      default:
        break;
    }
  }
  if (geometry == VectorLayer::Geometry::SimplePolygon && poly.empty()) poly = "<PolyStyle><fill>0</fill></PolyStyle>";
  return icon + line + poly;
}

const char* kmlType(FieldDef::Type t) {
  return t == FieldDef::Type::Real ? "float" : t == FieldDef::Type::Integer ? "int" : "string";
}

struct TransformCloser {
  void operator()(OGRCoordinateTransformation* t) const { OGRCoordinateTransformation::DestroyCT(t); }
};

}  // namespace

void writeKml(const std::filesystem::path& path, const OGRSpatialReference* source,
              const std::vector<VectorLayer>& layers) {
  std::unique_ptr<OGRCoordinateTransformation, TransformCloser> toLonLat;
  if (source != nullptr) {
    OGRSpatialReference wgs84;
    wgs84.SetWellKnownGeogCS("WGS84");
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    toLonLat.reset(OGRCreateCoordinateTransformation(source, &wgs84));
    if (!toLonLat)
      throw CrsError("cannot write '" + path.string() + "': no transformation to WGS 84 longitude/latitude");
  }
  AtomicOutput out(path);
  {
    std::ofstream os(out.tempPath(), std::ios::binary);
    if (!os) throw IoError("cannot create '" + path.string() + "'");
    std::string buf;
    buf.reserve(1 << 20);
    auto flush = [&](bool force) {
      if (!force && buf.size() < (1U << 20)) return;
      os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    };
    buf += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n";
    for (const auto& vl : layers) {
      if (vl.style.empty()) continue;
      buf += "<Style id=\"" + xmlEscape(vl.name) + "\">" + kmlStyle(vl.style, vl.geometry) + "</Style>\n";
    }
    for (const auto& vl : layers) {
      const std::string name = xmlEscape(vl.name);
      buf += "<Schema name=\"" + name + "\" id=\"" + name + "\">\n";
      for (const auto& f : vl.fields) {
        buf += "  <SimpleField name=\"" + xmlEscape(f.name) + "\" type=\"" + kmlType(f.type) + "\"></SimpleField>\n";
      }
      buf += "</Schema>\n";
    }
    std::vector<XY> lonLat;
    for (const auto& vl : layers) {
      const std::string name = xmlEscape(vl.name);
      buf += "<Folder><name>" + name + "</name>\n";
      for (const auto& vf : vl.features) {
        if (vf.points.empty()) throw Error("a feature of layer '" + vl.name + "' has no point");
        lonLat = vf.points;
        if (vl.geometry == VectorLayer::Geometry::SimplePolygon) lonLat.push_back(lonLat.front());
        if (toLonLat) {
          for (auto& p : lonLat) {
            if (toLonLat->Transform(1, &p.x, &p.y) == FALSE || !std::isfinite(p.x) || !std::isfinite(p.y)) {
              throw CrsError("cannot write '" + path.string() + "': a point of layer '" + vl.name +
                             "' has no WGS 84 longitude/latitude");
            }
          }
        }
        buf += "  <Placemark>";
        if (!vl.style.empty()) buf += "<styleUrl>#" + name + "</styleUrl>";
        buf += "<ExtendedData><SchemaData schemaUrl=\"#" + name + "\">";
        for (size_t i = 0; i < vl.fields.size() && i < vf.values.size(); ++i) {
          const auto& v = vf.values[i];
          std::string text;
          switch (vl.fields[i].type) {
            case FieldDef::Type::Real:
              if (!std::isfinite(v.number)) continue;  // a null: no SimpleData
              text = formatDouble(v.number);
              break;
            case FieldDef::Type::Integer:
              text = std::to_string(std::lround(v.number));
              break;
            case FieldDef::Type::String:
              text = xmlEscape(v.text);
              break;
          }
          buf += "<SimpleData name=\"" + xmlEscape(vl.fields[i].name) + "\">" + text + "</SimpleData>";
        }
        buf += "</SchemaData></ExtendedData>";
        std::string coords;
        for (size_t k = 0; k < lonLat.size(); ++k) {
          if (k > 0) coords += ' ';
          coords += formatDouble(lonLat[k].x);
          coords += ',';
          coords += formatDouble(lonLat[k].y);
        }
        switch (vl.geometry) {
          case VectorLayer::Geometry::Point:
            buf += "<Point><coordinates>" + coords + "</coordinates></Point>";
            break;
          case VectorLayer::Geometry::LineString:
            buf += "<LineString><coordinates>" + coords + "</coordinates></LineString>";
            break;
          case VectorLayer::Geometry::SimplePolygon:
            buf += "<Polygon><outerBoundaryIs><LinearRing><coordinates>" + coords +
                   "</coordinates></LinearRing></outerBoundaryIs></Polygon>";
            break;
        }
        buf += "</Placemark>\n";
        flush(false);
      }
      buf += "</Folder>\n";
    }
    buf += "</Document>\n</kml>\n";
    flush(true);
    os.close();
    if (!os) throw IoError("cannot write '" + path.string() + "' (disk full?)");
  }
  out.commit();
}

}  // namespace afm::geo::detail
