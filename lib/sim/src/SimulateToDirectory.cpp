#include <cmath>

#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/sim/Simulation.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::sim {

double zoneShareOverTerrain(const behavior::Zone& zone, const terrain::Terrain& terrain) {
  constexpr int kSide = 100;
  terrain::TerrainHint hint;
  int over = 0;
  for (int i = 0; i < kSide; ++i) {
    const double n = zone.south + (zone.north - zone.south) * (i + 0.5) / kSide;
    for (int j = 0; j < kSide; ++j) {
      const double e = zone.west + (zone.east - zone.west) * (j + 0.5) / kSide;
      if (terrain.depthAt(n, e, hint)) ++over;
    }
  }
  return static_cast<double>(over) / (kSide * kSide);
}

std::vector<ZoneCoverage> missionZoneCoverage(const mission::Mission& mission, const terrain::Terrain& terrain) {
  std::vector<ZoneCoverage> out;
  for (const auto& b : mission.behaviors) {
    if (!b.has("north_lim") || !b.has("south_lim") || !b.has("east_lim") || !b.has("west_lim")) continue;
    const behavior::Zone zone{b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim")};
    out.push_back({b.type, zone, zoneShareOverTerrain(zone, terrain)});
  }
  return out;
}

nlohmann::json simulateToDirectory(const SimulateOptions& o, const std::function<void(double, double)>& progress) {
  auto mission = mission::loadMission(o.missionPath);
  mission::applyOverrides(mission, o.overrides);
  // Check the output before the (long) run: an existing non-run path is refused up front.
  std::error_code ec;
  if (std::filesystem::exists(o.outputDir, ec) && !std::filesystem::exists(o.outputDir / "summary.json", ec) &&
      !(std::filesystem::is_directory(o.outputDir, ec) && std::filesystem::is_empty(o.outputDir, ec))) {
    throw UsageError("'" + o.outputDir.string() +
                     "' exists and is not an afm run directory; give a new path, or remove it first");
  }
  const terrain::TinTerrain terrain(terrain::readTin(o.terrainPath));
  if (o.warning) {
    for (const auto& z : missionZoneCoverage(mission, terrain)) {
      if (z.shareOverTerrain >= kZoneMinShareOverTerrain) continue;
      o.warning("the zone of " + z.behavior + " (north " + formatDouble(z.zone.south) + " to " +
                formatDouble(z.zone.north) + " m, east " + formatDouble(z.zone.west) + " to " +
                formatDouble(z.zone.east) + " m) lies " + formatDouble(std::round(100 * (1 - z.shareOverTerrain))) +
                " % off the terrain, so most of its pings will find no bottom; check its north_lim, south_lim, "
                "east_lim and west_lim against the TIN's bounds_local (afm info)");
    }
  }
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
