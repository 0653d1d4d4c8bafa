#pragma once
//! `afm simulate`: a mission flown over a terrain, its run directory streamed to disk; and
//! the same flight for its metrics alone, as a sweep runs it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/mission/Mission.hpp"
#include "afm/sim/Simulation.hpp"
#include "afm/sweep/Recorders.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::sweep {

//! What `afm simulate` is asked to do.
struct SimulateOptions {
  std::filesystem::path missionPath;
  std::filesystem::path terrainPath;
  std::filesystem::path outputDir;
  std::uint64_t seed = 1;
  std::vector<std::string> overrides;  //!< "KEY=VALUE", applied together
  //! Called with a one-sentence warning (e.g. a zone mostly off the terrain) before flying.
  std::function<void(const std::string&)> warning;
};

//! Loads the mission and the terrain, applies the overrides, flies the mission and streams
//! the run directory. Returns summary.json. Nothing is written when anything fails.
nlohmann::json simulateToDirectory(const SimulateOptions& options,
                                   const std::function<void(double, double)>& progress = {});

//! Flies `mission` and writes its run directory `dir` (what simulateToDirectory does once the
//! inputs are loaded). Returns summary.json.
nlohmann::json simulateToDirectory(const std::filesystem::path& dir, const mission::Mission& mission,
                                   const terrain::TinTerrain& terrain, const RunInputs& inputs,
                                   const std::function<void(double)>& progress = {},
                                   sim::StepTimings* timings = nullptr);

//! Flies `mission` keeping only its metrics (MetricsRecorder; all of them when `keys` is empty).
nlohmann::json simulateMetrics(const mission::Mission& mission, const terrain::TinTerrain& terrain, std::uint64_t seed,
                               const std::set<std::string>& keys = {});

}  // namespace afm::sweep
