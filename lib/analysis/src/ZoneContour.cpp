#include "afm/analysis/ZoneContour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "afm/analysis/RunProducts.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/io/RunRaster.hpp"
#include "afm/mapping/PingMapper.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::analysis {

ContourFrom parseContourFrom(const std::string& name) {
  if (name == "edgels") return ContourFrom::Edgels;
  if (name == "tin") return ContourFrom::Tin;
  throw UsageError(option("contour_from") + " '" + name + "' is not a way to contour pings; give edgels or tin");
}

std::string contourFromName(ContourFrom from) {
  return from == ContourFrom::Edgels ? "edgels" : "tin";
}

std::vector<Polyline> pingContour(const std::vector<PingSample>& pings, double levelM, ContourFrom from, double maxGapM,
                                  double tinSpacingM, std::optional<double> maxPairGapM) {
  std::vector<Polyline> out;
  if (from == ContourFrom::Edgels) {
    for (const auto& line : chainEdgels(findEdgels(pings, levelM, maxPairGapM.value_or(maxGapM)), maxGapM)) {
      Polyline p;
      p.reserve(line.points.size());
      for (const auto& q : line.points) p.push_back({q.east, q.north});
      out.push_back(std::move(p));
    }
    return out;
  }
  std::vector<terrain::Vertex> v;
  double lastN = std::numeric_limits<double>::quiet_NaN(), lastE = lastN;
  bool shallower = false, deeper = false;
  for (const auto& p : pings) {
    if (!v.empty() && std::hypot(p.north - lastN, p.east - lastE) < tinSpacingM) continue;
    v.push_back({p.north, p.east, p.depthM});
    lastN = p.north;
    lastE = p.east;
    shallower = shallower || p.depthM < levelM;
    deeper = deeper || p.depthM >= levelM;
  }
  if (v.size() < 3 || !shallower || !deeper) return out;
  try {
    const auto tin = terrain::triangulate(std::move(v), terrain::DuplicateRule::Shoalest);
    for (const auto& iso : terrain::isolines(tin, {levelM})) {
      Polyline p;
      p.reserve(iso.points.size());
      for (const auto& q : iso.points) p.push_back({q.east, q.north});
      out.push_back(std::move(p));
    }
  } catch (const GeometryError&) {
    // all soundings on one line: no surface, no contour
  }
  return out;
}

std::vector<Polyline> truthIsobathInZone(const terrain::Tin& truth, double levelM, const Rect& zone) {
  std::vector<Polyline> lines;
  for (const auto& iso : terrain::isolines(truth, {levelM})) {
    Polyline p;
    for (const auto& q : iso.points) p.push_back({q.east, q.north});
    lines.push_back(std::move(p));
  }
  return clipToRect(lines, zone);
}

ZoneComparison compareInZone(const std::vector<PingSample>& pings, const std::vector<Polyline>& truthLines,
                             const Rect& zone, double levelM, double maxGapM, const ZoneContourOptions& o) {
  CompareOptions co;
  co.levelM = levelM;
  co.toleranceM = s44HorizontalUncertaintyM(o.order, levelM);
  co.densifyM = o.densifyM;
  co.allowEmptyRecon = true;
  co.truthDepth = o.truthDepth;
  auto recon = clipToRect(pingContour(pings, levelM, o.from, maxGapM, 1.0, o.maxPairGapM), zone);
  ZoneComparison z;
  z.result = compareContours(recon, truthLines, co);
  z.reconLengthM = totalLength(recon);
  return z;
}

