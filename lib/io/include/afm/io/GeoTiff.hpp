#pragma once
//! GeoTIFF output of one grid layer (GDAL, kept out of this header).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "afm/geo/Crs.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::io {

//! The sample type stored in the file.
enum class RasterType {
  Float32,  //!< depths, times (DEFLATE with the floating-point predictor, PREDICTOR=3)
  UInt16,   //!< counts (DEFLATE with horizontal differencing, PREDICTOR=2)
};

//! What describes a layer besides its values.
struct RasterMeta {
  std::string layerName;    //!< the LAYER metadata item (and the band description when `description` is "")
  std::string description;  //!< the band description: what a value is, in words
  std::string unit;         //!< the band's unit ("metre", "s"), or "" for counts
  std::map<std::string, std::string> tags;  //!< dataset metadata items (may override LAYER)
  double nodata =
      0;  //!< written for NaN and infinite cells (and Float32 cells beyond float's range); may be NaN for Float32
  RasterType type = RasterType::Float32;
  bool cog = false;  //!< Cloud-Optimised GeoTIFF (COG driver, with overviews) instead of a plain tiled GeoTIFF
};

//! The band description of a depth layer: "WHAT, metres, positive down, below MLLW" when
//! `crs` is compound with a vertical datum (its name without " depth"), else "WHAT below the
//! survey's datum, metres, positive down".
std::string depthBandDescription(const std::string& what, const geo::Crs& crs);

//! Writes `values` (one per cell, row-major, row 0 = south: the GridMaps layout) as a
//! single-band GeoTIFF in `frame`'s projected CRS, compound with its vertical datum when it
//! has one (none written when the CRS is empty), with the band's description and unit.
//!
//! The raster is north-up: pixel row 0 is the grid's northern row. The geotransform is
//! (originX + westM, cellM, 0, originY + northM, 0, −cellM), so pixel (i, j) covers grid cell
//! (rows − 1 − i, j). NaN values are written as meta.nodata. UInt16 values are rounded to the
//! nearest integer and clamped to [0, 65535]. Compression DEFLATE with a predictor, tiled with
//! 256 × 256 blocks; with meta.cog the COG driver writes overviews (AVERAGE resampling for
//! Float32, NEAREST for UInt16) when the raster is larger than a block.
//!
//! Atomic: written under a temporary name beside `path`, then renamed onto it; on failure no
//! file is left. Throws afm::IoError naming `path` when it cannot be written (missing
//! directory, GDAL failure), afm::UsageError for a nodata value UInt16 cannot hold,
//! afm::CrsError when GDAL cannot read the CRS, afm::Error (internal) when `values` does not
//! match `grid` or the grid is empty.
void writeGridGeoTiff(const std::filesystem::path& path, const mapping::GridSpec& grid,
                      const std::vector<double>& values, const geo::LocalFrame& frame, const RasterMeta& meta);

}  // namespace afm::io
