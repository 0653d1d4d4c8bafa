#include "afm/analysis/RunEvaluation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "afm/analysis/LogImport.hpp"
#include "afm/analysis/Metrics.hpp"
#include "afm/analysis/RunProducts.hpp"
#include "afm/analysis/TruthCells.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/io/RunRaster.hpp"
#include "afm/mapping/PingMapper.hpp"

namespace afm::analysis {
namespace {

double numberAt(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) {
    throw ParseError(where + " has no number '" + key + "'");
  }
  return j[key].get<double>();
}

//! The run's own maps, rebuilt from cells.csv on the grid of summary.json's mapping block.
mapping::GridMaps mapsFromCells(const io::RunDirectory& run) {
  const mapping::GridSpec spec = io::runGrid(run);
  mapping::GridMaps maps(spec);
  const std::vector<io::CellRecord> cells = run.cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const io::CellRecord& cell = cells[i];
    const mapping::Cell c{cell.row, cell.col};
    if (!spec.contains(c)) {
      throw ParseError((run.dir / "cells.csv").string() + ":" + std::to_string(i + 2) + ": cell (" +
                       std::to_string(cell.row) + ", " + std::to_string(cell.col) + ") lies outside the run's " +
                       std::to_string(spec.rows) + " × " + std::to_string(spec.cols) + " grid");
    }
    if (cell.visits > 0) maps.visit(c, cell.firstVisitS);
    if (cell.featureCount > 0) maps.addFeature(c, cell.featureMeanDepthM, cell.firstFeatureS);
  }
  return maps;
}

//! Maps built from pings.csv over the zone of the mission's lawnmower or trench_finder.
mapping::PingMap mapsFromPings(const io::RunDirectory& run, double levelM, const EvaluationOptions& o) {
  (void)run.file("mission.msn");
  const auto behaviors = run.missionBehaviors();
  const io::RunBehavior* zoned = nullptr;
  for (const auto& b : *behaviors) {
    if (b.type == "lawnmower" || b.type == "trench_finder") {
      zoned = &b;
      break;
    }
  }
  if (zoned == nullptr) {
    throw ParseError((run.dir / "mission.msn").string() +
                     " has no lawnmower or trench_finder, so no zone to map the pings over");
  }
  const Zone zone{zoned->number("south_lim"), zoned->number("north_lim"), zoned->number("west_lim"),
                  zoned->number("east_lim")};
  mapping::DetectParams dp;
  dp.type = o.detectType;
  dp.follow = o.follow;
  dp.threshM = levelM;
  // The zone is the mission's; only the cell size is the caller's to change.
  const mapping::GridNames names{
      "the zone of " + zoned->type + " in " + (run.dir / "mission.msn").string(), "", option("cell_size_m"), {}};
  return mapping::mapPings(mapperPings(run), zone, o.cellM, dp, names);
}

}  // namespace