nlohmann::json zoneContourMetrics(const io::RunDirectory& run, const terrain::TinTerrain& truth, double levelM,
                                  const ZoneContourOptions& o) {
  const auto zone = runZone(run);
  if (!zone) {
    throw UsageError("the run " + run.dir.string() +
                     " has no zone (no behavior with north_lim, south_lim, east_lim and west_lim, no map grid)");
  }
  const Rect rect{zone->west, zone->south, zone->east, zone->north};
  const std::vector<Polyline> truthLines = truthIsobathInZone(truth.tin(), levelM, rect);
  if (truthLines.empty()) {
    throw GeometryError("the true isobath at " + formatDouble(levelM) + " m does not enter the zone of " +
                        run.dir.string() + " (N " + formatDouble(zone->north) + ", S " + formatDouble(zone->south) +
                        ", E " + formatDouble(zone->east) + ", W " + formatDouble(zone->west) +
                        " m); give a level or zone where it does");
  }
  const auto cellM = runCellM(run);
  const double maxGapM = defaultEdgelLinkM(cellM);
  ZoneContourOptions edgelOptions = o;
  if (!edgelOptions.maxPairGapM) edgelOptions.maxPairGapM = defaultEdgelPairM(cellM);
  const auto pings = validPings(run);
  const double toleranceM = s44HorizontalUncertaintyM(o.order, levelM);

  // The completeness checkpoints need only the truth's distances to the recon; the recon's
  // to the truth, judged where the truth has data, are reported for the whole run alone.
  auto judge = [&](double tEnd, bool whole = false) {
    const auto end =
        std::upper_bound(pings.begin(), pings.end(), tEnd, [](double t, const PingSample& p) { return t < p.t; });
    const std::vector<PingSample> prefix(pings.begin(), end);
    ZoneContourOptions zo = edgelOptions;
    if (whole) {
      // The samples come along the lines, so each walk starts from the last one's triangle.
      zo.truthDepth = [&truth, hint = terrain::TerrainHint{}](double x, double y) mutable {
        return truth.depthAt(y, x, hint);
      };
    }
    auto z = compareInZone(prefix, truthLines, rect, levelM, maxGapM, zo);
    return std::pair{z.result, z.reconLengthM};
  };

  // The true path length at time t, from track.csv.
  const io::CsvTable track = run.track();
  const auto& tt = track.numbers("t");
  const auto& tn = track.numbers("north");
  const auto& te = track.numbers("east");
  std::vector<double> along(tt.size(), 0.0);
  for (std::size_t i = 1; i < tt.size(); ++i)
    along[i] = along[i - 1] + std::hypot(tn[i] - tn[i - 1], te[i] - te[i - 1]);
  auto pathAt = [&](double t) {
    const auto it = std::upper_bound(tt.begin(), tt.end(), t);
    const std::size_t k = it == tt.begin() ? 0 : static_cast<std::size_t>(it - tt.begin()) - 1;
    return along.empty() ? 0.0 : along[std::min(k, along.size() - 1)];
  };
  const double tMax = tt.empty() ? 0.0 : tt.back();

  const auto [full, reconLen] = judge(std::numeric_limits<double>::infinity(), true);
  nlohmann::json j;
  j["method"] = contourFromName(o.from);
  j["level_m"] = levelM;
  j["tolerance_m"] = roundMm(toleranceM);
  j["tolerance_source"] =
      "IHO S-44 (6th edition) order " + s44OrderName(o.order) + " THU at " + formatDouble(levelM) + " m";
  j["zone"] = {{"north_m", zone->north},
               {"south_m", zone->south},
               {"east_m", zone->east},
               {"west_m", zone->west},
               {"source", zone->source}};
  j["truth_length_in_zone_m"] = roundMm(totalLength(truthLines));
  j["recon_length_in_zone_m"] = roundMm(reconLen);
  j["completeness"] = roundDecimals(full.truthToRecon.withinShare, 6);
  j["correctness"] = full.reconToTruth.samples > 0 ? nlohmann::json(roundDecimals(full.reconToTruth.withinShare, 6))
                                                   : nlohmann::json();
  const double p95 = std::max(full.truthToRecon.p95M, full.reconToTruth.p95M);
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(roundMm(v)) : nlohmann::json(); };
  j["p95_m"] = finite(p95);
  j["truth_to_recon_p95_m"] = finite(full.truthToRecon.p95M);
  j["recon_to_truth_p95_m"] = full.reconToTruth.samples > 0 ? finite(full.reconToTruth.p95M) : nlohmann::json();
  j["recon_off_truth_share"] = reconLen > 0 ? nlohmann::json(roundDecimals(full.offTruthShare, 6)) : nlohmann::json();

  const std::size_t n = std::max<std::size_t>(1, o.curvePoints);
  nlohmann::json curve = nlohmann::json::array();
  std::optional<double> lo, hi;  // the checkpoint before and at the first reaching the target
  double prevT = 0;
  for (std::size_t k = 1; k <= n; ++k) {
    const double t = tMax * static_cast<double>(k) / static_cast<double>(n);
    const double c = k == n ? full.truthToRecon.withinShare : judge(t).first.truthToRecon.withinShare;
    curve.push_back({roundDecimals(pathAt(t), 1), roundDecimals(t, 1), roundDecimals(c, 6)});
    if (!hi && c >= o.target) {
      lo = prevT;
      hi = t;
    }
    prevT = t;
  }
  j["curve"] = std::move(curve);
  nlohmann::json reached = nullptr;
  if (hi) {
    double a = *lo, b = *hi;
    for (int i = 0; i < 6; ++i) {
      const double mid = 0.5 * (a + b);
      if (judge(mid).first.truthToRecon.withinShare >= o.target) {
        b = mid;
      } else {
        a = mid;
      }
    }
    reached = {{"path_m", roundDecimals(pathAt(b), 1)}, {"t_s", roundDecimals(b, 1)}};
  }
  j["target"] = o.target;
  j["reached"] = reached;
  return j;
}

