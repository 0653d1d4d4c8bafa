#pragma once
//! GDAL/OGR helpers that keep GDAL types out of afm's public headers.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "afm/geo/Crs.hpp"

namespace afm::geo {

//! Registers GDAL's drivers once and routes GDAL's messages into afm (never to stderr).
void ensureGdal();

//! The last error GDAL reported on this thread ("" when none), and clears it.
std::string takeGdalError();

//! GDAL warnings gathered on this thread since the last call, and clears them.
std::vector<std::string> takeGdalWarnings();

//! A planar point in map coordinates (x = easting, y = northing).
struct XY {
  double x = 0;
  double y = 0;
};
using Ring = std::vector<XY>;
//! A polygon: the outer ring first, then holes.
using Polygon = std::vector<Ring>;

//! Reads every polygon of a vector source "FILE[:LAYER]" (all polygon layers when no layer is
//! named), transformed into `target`. Throws IoError, CrsError or ParseError.
std::vector<Polygon> readPolygons(const std::string& spec, const Crs& target);

//! One field of a vector layer.
struct FieldDef {
  enum class Type { Real, Integer, String };
  std::string name;
  Type type = Type::Real;
};

//! A value of a field: numbers as double (integers are rounded), strings as text.
struct FieldValue {
  double number = 0;
  std::string text;
};

//! A line feature in map coordinates with one value per field.
struct LineFeature {
  std::vector<XY> points;
  std::vector<FieldValue> values;
};

//! A feature of any geometry in map coordinates: a point (one vertex), a line string or a
//! polygon's outer ring (first vertex not repeated), with an optional measure (M, e.g. time
//! in s) per vertex, and one value per field of its layer.
struct Feature {
  std::vector<XY> points;
  std::vector<double> m;  //!< empty, or one measure per point (written where the driver supports M)
  std::vector<FieldValue> values;
};

//! A layer to write: its name, geometry type, fields and features.
struct VectorLayer {
  enum class Geometry { Point, LineString, SimplePolygon };  //!< SimplePolygon: one outer ring, no holes
  std::string name;
  Geometry geometry = Geometry::LineString;
  std::vector<FieldDef> fields;
  std::vector<Feature> features;
  //! An OGR feature style string for the whole layer (e.g. "PEN(c:#000000FF,w:2px)"), or "".
  //! KML turns it into one shared KML style per layer; GeoPackage and GeoJSON do not keep it.
  std::string style;
  //! A description of the layer, kept by GeoPackage and GeoJSON (read back by layerDescription).
  std::string description;
};

//! Writes `layers` with `crs` to one file, atomically. GeoPackage (.gpkg) and KML (.kml) hold
//! one layer each (KML in WGS 84 longitude/latitude, as KML requires, written by afm itself; each
//! layer's `style` becomes a shared KML style); values are set by field name, so a driver's
//! own fields never shift them; a
//! GeoJSON file (.geojson, .json) holds one feature collection, so the layers are merged into
//! one layer named `mergedName` whose first field `layer` names each feature's layer,
//! followed by the union of the layers' fields (a field missing from a feature's layer is
//! null). M values are written to GeoPackage only (LINESTRING M). Throws UsageError for
//! another extension, UsageError when two layers give one field name two types.
void writeVectorLayers(const std::filesystem::path& path, const Crs& crs, const std::vector<VectorLayer>& layers,
                       const std::string& mergedName = "layers");

//! The OGR driver of a multi-layer output (.gpkg: GPKG, .geojson/.json: GeoJSON, .kml: KML),
//! or throws UsageError
//! naming the accepted extensions.
std::string multiLayerDriverFor(const std::filesystem::path& path);

//! A line read from a vector file, in the file's CRS, with its attributes by field name
//! (numbers as numbers, anything else as text).
struct ReadLine {
  std::vector<XY> points;
  std::map<std::string, FieldValue> attributes;
  std::map<std::string, bool> isNumber;  //!< per attribute: whether it is a numeric field
};

//! The lines of a vector file "FILE[:LAYER]".
struct LineSet {
  Crs crs;  //!< empty when the file carries none
  std::vector<ReadLine> lines;
};

//! Reads every line string (multi-line strings split into their parts, polygon rings as
//! closed lines) of every layer of a vector file, or of the layer named after a colon.
//! Throws IoError for a missing or unreadable file, UsageError for an unknown layer,
//! CrsError when layers disagree on their CRS.
LineSet readLines(const std::string& spec);

//! Writes one line layer to a GeoPackage (.gpkg) or GeoJSON (.geojson, .json) file with
//! `crs`, atomically (temporary name, then rename). Throws UsageError for another extension.
void writeLineLayer(const std::filesystem::path& path, const Crs& crs, const std::string& layerName,
                    const std::vector<FieldDef>& fields, const std::vector<LineFeature>& features,
                    const std::string& description = "");

//! The description of the first layer of a vector file "FILE[:LAYER]" (GeoPackage and GeoJSON
//! keep one), or "" when it has none. Throws IoError for a missing or unreadable file.
std::string layerDescription(const std::string& spec);

//! The OGR driver name for an output extension, or throws UsageError naming the accepted ones.
std::string vectorDriverFor(const std::filesystem::path& path);

}  // namespace afm::geo
