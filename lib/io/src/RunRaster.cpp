#include "afm/io/RunRaster.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/Version.hpp"

namespace afm::io {
namespace {

struct LayerInfo {
  RunLayer layer;
  const char* name;
  const char* band;  // band description and LAYER item
  const char* what;  // AFM_LAYER
  RasterType type;
  double nodata;
};

constexpr double kNoDepth = -9999;
constexpr double kNoCount = 65535;

const std::array<LayerInfo, 6> kLayers = {{
    {RunLayer::Feature, "feature", "feature", "feature samples per cell (0 = visited, not a feature cell)",
     RasterType::UInt16, kNoCount},
    {RunLayer::FeatureDepth, "feature-depth", "feature_depth", "mean depth of the feature samples (m)",
     RasterType::Float32, kNoDepth},
    {RunLayer::Visitation, "visitation", "visitation", "1 = visited, 0 = not visited", RasterType::UInt16, kNoCount},
    {RunLayer::Count, "count", "count", "pings per cell", RasterType::UInt16, kNoCount},
    {RunLayer::Depth, "depth", "depth", "mean filtered bottom depth (m)", RasterType::Float32, kNoDepth},
    {RunLayer::FirstVisit, "first-visit", "first_visit", "time of the first visit (s since launch)",
     RasterType::Float32, kNoDepth},
}};

const LayerInfo& info(RunLayer layer) {
  for (const auto& l : kLayers) {
    if (l.layer == layer) return l;
  }
  throw Error("unknown run layer");
}

//! A number in summary.json's `mapping`; ParseError naming the key otherwise.
double mappingNumber(const RunDirectory& run, const char* key) {
  const auto& m = run.summary["mapping"];
  if (!m.is_object() || !m.contains(key) || !m[key].is_number()) {
    throw ParseError((run.dir / "summary.json").string() + ": mapping." + key +
                     " is missing or not a number; re-run afm simulate to rewrite the run");
  }
  return m[key].get<double>();
}

}  // namespace

std::string runLayerNames() {
  std::string s;
  for (const auto& l : kLayers) s += (s.empty() ? "" : ", ") + std::string(l.name);
  return s;
}

RunLayer parseRunLayer(std::string_view name) {
  for (const auto& l : kLayers) {
    if (name == l.name) return l.layer;
  }
  throw UsageError(option("layer") + " '" + std::string(name) + "' is not a layer of a run; use one of " +
                   runLayerNames());
}

const char* runLayerName(RunLayer layer) {
  return info(layer).name;
}

mapping::GridSpec runGrid(const RunDirectory& run) {
  if (!run.hasMaps()) {
    throw IoError("the run directory " + run.dir.string() +
                  " has no maps (its summary.json has no 'mapping'); only a run whose mission builds a feature map "
                  "(trench_finder, or a lawnmower given a detect_thresh) has layers to export");
  }
  mapping::GridSpec g;
  g.cellM = mappingNumber(run, "cell_size_m");
  g.southM = mappingNumber(run, "south_m");
  g.westM = mappingNumber(run, "west_m");
  const double rows = mappingNumber(run, "rows");
  const double cols = mappingNumber(run, "cols");
  const std::string where = (run.dir / "summary.json").string() + ": mapping.";
  if (!std::isfinite(g.cellM) || !(g.cellM > 0)) {
    throw ParseError(where + "cell_size_m is " + formatDouble(g.cellM) + ", but should be greater than 0");
  }
  for (const auto& [key, v] : {std::pair{"rows", rows}, {"cols", cols}}) {
    if (!(v >= 1 && v <= 1e6 && std::floor(v) == v)) {
      throw ParseError(where + key + " is " + formatDouble(v) + ", but should be a whole number from 1 to 1000000");
    }
  }
  // No grid afm makes is larger (mapping::GridSpec::forZone): checked before a layer of it is allocated.
  if (rows * cols > static_cast<double>(mapping::kMaxGridCells)) {
    throw ParseError(where + "rows × mapping.cols is " + formatCount(rows) + " × " + formatCount(cols) + " = " +
                     formatCount(rows * cols) + " cells, more than the " + std::to_string(mapping::kMaxGridCells) +
                     " of a map grid afm makes; re-run afm simulate to rewrite the run");
  }
  g.rows = static_cast<int>(rows);
  g.cols = static_cast<int>(cols);
  return g;
}

RunGrid runLayerGrid(const RunDirectory& run, RunLayer layer) {
  const LayerInfo& li = info(layer);
  RunGrid out;
  out.grid = runGrid(run);
  const std::vector<CellRecord> cells = run.cells();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Unvisited cells: no data, except for the layers where "none" is a value (0 pings, not visited).
  const bool zeroWhereUnvisited = layer == RunLayer::Visitation || layer == RunLayer::Count;
  out.values.assign(out.grid.cellCount(), zeroWhereUnvisited ? 0.0 : nan);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellRecord& cell = cells[i];
    const mapping::Cell at{cell.row, cell.col};
    if (!out.grid.contains(at)) {
      throw ParseError((run.dir / "cells.csv").string() + ":" + std::to_string(i + 2) + ": cell (row " +
                       std::to_string(cell.row) + ", col " + std::to_string(cell.col) +
                       ") is outside the run's grid of " + std::to_string(out.grid.rows) + " rows and " +
                       std::to_string(out.grid.cols) + " columns");
    }
    double v = 0;
    switch (layer) {
      case RunLayer::Feature:
        v = cell.featureCount;
        break;
      case RunLayer::Visitation:
        v = 1.0;
        break;
      case RunLayer::Count:
        v = cell.visits;
        break;
      case RunLayer::FeatureDepth:
        v = cell.featureMeanDepthM;
        break;
      case RunLayer::Depth:
        v = cell.meanDepthM;
        break;
      case RunLayer::FirstVisit:
        v = cell.firstVisitS;
        break;
    }
    // A count never reads as nodata: the largest one stored is one below it.
    if (li.type == RasterType::UInt16 && v > kNoCount - 1) v = kNoCount - 1;
    out.values[static_cast<std::size_t>(out.grid.index(at))] = v;
  }

