#pragma once
//! Judging a simulated run against the truth, which the simulator keeps to itself: the
//! feature map (trench_finder's own, or one built passively from a lawnmower's pings) set
//! against the true feature cells of the terrain. `afm simulate` calls this for
//! summary.json's metrics.feature and hits.csv; a sweep calls it for its tables.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/analysis/Metrics.hpp"
#include "afm/io/RunModel.hpp"
#include "afm/mapping/Detector.hpp"
#include "afm/mapping/GridMaps.hpp"
#include "afm/mapping/PingMapper.hpp"
#include "afm/mission/Mission.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::analysis {

//! How a mission's pings are mapped when no behavior keeps maps: the zone and cells of its
//! first lawnmower with a detect_thresh, and that detector.
struct PassiveMapSpec {
  std::string behavior;  //!< "lawnmower"
  Zone zone;
  double cellM = 10;
  mapping::DetectParams detect;
};

//! The passive mapping a mission asks for, if any (a lawnmower with detect_thresh). Throws
//! SimulationError naming the lawnmower's line when its zone and cell size make a grid of
//! more than mapping::kMaxGridCells cells (mapping::GridSpec::forZone).
std::optional<PassiveMapSpec> passiveMapSpec(const mission::Mission& mission);

//! The truth a run's map is judged against.
struct FeatureJudgement {
  nlohmann::json feature;                        //!< metrics.feature of summary.json
  std::vector<std::array<double, 2>> truthHits;  //!< (t, true feature cells found so far)
};

//! Judges `maps`, built with `detect`, against the true feature cells of `truth` at
//! detect.threshM (the cells the isobath crosses, or the region on its side in the region
//! modes); `truePath` is the true track, `durationS` and `pathLengthM` the run's.
FeatureJudgement judgeFeature(const mapping::GridMaps& maps, const mapping::DetectParams& detect,
                              const terrain::TinTerrain& truth, std::vector<TrackSample> truePath, double durationS,
                              double pathLengthM);

//! The true track counted per cell of the map grid: what the time on target needs, in
//! memory bounded by the grid whatever the length of the run.
class PathCells {
 public:
  explicit PathCells(const mapping::GridSpec& grid) : grid_(grid), counts_(grid.cellCount(), 0) {}
  void add(double north, double east) {
    ++samples_;
    if (const auto c = grid_.cellAt(north, east)) ++counts_[static_cast<std::size_t>(grid_.index(*c))];
  }
  [[nodiscard]] const mapping::GridSpec& grid() const { return grid_; }
  [[nodiscard]] const std::vector<std::uint64_t>& counts() const { return counts_; }
  [[nodiscard]] std::uint64_t samples() const { return samples_; }

 private:
  mapping::GridSpec grid_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t samples_ = 0;
};

//! judgeFeature with the true track counted per cell (the same figures as the whole track
//! gives). Throws afm::Error when `path` is on another grid than `maps`.
FeatureJudgement judgeFeature(const mapping::GridMaps& maps, const mapping::DetectParams& detect,
                              const terrain::TinTerrain& truth, const PathCells& path, double durationS,
                              double pathLengthM);

//! hits.csv's rows: each point of the mapped curve `hits` (t, feature cells) with the true
//! cells found by then (from `truthHits`).
std::vector<io::HitRecord> hitRecords(const std::vector<std::array<double, 2>>& hits,
                                      const std::vector<std::array<double, 2>>& truthHits);

}  // namespace afm::analysis
