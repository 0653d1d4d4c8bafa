#include "afm/analysis/RunJudge.hpp"

#include <string>

#include "afm/analysis/TruthCells.hpp"
#include "afm/core/Error.hpp"

namespace afm::analysis {

std::optional<PassiveMapSpec> passiveMapSpec(const mission::Mission& m) {
  for (const auto& b : m.behaviors) {
    if (b.type != "lawnmower" || !b.has("detect_thresh")) continue;
    PassiveMapSpec s;
    s.behavior = b.type;
    s.detect.type = mapping::parseDetectType(b.choice("detect_type"));
    s.detect.threshM = b.number("detect_thresh");
    s.detect.deadBandM = b.number("dead_band");
    s.detect.follow = mapping::parseFollowMode(b.choice("follow_mode"));
    s.zone = {b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim")};
    s.cellM = b.number("cell_size");
    // Its map is made from the pings as they come, so its grid is checked before the run,
    // as trench_finder's is when its behavior is built (behavior::makeBehaviors).
    try {
      (void)mapping::GridSpec::forZone(s.zone.south, s.zone.north, s.zone.west, s.zone.east, s.cellM,
                                       mapping::behaviorGridNames());
    } catch (const UsageError& e) {
      throw SimulationError(m.source + ":" + std::to_string(b.line) + ": behavior " + b.type + ": " + e.what());
    }
    return s;
  }
  return std::nullopt;
}

namespace {

TruthMode truthMode(const mapping::DetectParams& dp) {
  return dp.follow == mapping::FollowMode::Region          ? TruthMode::Region
         : dp.follow == mapping::FollowMode::RegionOutside ? TruthMode::RegionOutside
                                                           : TruthMode::Contour;
}

FeatureJudgement judged(RunMetrics rm, const mapping::DetectParams& dp) {
  FeatureJudgement out;
  out.feature = toJson(rm);
  out.feature.erase("hits");
  out.feature["level_m"] = dp.threshM;
  out.feature["mode"] = mapping::followModeName(dp.follow);
  out.truthHits = std::move(rm.hits);
  return out;
}

}  // namespace

FeatureJudgement judgeFeature(const mapping::GridMaps& maps, const mapping::DetectParams& dp,
                              const terrain::TinTerrain& truth, std::vector<TrackSample> truePath, double durationS,
                              double pathLengthM) {
  MetricsInput in;
  in.maps = &maps;
  in.truth = trueFeatureCells(truth, maps.spec(), dp.threshM, truthMode(dp));
  in.truePath = std::move(truePath);
  in.durationS = durationS;
  in.pathLengthM = pathLengthM;
  return judged(computeMetrics(in), dp);
}

FeatureJudgement judgeFeature(const mapping::GridMaps& maps, const mapping::DetectParams& dp,
                              const terrain::TinTerrain& truth, const PathCells& path, double durationS,
                              double pathLengthM) {
  const auto& g = maps.spec();
  const auto& p = path.grid();
  if (g.rows != p.rows || g.cols != p.cols || g.cellM != p.cellM || g.southM != p.southM || g.westM != p.westM) {
    throw Error("judgeFeature: the track was counted on another grid than the maps'");
  }
  MetricsInput in;
  in.maps = &maps;
  in.truth = trueFeatureCells(truth, g, dp.threshM, truthMode(dp));
  in.durationS = durationS;
  in.pathLengthM = pathLengthM;
  RunMetrics rm = computeMetrics(in);
  std::uint64_t onTarget = 0;
  for (std::size_t i = 0; i < in.truth.size(); ++i) {
    if (in.truth[i] != 0) onTarget += path.counts()[i];
  }
  rm.timeOnTargetShare =
      path.samples() == 0 ? 0.0 : static_cast<double>(onTarget) / static_cast<double>(path.samples());
  return judged(std::move(rm), dp);
}

std::vector<io::HitRecord> hitRecords(const std::vector<std::array<double, 2>>& hits,
                                      const std::vector<std::array<double, 2>>& truthHits) {
  std::vector<io::HitRecord> out;
  out.reserve(hits.size());
  std::size_t k = 0;
  long long found = 0;
  for (const auto& h : hits) {
    while (k < truthHits.size() && truthHits[k][0] <= h[0]) found = static_cast<long long>(truthHits[k++][1]);
    out.push_back({h[0], static_cast<long long>(h[1]), found});
  }
  return out;
}

}  // namespace afm::analysis
