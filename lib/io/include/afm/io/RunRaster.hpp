#pragma once
//! The map layers of a run directory as grids ready for GeoTIFF (`afm export-geotiff RUN_DIR`),
//! rebuilt from cells.csv and the grid in summary.json's `mapping`.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "afm/io/GeoTiff.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::io {

//! One exportable layer of a run's maps (docs/formats.md, "GeoTIFF export").
enum class RunLayer {
  Feature,       //!< feature samples per cell (UInt16): 0 in visited non-feature cells, nodata where unvisited
  FeatureDepth,  //!< mean depth of the feature samples (Float32, m): nodata outside feature cells
  Visitation,    //!< 1 in visited cells, 0 elsewhere (UInt16)
  Count,         //!< pings per cell (UInt16): 0 where unvisited
  Depth,         //!< mean filtered bottom depth (Float32, m): nodata where unvisited
  FirstVisit,    //!< time of the first visit (Float32, s since launch): nodata where unvisited
};

//! The layer names the command line accepts, in the order of RunLayer, comma-separated.
std::string runLayerNames();
//! Parses "feature", "feature-depth", "visitation", "count", "depth", "first-visit";
//! throws UsageError naming the value and listing the names otherwise.
RunLayer parseRunLayer(std::string_view name);
//! The command-line name of a layer.
const char* runLayerName(RunLayer layer);

//! A layer's values on the run's grid (GridMaps layout: row 0 south, NaN = nodata) and how
//! to write it (type, nodata, band name and metadata tags).
struct RunGrid {
  mapping::GridSpec grid;
  std::vector<double> values;
  RasterMeta meta;
};

//! The run's grid from summary.json `mapping` (cell_size_m, rows, cols, south_m, west_m).
//! Throws IoError naming the run directory when the run has no maps, ParseError naming
//! summary.json and the key when one is missing or out of range, or when rows × cols is more
//! than mapping::kMaxGridCells (before anything of that size is allocated).
mapping::GridSpec runGrid(const RunDirectory& run);

//! Builds `layer` from the run's cells.csv; counts above 65534 are stored as 65534, so that
//! no count reads as the UInt16 nodata 65535. Tags: AFM_VERSION (this afm), AFM_LAYER (what the
//! values are), AFM_CELL_SIZE_M, AFM_MISSION_NAME and AFM_MISSION_HASH (from the summary),
//! AFM_LEVEL_M (the detect threshold, when the summary has it). Throws IoError when cells.csv
//! is missing, ParseError naming cells.csv and its line for a cell outside the grid.
RunGrid runLayerGrid(const RunDirectory& run, RunLayer layer);

}  // namespace afm::io
