#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/sim/Simulation.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::sim {

nlohmann::json simulateToDirectory(const SimulateOptions& o, const std::function<void(double, double)>& progress) {
  auto mission = mission::loadMission(o.missionPath);
  for (const auto& s : o.overrides) mission::applyOverride(mission, s);
  // Check the output before the (long) run: an existing non-run path is refused up front.
  std::error_code ec;
  if (std::filesystem::exists(o.outputDir, ec) && !std::filesystem::exists(o.outputDir / "summary.json", ec) &&
      !(std::filesystem::is_directory(o.outputDir, ec) && std::filesystem::is_empty(o.outputDir, ec))) {
    throw UsageError("'" + o.outputDir.string() +
                     "' exists and is not an afm run directory; give a new path, or remove it first");
  }
  const terrain::TinTerrain terrain(terrain::readTin(o.terrainPath));
  const double duration = mission.behavior("mission_timer")->number("time");
  RunResult run = simulate(mission, terrain, o.seed,
                           progress ? [&](double t) { progress(t, duration); } : std::function<void(double)>{});
  RunInputs inputs;
  inputs.missionPath = o.missionPath.string();
  inputs.missionHash = hashFile(o.missionPath);
  inputs.terrainPath = o.terrainPath.string();
  inputs.terrainHash = hashFile(o.terrainPath);
  inputs.seed = o.seed;
  inputs.overrides = o.overrides;
  return writeRunDirectory(o.outputDir, mission, run, inputs, terrain);
}

}  // namespace afm::sim
