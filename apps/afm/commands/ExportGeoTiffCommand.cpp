#include "ExportGeoTiffCommand.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Version.hpp"
#include "afm/io/GeoTiff.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/io/RunRaster.hpp"
#include "afm/terrain/Rasterize.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::cli {
namespace {

void requireTiffExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".tif" && ext != ".tiff") {
    throw UsageError("--output '" + path + "' does not end in .tif or .tiff; afm export-geotiff writes GeoTIFF only");
  }
}

}  // namespace

void ExportGeoTiffCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "A run directory (afm simulate -o or afm import-log -o) or a TIN file (.afmtin)")
      ->required();
  addOutputOption(app, "-o,--output", output_, "The GeoTIFF to write (.tif or .tiff)")->required();
  app.add_option("--layer", layer_, "Run directories: the layer, one of " + io::runLayerNames());
  cellSizeOption_ = app.add_option("--cell-size-m", cellSizeM_, "TIN files: the side of a pixel (m), > 0");
  app.add_flag("--cog", cog_, "Write a Cloud-Optimised GeoTIFF with overviews");
  addJsonOption(app);
}

int ExportGeoTiffCommand::run() {
  requireTiffExtension(output_);
  const bool cellSizeGiven = cellSizeOption_->count() > 0;
  nlohmann::json report;
  report["input"] = input_;
  report["output"] = output_;
  geo::LocalFrame frame;
  mapping::GridSpec grid;
  std::vector<double> values;
  io::RasterMeta meta;
  if (std::filesystem::is_directory(input_)) {
    if (layer_.empty()) throw UsageError("--layer is required for a run directory; use one of " + io::runLayerNames());
    if (cellSizeGiven) {
      throw UsageError("--cell-size-m applies to a TIN only; a run's layers keep the run's own cell size");
    }
    const io::RunLayer layer = io::parseRunLayer(layer_);
    const io::RunDirectory run = io::openRunDirectory(input_);
    io::RunGrid g = io::runLayerGrid(run, layer);
    frame = run.frame;
    grid = g.grid;
    values = std::move(g.values);
    meta = std::move(g.meta);
    report["layer"] = io::runLayerName(layer);
  } else {
    if (!layer_.empty() && layer_ != "depth") {
      throw UsageError("--layer '" + layer_ + "' is not a layer of a TIN; a TIN has only 'depth'");
    }
    if (!std::filesystem::exists(input_)) throw IoError("cannot open '" + input_ + "': no such file");
    if (!(cellSizeM_ > 0) || !std::isfinite(cellSizeM_)) {
      throw UsageError(cellSizeGiven
                           ? "--cell-size-m is " + formatDouble(cellSizeM_) + ", but should be a number greater than 0"
                           : std::string("--cell-size-m is required for a TIN; give the pixel size in metres, e.g. "
                                         "--cell-size-m 1"));
    }
    const terrain::TinTerrain terrain(terrain::readTin(input_));
    terrain::DepthGrid d = terrain::rasterizeTin(terrain, cellSizeM_);
    frame = terrain.tin().frame;
    grid = mapping::GridSpec{d.southM, d.westM, d.cellM, d.rows, d.cols};
    values = std::move(d.depths);
    meta.layerName = "depth";
    meta.description = io::depthBandDescription("depth of the TIN", frame.crs);
    meta.unit = "metre";
    meta.type = io::RasterType::Float32;
    meta.nodata = -9999;
    meta.tags = {{"AFM_VERSION", afm::version()},
                 {"AFM_LAYER", "depth of the TIN at the pixel centre, linear in its triangle (m)"},
                 {"AFM_CELL_SIZE_M", formatDouble(cellSizeM_)},
                 {"AFM_TIN_HASH", hashFile(input_)}};
    report["layer"] = "depth";
  }
  meta.cog = cog_;
  io::writeGridGeoTiff(output_, grid, values, frame, meta);

  std::size_t valid = 0;
  for (double v : values) valid += std::isnan(v) ? 0 : 1;
  report["type"] = meta.type == io::RasterType::Float32 ? "Float32" : "UInt16";
  report["nodata"] = meta.nodata;
  report["cog"] = cog_;
  report["cell_size_m"] = grid.cellM;
  report["rows"] = grid.rows;
  report["cols"] = grid.cols;
  report["valid_pixels"] = valid;
  report["crs"] = crsReport(frame.crs);
  report["bounds_local"] = {{"north", {grid.southM, grid.northM()}}, {"east", {grid.westM, grid.eastM()}}};
  report["bounds_map"] = {{"x", {frame.toX(grid.westM), frame.toX(grid.eastM())}},
                          {"y", {frame.toY(grid.southM), frame.toY(grid.northM())}}};
  report["tags"] = meta.tags;
  emit(report);
  return 0;
}

}  // namespace afm::cli
