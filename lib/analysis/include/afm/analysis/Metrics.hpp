#pragma once
//! How well a mission mapped the true feature: detection counts, recall, precision, time on
//! target and the discovery curve.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "afm/mapping/GridMaps.hpp"

namespace afm::analysis {

//! A true (not navigated) vehicle position at time t (s), local frame (m).
struct TrackSample {
  double t = 0;
  double north = 0;
  double east = 0;
};

struct MetricsInput {
  const mapping::GridMaps* maps = nullptr;  //!< the mission's maps (not owned)
  std::vector<unsigned char> truth;         //!< row-major true-cell flags on maps->spec() (trueFeatureCells)
  std::vector<TrackSample> truePath;        //!< the true track, any sampling
  double durationS = 0;                     //!< mission duration (s)
  double pathLengthM = 0;                   //!< length travelled (m)
};

struct RunMetrics {
  std::size_t trueCells = 0;       //!< cells flagged in truth
  std::size_t mappedCells = 0;     //!< cells with featureCount > 0
  std::size_t found = 0;           //!< mapped ∩ truth
  std::size_t missed = 0;          //!< truth − found
  std::size_t falsePositives = 0;  //!< mapped − truth
  double recall = 0;               //!< found / trueCells (0 when no true cell)
  double precision = 0;            //!< found / mappedCells (0 when nothing mapped)
  double timeOnTargetShare = 0;    //!< share of truePath samples in a true cell (0 when no sample)
  double foundPerHour = 0;         //!< found / (durationS / 3600) (0 when durationS ≤ 0)
  double foundPerKm = 0;           //!< found / (pathLengthM / 1000) (0 when pathLengthM ≤ 0)
  //! The discovery curve: (t, true cells found so far), one point per found cell in order of
  //! its first feature time (firstFeatureTimes(); ties in row-major order), counts 1, 2, …
  std::vector<std::array<double, 2>> hits;
};

//! Computes the metrics. Throws afm::Error (internal: a caller bug) when maps is null or
//! truth does not have one flag per cell of the maps' grid.
RunMetrics computeMetrics(const MetricsInput& input);

//! The discovery curve as CSV: "t,true_cells_found\n" then one "t,count\n" line per hit
//! (shortest round-trip numbers).
std::string hitsCsv(const RunMetrics& metrics);

//! Every field of `metrics` as a JSON object with the same snake_case names (true_cells,
//! mapped_cells, found, missed, false_positives, recall, precision, time_on_target_share,
//! found_per_hour, found_per_km, hits as [[t, count], …]).
nlohmann::json toJson(const RunMetrics& metrics);

}  // namespace afm::analysis
