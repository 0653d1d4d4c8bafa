#pragma once
//! `afm metrics`: a run directory judged against the truth after the fact — its feature
//! map (or one built from its pings) against the true feature cells of a TIN, and against
//! a baseline run.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "afm/analysis/ZoneContour.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/mapping/Detector.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::analysis {

struct EvaluationOptions {
  //! The feature's depth; default: the run's own (metrics.feature.level_m of summary.json).
  std::optional<double> levelM;
  //! For a run without maps: the cell size and the detector its pings are mapped with
  //! (the zone is that of the mission's lawnmower or trench_finder).
  double cellM = 10;
  mapping::DetectType detectType = mapping::DetectType::Contour;
  mapping::FollowMode follow = mapping::FollowMode::Contour;
  //! How the pings become the contour judged in the zone (`contour` of the report).
  ContourFrom contourFrom = ContourFrom::Edgels;
};

//! Evaluates `run` against `truth`: the run's maps when it has them (cells.csv on the grid
//! of summary.json's `mapping`), else maps built from pings.csv with `options` over the
//! zone of the mission's lawnmower or trench_finder (mapping::mapPings). Returns the
//! metrics of analysis::computeMetrics as JSON (true_cells, found, recall, precision, …,
//! hits), plus `level_m`, `mode`, `cell_size_m`, `source` ("run maps" or "pings"),
//! `path_length_m`, `duration_s`, and `reached`: for recall 0.5, 0.9 and 0.95, the time
//! (s) and true path length (m) at which the run reached it, null when it did not; and
//! `hits_path_m`, the true path length at each point of `hits`; `cells_by_source`
//! (analysis::cellsBySource: sensed and interpolated feature cells counted apart); and
//! `contour`, the mapped isobath judged inside the run's zone at S-44 order 1a
//! (analysis::zoneContourMetrics with `contourFrom`), or null with `contour_unavailable`
//! saying why (no zone, the true isobath does not enter it).
//! Throws afm::UsageError when the run was imported from a vehicle log (it has no truth) or
//! has no maps and no level is given, afm::IoError /
//! afm::ParseError for missing or malformed run files, and when the run's mission.msn has no
//! zone to map (no lawnmower or trench_finder).
nlohmann::json evaluateRun(const io::RunDirectory& run, const terrain::TinTerrain& truth,
                           const EvaluationOptions& options);

//! Compares an evaluation with a baseline's (both from evaluateRun, at the same level and
//! cell size): recall, baseline_recall, recall_ratio; `found` (the run's true cells found)
//! and the time and true path each needed to find as many (t_s, path_m, baseline_t_s,
//! baseline_path_m); `path_ratio` = path_m / baseline_path_m, or null with
//! `baseline_reached` false when the baseline never found as many (baseline_path_m is
//! then its whole path, a lower bound); and `at_baseline_found`, the same for as many
//! true cells as the baseline found (found, path_m — null when the run found fewer —,
//! baseline_path_m, path_ratio). Throws
//! afm::UsageError when the two were judged at different levels or cell sizes.
nlohmann::json compareWithBaseline(const nlohmann::json& run, const nlohmann::json& baseline);

}  // namespace afm::analysis
