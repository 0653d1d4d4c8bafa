#pragma once
//! A run's mapped isobath judged inside its own search zone, the way a surveyor judges a
//! chart of that zone: the reconstructed contour and the truth's isobath both clipped to the
//! zone, compared at an IHO S-44 tolerance, and the completeness against the path flown.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/analysis/ContourCompare.hpp"
#include "afm/analysis/ContourRecon.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/mapping/GridMaps.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::analysis {

//! How the run's pings become a contour.
enum class ContourFrom {
  Edgels,  //!< the crossings of the level chained into lines (what trench_finder maps)
  Tin,     //!< a TIN of the soundings contoured at the level (what a hydrographer draws from a survey)
};
//! "edgels" or "tin"; throws UsageError otherwise.
ContourFrom parseContourFrom(const std::string& name);
std::string contourFromName(ContourFrom from);

//! The isobath at `levelM` from `pings` (time order, navigated positions, local frame) as
//! polylines with x = east, y = north. Edgels: findEdgels with pairs up to `maxPairGapM` apart
//! (default: `maxGapM`), chained by chainEdgels with links up to `maxGapM`.
//! Tin: the pings thinned to one per `tinSpacingM` along the track, triangulated (shoalest of
//! duplicates), contoured. Fewer than three pings, or all on a line, give no line.
std::vector<Polyline> pingContour(const std::vector<PingSample>& pings, double levelM, ContourFrom from, double maxGapM,
                                  double tinSpacingM = 1.0, std::optional<double> maxPairGapM = std::nullopt);

struct ZoneContourOptions {
  ContourFrom from = ContourFrom::Edgels;
  S44Order order = S44Order::Order1a;  //!< the tolerance: this order's THU at the level
  double densifyM = 1;
  std::size_t curvePoints = 20;  //!< checkpoints of the completeness-against-path curve, ≥ 1
  double target = 0.9;           //!< the completeness whose path is reported
  //! Edgels: the longest pair of pings an edgel lies between; default: the link (`maxGapM`).
  std::optional<double> maxPairGapM;
  //! The true depth in the local frame (x = east, y = north), nullopt off the truth's data:
  //! when given, the recon is judged only where the truth has data (CompareOptions::truthDepth).
  std::function<std::optional<double>(double x, double y)> truthDepth;
};

//! The truth TIN's isobath at `levelM` in the local frame (x = east, y = north), clipped to `zone`.
std::vector<Polyline> truthIsobathInZone(const terrain::Tin& truth, double levelM, const Rect& zone);

//! The isobath of `pings` (valid pings, time order, as pingContour takes them) clipped to
//! `zone` and compared with `truthLines` (truthIsobathInZone) at the S-44 tolerance of
//! `options.order`: the comparison (truthToRecon.withinShare is the completeness) and the
//! clipped reconstruction's length. What zoneContourMetrics reports at the end of a run, and
//! what a sweep records of each run without writing its pings.
struct ZoneComparison {
  CompareResult result;
  double reconLengthM = 0;
};
ZoneComparison compareInZone(const std::vector<PingSample>& pings, const std::vector<Polyline>& truthLines,
                             const Rect& zone, double levelM, double maxGapM, const ZoneContourOptions& options);

//! The run's isobath at `levelM` (from its valid pings, as `options.from` says; edgels chained
//! with links up to defaultEdgelLinkM() from pairs up to defaultEdgelPairM()) and the truth TIN's isobath, both in the
//! local frame and clipped to the run's zone (runZone), compared with compareContours; the
//! recon is judged where the truth has data (the TIN's depth), its share off the data
//! counted apart. Returns JSON: method, level_m, tolerance_m, tolerance_source, zone (north_m
//! … west_m, source), truth_length_in_zone_m, recon_length_in_zone_m, completeness,
//! correctness, p95_m (the larger of the two directions), truth_to_recon_p95_m,
//! recon_to_truth_p95_m, recon_off_truth_share (null without a recon in the zone),
//! curve ([path_m, t_s, completeness] at `curvePoints` equal steps of mission time) and
//! reached (for `target`: path_m and t_s of the first time the completeness reaches it,
//! refined by bisection between checkpoints, or null). Throws UsageError when the run has
//! no zone, GeometryError when the true isobath does not enter it.
nlohmann::json zoneContourMetrics(const io::RunDirectory& run, const terrain::TinTerrain& truth, double levelM,
                                  const ZoneContourOptions& options);

//! The run's feature cells split by where they came from: `sensed` (the detector fired on
//! one of the run's own pings in the cell: mapping::mapPings over the run's grid and zone
//! with the mission's detector settings) or `interpolated` (marked by the mapper between
//! crossings without a sensed sample). Counts of each, found (∩ truth), false positives,
//! and recall_sensed, recall_interpolated (each found / true cells; they sum to the recall);
//! `sensed_outside_visited`, the sensed cells the run never visited (0: sensed ⊂ visited).
nlohmann::json cellsBySource(const io::RunDirectory& run, const mapping::GridMaps& maps,
                             const std::vector<unsigned char>& truth, double levelM);

}  // namespace afm::analysis
