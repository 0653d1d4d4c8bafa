#include "afm/analysis/Metrics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::analysis {

RunMetrics computeMetrics(const MetricsInput& input) {
  if (input.maps == nullptr) throw Error("computeMetrics: no grid maps given");
  const mapping::GridMaps& maps = *input.maps;
  const mapping::GridSpec& grid = maps.spec();
  const std::size_t n = grid.cellCount();
  if (input.truth.size() != n) {
    throw Error("computeMetrics: " + std::to_string(input.truth.size()) + " truth flags for a grid of " +
                std::to_string(n) + " cells");
  }
  const std::vector<int>& counts = maps.featureCounts();
  const std::vector<double>& firstTimes = maps.firstFeatureTimes();

  RunMetrics m;
  std::vector<std::pair<double, std::size_t>> foundTimes;  // (first feature time, index)
  for (std::size_t i = 0; i < n; ++i) {
    const bool isTrue = input.truth[i] != 0;
    const bool mapped = counts[i] > 0;
    if (isTrue) ++m.trueCells;
    if (mapped) ++m.mappedCells;
    if (isTrue && mapped) {
      ++m.found;
      if (!std::isnan(firstTimes[i])) foundTimes.emplace_back(firstTimes[i], i);
    }
    if (mapped && !isTrue) ++m.falsePositives;
  }
  m.missed = m.trueCells - m.found;
  m.recall = m.trueCells > 0 ? static_cast<double>(m.found) / static_cast<double>(m.trueCells) : 0.0;
  m.precision = m.mappedCells > 0 ? static_cast<double>(m.found) / static_cast<double>(m.mappedCells) : 0.0;

  std::size_t onTarget = 0;
  for (const TrackSample& s : input.truePath) {
    const auto cell = grid.cellAt(s.north, s.east);
    if (cell && input.truth[static_cast<std::size_t>(grid.index(*cell))] != 0) ++onTarget;
  }
  m.timeOnTargetShare =
      input.truePath.empty() ? 0.0 : static_cast<double>(onTarget) / static_cast<double>(input.truePath.size());
  const auto found = static_cast<double>(m.found);
  m.foundPerHour = input.durationS > 0 ? found / (input.durationS / 3600.0) : 0.0;
  m.foundPerKm = input.pathLengthM > 0 ? found / (input.pathLengthM / 1000.0) : 0.0;

  std::sort(foundTimes.begin(), foundTimes.end());
  m.hits.reserve(foundTimes.size());
  for (std::size_t k = 0; k < foundTimes.size(); ++k) {
    m.hits.push_back({foundTimes[k].first, static_cast<double>(k + 1)});
  }
  return m;
}

std::string hitsCsv(const RunMetrics& metrics) {
  std::string out = "t,true_cells_found\n";
  for (const auto& h : metrics.hits) {
    out += formatDouble(h[0]);
    out += ',';
    out += formatDouble(h[1]);
    out += '\n';
  }
  return out;
}

nlohmann::json toJson(const RunMetrics& metrics) {
  nlohmann::json hits = nlohmann::json::array();
  for (const auto& h : metrics.hits) hits.push_back({h[0], static_cast<std::size_t>(h[1])});
  return nlohmann::json{{"true_cells", metrics.trueCells},
                        {"mapped_cells", metrics.mappedCells},
                        {"found", metrics.found},
                        {"missed", metrics.missed},
                        {"false_positives", metrics.falsePositives},
                        {"recall", metrics.recall},
                        {"precision", metrics.precision},
                        {"time_on_target_share", metrics.timeOnTargetShare},
                        {"found_per_hour", metrics.foundPerHour},
                        {"found_per_km", metrics.foundPerKm},
                        {"hits", std::move(hits)}};
}

}  // namespace afm::analysis
