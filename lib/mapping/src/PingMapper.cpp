#include "afm/mapping/PingMapper.hpp"

#include <cmath>

namespace afm::mapping {

PingMap mapPings(const std::vector<PingSample>& pings, const MapZone& zone, double cellM, const DetectParams& detect) {
  PingMap out{GridMaps(GridSpec::forZone(zone.south, zone.north, zone.west, zone.east, cellM)), {}};
  FeatureDetector detector(detect);
  GridMaps& maps = out.maps;
  for (const PingSample& p : pings) {
    const auto cell = maps.spec().cellAt(p.north, p.east);
    const bool inside = zone.contains(p.north, p.east);
    if (cell && inside) maps.visit(*cell, p.t);
    if (!std::isfinite(p.rawDepthM) || !std::isfinite(p.filteredDepthM)) continue;
    if (cell) maps.addDepth(*cell, p.filteredDepthM);
    const bool feature = detector.update(p.north, p.east, p.filteredDepthM);
    if (feature && cell && inside) {
      const bool known = maps.isFeature(*cell);
      maps.addFeature(*cell, p.filteredDepthM, p.t);
      if (!known) out.hits.push_back({p.t, static_cast<double>(maps.featureCellCount())});
    }
  }
  return out;
}

}  // namespace afm::mapping
