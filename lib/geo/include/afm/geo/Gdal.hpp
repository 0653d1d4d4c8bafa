#pragma once
//! GDAL/OGR helpers that keep GDAL types out of afm's public headers.

#include <filesystem>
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

//! Writes one line layer to a GeoPackage (.gpkg) or GeoJSON (.geojson, .json) file with
//! `crs`, atomically (temporary name, then rename). Throws UsageError for another extension.
void writeLineLayer(const std::filesystem::path& path, const Crs& crs, const std::string& layerName,
                    const std::vector<FieldDef>& fields, const std::vector<LineFeature>& features);

//! The OGR driver name for an output extension, or throws UsageError naming the accepted ones.
std::string vectorDriverFor(const std::filesystem::path& path);

}  // namespace afm::geo