nlohmann::json cellsBySource(const io::RunDirectory& run, const mapping::GridMaps& maps,
                             const std::vector<unsigned char>& truth, double levelM) {
  const auto& spec = maps.spec();
  Zone zone{spec.southM, spec.northM(), spec.westM, spec.eastM()};
  if (const auto z = runZone(run)) zone = {z->south, z->north, z->west, z->east};
  // The detector of the mission's mapper (mission.msn as afm simulate wrote it); without a
  // mission, the default contour detector at the level.
  std::optional<io::RunBehavior> mapper;
  if (const auto bs = run.missionBehaviors()) {
    for (const auto& b : *bs) {
      if (b.type == "trench_finder" || b.type == "lawnmower") {
        mapper = b;
        break;
      }
    }
  }
  const mapping::DetectParams dp = runDetector(mapper ? &*mapper : nullptr, levelM);
  const auto sensed = mapping::mapPings(mapperPings(run), zone, spec.cellM, dp);
  const auto& sspec = sensed.maps.spec();

  std::size_t trueCells = 0, sensedCells = 0, interpCells = 0, foundSensed = 0, foundInterp = 0;
  std::size_t sensedOutsideVisited = 0;
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c) {
      const mapping::Cell cell{r, c};
      const std::size_t i =
          static_cast<std::size_t>(r) * static_cast<std::size_t>(spec.cols) + static_cast<std::size_t>(c);
      const bool isTrue = truth.at(i) != 0;
      trueCells += isTrue ? 1 : 0;
      if (!maps.isFeature(cell)) continue;
      // The same grid when the zone is the map's: look the cell up by its centre.
      const auto centre = spec.centre(cell);
      const auto sc = sspec.cellAt(centre.north, centre.east);
      const bool s = sc && sensed.maps.isFeature(*sc);
      if (s) {
        ++sensedCells;
        foundSensed += isTrue ? 1 : 0;
        if (!maps.visited(cell)) ++sensedOutsideVisited;
      } else {
        ++interpCells;
        foundInterp += isTrue ? 1 : 0;
      }
    }
  }
  auto share = [&](std::size_t k) {
    return trueCells > 0 ? roundDecimals(static_cast<double>(k) / static_cast<double>(trueCells), 6) : 0.0;
  };
  return {{"sensed_cells", sensedCells},
          {"interpolated_cells", interpCells},
          {"found_sensed", foundSensed},
          {"found_interpolated", foundInterp},
          {"false_positives_sensed", sensedCells - foundSensed},
          {"false_positives_interpolated", interpCells - foundInterp},
          {"recall_sensed", share(foundSensed)},
          {"recall_interpolated", share(foundInterp)},
          {"sensed_outside_visited", sensedOutsideVisited}};
}

}  // namespace afm::analysis
