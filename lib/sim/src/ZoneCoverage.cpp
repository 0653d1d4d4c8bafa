// How much of a mission's zones lies over the terrain: `afm simulate` warns before flying a
// zone that is mostly off the TIN, where most pings would find no bottom.
#include "afm/sim/Simulation.hpp"

namespace afm::sim {

double zoneShareOverTerrain(const Zone& zone, const terrain::Terrain& terrain) {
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
    const Zone zone{b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim")};
    out.push_back({b.type, zone, zoneShareOverTerrain(zone, terrain)});
  }
  return out;
}

}  // namespace afm::sim