nlohmann::json evaluateRun(const io::RunDirectory& run, const terrain::TinTerrain& truth,
                           const EvaluationOptions& options) {
  requireSimulatedRun(run, "afm metrics",
                      "judge its contour against a reference survey instead: afm contour " + run.dir.string() +
                          " -o mapped.gpkg, then afm contour-compare mapped.gpkg --truth SURVEY");
  const auto& s = run.summary;
  const bool hasMaps = run.hasMaps();
  std::optional<double> level = options.levelM;
  if (!level) level = run.featureLevelM();
  if (!level) {
    throw UsageError("the run " + run.dir.string() + " has no feature map of its own; give the feature's depth with " +
                     option("level") + " (for example " + option("level") + " 7)");
  }
  TruthMode mode = TruthMode::Contour;
  std::string modeName = "contour";
  if (hasMaps && run.featureModeName()) {
    modeName = *run.featureModeName();
  } else if (!hasMaps) {
    modeName = mapping::followModeName(options.follow);
  }
  if (modeName == "region") mode = TruthMode::Region;
  if (modeName == "region_outside") mode = TruthMode::RegionOutside;

  std::optional<mapping::GridMaps> maps;
  if (hasMaps) {
    maps = mapsFromCells(run);
  } else {
    maps = std::move(mapsFromPings(run, *level, options).maps);
  }

  // The true track, and the path length along it at each sample.
  const io::CsvTable track = run.track();
  const auto& tt = track.numbers("t");
  const auto& tn = track.numbers("north");
  const auto& te = track.numbers("east");
  MetricsInput in;
  in.maps = &*maps;
  in.truth = trueFeatureCells(truth, maps->spec(), *level, mode);
  std::vector<double> along(track.rows(), 0.0);
  for (std::size_t i = 0; i < track.rows(); ++i) {
    in.truePath.push_back({tt[i], tn[i], te[i]});
    if (i > 0) along[i] = along[i - 1] + std::hypot(tn[i] - tn[i - 1], te[i] - te[i - 1]);
  }
  const std::string where = (run.dir / "summary.json").string() + " (metrics)";
  in.durationS = s.contains("metrics") ? numberAt(s["metrics"], "duration_s", where) : 0.0;
  in.pathLengthM = s.contains("metrics") ? numberAt(s["metrics"], "path_length_m", where) : 0.0;
  const RunMetrics rm = computeMetrics(in);

  nlohmann::json j = toJson(rm);
  j["level_m"] = *level;
  j["mode"] = modeName;
  j["cell_size_m"] = maps->spec().cellM;
  j["source"] = hasMaps ? "run maps" : "pings";
  j["duration_s"] = in.durationS;
  j["path_length_m"] = in.pathLengthM;
  auto pathAt = [&](double t) {
    const auto it = std::upper_bound(tt.begin(), tt.end(), t);
    const std::size_t k = it == tt.begin() ? 0 : static_cast<std::size_t>(it - tt.begin()) - 1;
    return along.empty() ? 0.0 : along[std::min(k, along.size() - 1)];
  };
  nlohmann::json reached = nlohmann::json::object();
  for (double target : {0.5, 0.9, 0.95}) {
    const auto need = static_cast<std::size_t>(std::ceil(target * static_cast<double>(rm.trueCells)));
    nlohmann::json r = nullptr;
    if (rm.trueCells > 0 && need >= 1 && need <= rm.hits.size()) {
      const double t = rm.hits[need - 1][0];
      r = {{"t_s", roundDecimals(t, 1)}, {"path_m", roundDecimals(pathAt(t), 1)}};
    }
    reached[formatDouble(target)] = r;
  }
  j["reached"] = reached;
  nlohmann::json hitsPath = nlohmann::json::array();
  for (const auto& h : rm.hits) hitsPath.push_back(roundDecimals(pathAt(h[0]), 1));
  j["hits_path_m"] = std::move(hitsPath);
  j["cells_by_source"] = cellsBySource(run, *maps, in.truth, *level);
  try {
    ZoneContourOptions zo;
    zo.from = options.contourFrom;
    j["contour"] = zoneContourMetrics(run, truth, *level, zo);
  } catch (const Error& e) {
    if (e.code() != ExitCode::Usage && e.code() != ExitCode::Geometry) throw;
    j["contour"] = nullptr;
    j["contour_unavailable"] = e.marked();
  }
  return j;
}

nlohmann::json compareWithBaseline(const nlohmann::json& run, const nlohmann::json& baseline) {
  if (run["level_m"] != baseline["level_m"] || run["cell_size_m"] != baseline["cell_size_m"]) {
    throw UsageError("the run and its baseline are judged at different levels or cell sizes (" + run["level_m"].dump() +
                     " m in " + run["cell_size_m"].dump() + " m cells against " + baseline["level_m"].dump() +
                     " m in " + baseline["cell_size_m"].dump() + " m cells); give the same " + option("level") +
                     " and " + option("cell_size_m"));
  }
  nlohmann::json c;
  const double r = run["recall"].get<double>(), b = baseline["recall"].get<double>();
  c["recall"] = r;
  c["baseline_recall"] = b;
  c["recall_ratio"] = b > 0 ? nlohmann::json(roundDecimals(r / b, 4)) : nlohmann::json(nullptr);
  // The path each needed to reach the run's final number of true cells found.
  const auto& hr = run["hits"];
  const auto& hb = baseline["hits"];
  const std::size_t found = run["found"].get<std::size_t>();
  c["found"] = found;
  c["baseline_reached"] = found > 0 && hb.size() >= found;
  if (found > 0 && hr.size() >= found) {
    c["t_s"] = hr[found - 1][0];
    c["path_m"] = run["hits_path_m"][found - 1];
  }
  if (found > 0 && hb.size() >= found) {
    c["baseline_t_s"] = hb[found - 1][0];
    c["baseline_path_m"] = baseline["hits_path_m"][found - 1];
    const double pb = c["baseline_path_m"].get<double>();
    c["path_ratio"] =
        pb > 0 ? nlohmann::json(roundDecimals(c["path_m"].get<double>() / pb, 4)) : nlohmann::json(nullptr);
  } else {
    c["baseline_path_m"] = baseline["path_length_m"];  // a lower bound: it never got there
    c["path_ratio"] = nullptr;
  }
  // And the other way round: the path each needed to find as many as the baseline found.
  const std::size_t bfound = baseline["found"].get<std::size_t>();
  nlohmann::json at = {{"found", bfound}};
  if (bfound > 0 && hb.size() >= bfound) at["baseline_path_m"] = baseline["hits_path_m"][bfound - 1];
  if (bfound > 0 && hr.size() >= bfound) {
    at["path_m"] = run["hits_path_m"][bfound - 1];
    const double pb = at["baseline_path_m"].get<double>();
    at["path_ratio"] =
        pb > 0 ? nlohmann::json(roundDecimals(at["path_m"].get<double>() / pb, 4)) : nlohmann::json(nullptr);
  } else {
    at["path_m"] = nullptr;
    at["path_ratio"] = nullptr;
  }
  c["at_baseline_found"] = std::move(at);
  return c;
}

}  // namespace afm::analysis
