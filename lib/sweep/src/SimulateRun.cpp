#include "afm/sweep/SimulateRun.hpp"

#include <cmath>

#include "afm/core/Hash.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/io/RunWriter.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::sweep {

nlohmann::json simulateToDirectory(const std::filesystem::path& dir, const mission::Mission& mission,
                                   const terrain::TinTerrain& terrain, const RunInputs& inputs,
                                   const std::function<void(double)>& progress, sim::StepTimings* timings) {
  DirectoryRecorder rec(dir, mission, inputs, terrain);
  sim::simulate(mission, terrain, inputs.seed, rec, progress, timings);
  return rec.summary();
}

nlohmann::json simulateToDirectory(const SimulateOptions& o, const std::function<void(double, double)>& progress) {
  auto mission = mission::loadMission(o.missionPath);
  mission::applyOverrides(mission, o.overrides);
  // Check the output before the (long) run: an existing non-run path is refused up front.
  io::checkRunOutput(o.outputDir);
  const terrain::TinTerrain terrain(terrain::readTin(o.terrainPath));
  if (o.warning) {
    for (const auto& z : sim::missionZoneCoverage(mission, terrain)) {
      if (z.shareOverTerrain >= sim::kZoneMinShareOverTerrain) continue;
      o.warning("the zone of " + z.behavior + " (north " + formatDouble(z.zone.south) + " to " +
                formatDouble(z.zone.north) + " m, east " + formatDouble(z.zone.west) + " to " +
                formatDouble(z.zone.east) + " m) lies " + formatDouble(std::round(100 * (1 - z.shareOverTerrain))) +
                " % off the terrain, so most of its pings will find no bottom; check its north_lim, south_lim, "
                "east_lim and west_lim against the TIN's bounds_local (afm info)");
    }
    for (const auto& w : sim::cellSizeWarnings(mission)) o.warning(w);
  }
  const double duration = mission.behavior("mission_timer")->number("time");
  RunInputs inputs;
  inputs.missionPath = o.missionPath.string();
  inputs.missionHash = hashFile(o.missionPath);
  inputs.terrainPath = o.terrainPath.string();
  inputs.terrainHash = hashFile(o.terrainPath);
  inputs.seed = o.seed;
  inputs.overrides = o.overrides;
  return simulateToDirectory(o.outputDir, mission, terrain, inputs,
                             progress ? [&](double t) { progress(t, duration); } : std::function<void(double)>{});
}

nlohmann::json simulateMetrics(const mission::Mission& mission, const terrain::TinTerrain& terrain, std::uint64_t seed,
                               const std::set<std::string>& keys) {
  MetricsRecorder rec(mission, terrain, keys);
  sim::simulate(mission, terrain, seed, rec);
  return rec.metrics();
}

}  // namespace afm::sweep