  out.meta.layerName = li.band;
  switch (layer) {
    case RunLayer::Feature:
      out.meta.description = "feature samples per cell (a count; 0 = visited, not a feature cell)";
      break;
    case RunLayer::FeatureDepth:
      out.meta.description = runDepthBandDescription("mean depth of the feature samples per cell", run.frame.crs,
                                                     importedLog(run.summary));
      out.meta.unit = "metre";
      break;
    case RunLayer::Visitation:
      out.meta.description = "visited cells (1 = visited, 0 = not visited)";
      break;
    case RunLayer::Count:
      out.meta.description = "pings per cell (a count)";
      break;
    case RunLayer::Depth:
      out.meta.description =
          runDepthBandDescription("mean filtered bottom depth per cell", run.frame.crs, importedLog(run.summary));
      out.meta.unit = "metre";
      break;
    case RunLayer::FirstVisit:
      out.meta.description = "time of the first visit, seconds since launch";
      out.meta.unit = "s";
      break;
  }
  out.meta.type = li.type;
  out.meta.nodata = li.nodata;
  out.meta.tags = {
      {"AFM_VERSION", version()}, {"AFM_LAYER", li.what}, {"AFM_CELL_SIZE_M", formatDouble(out.grid.cellM)}};
  const auto& s = run.summary;
  if (s.contains("mission") && s["mission"].is_object()) {
    if (s["mission"].contains("hash") && s["mission"]["hash"].is_string()) {
      out.meta.tags["AFM_MISSION_HASH"] = s["mission"]["hash"].get<std::string>();
    }
    if (!run.missionName.empty()) out.meta.tags["AFM_MISSION_NAME"] = run.missionName;
  }
  if (const auto level = run.featureLevelM()) out.meta.tags["AFM_LEVEL_M"] = formatDouble(*level);
  return out;
}

}  // namespace afm::io
