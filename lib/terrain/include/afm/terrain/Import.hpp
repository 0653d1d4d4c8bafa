#pragma once
//! afm import: soundings from text, GDAL rasters and OGR vector layers, reprojected into one
//! projected working CRS, shifted to a local origin and triangulated into a Tin.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "afm/geo/Crs.hpp"
#include "afm/terrain/Tin.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {

//! The sign convention of an input's vertical values.
enum class ZPositive {
  Auto,  //!< elevations for BAG (which stores elevation), depths otherwise
  Up,    //!< elevations (negative below the datum): depth = -z
  Down,  //!< depths, positive down
};
ZPositive parseZPositive(const std::string& text);

//! The most cells afm reads from one raster (10^8, e.g. 10 000 × 10 000), checked from the
//! raster's size before any cell is read; a larger one is a UsageError (docs/errors.md).
inline constexpr std::uint64_t kMaxRasterCells = 100'000'000;

struct ImportOptions {
  std::vector<std::string> inputs;     //!< files; a vector file may be "FILE:LAYER"
  std::optional<std::string> columns;  //!< text: "x,y,z" as header names or 1-based indices
  bool skipBadLines = false;           //!< text: skip and count malformed lines instead of failing
  ZPositive zPositive = ZPositive::Auto;
  //! The inputs' CRS: for inputs that carry none, and (as GDAL's -s_srs) instead of an input's
  //! own CRS, which the report's `warnings` then names. An unknown CRS is always a CrsError.
  std::optional<std::string> sourceSrs;
  std::optional<std::string> targetSrs;             //!< projected working CRS
  int band = 1;                                     //!< raster band, 1-based
  std::vector<std::string> layers;                  //!< vector layers to read (all with depths when empty)
  std::optional<std::string> depthField;            //!< vector attribute holding depth
  std::optional<std::pair<double, double>> origin;  //!< local origin (X, Y) in the working CRS
  std::optional<double> maxEdgeM;                   //!< mask triangles with a longer edge
  std::vector<std::string> clip;                    //!< keep triangles inside these polygons
  std::vector<std::string> exclude;                 //!< mask triangles inside these polygons
  DuplicateRule duplicates = DuplicateRule::Shoalest;
};

struct ImportResult {
  Tin tin;
  nlohmann::json report;  //!< what was read, rejected, merged and masked (also in tin.metadata);
                          //!< `warnings` (when present): sentences for standard error
};

//! Runs the whole import. Throws UsageError, IoError, ParseError, CrsError, GeometryError.
ImportResult importTin(const ImportOptions& options);

//! Points read from one input, in the input's own CRS.
struct RawPoints {
  std::vector<double> x, y, depth;                      //!< depth already positive down
  geo::Crs crs;                                         //!< empty when the input carries none
  std::optional<std::pair<double, double>> originHint;  //!< text: a "# origin: X,Y" line
  nlohmann::json info;                                  //!< per-input report
};

//! Text reader (XYZ/CSV). `sourceSrs` is used when the file has no "# crs:" line.
RawPoints readTextPoints(const std::string& path, const ImportOptions& options);
//! The text reader on text already in memory; `path` names it in messages and the report.
RawPoints parseTextPoints(std::string_view text, const std::string& path, const ImportOptions& options);
//! Whether afm reads `path` as text (by extension: .xyz .csv .txt .tsv .dat .asc excluded).
bool isTextInput(const std::string& path);
//! GDAL raster or OGR vector reader.
RawPoints readGdalPoints(const std::string& path, const ImportOptions& options);

}  // namespace afm::terrain
