#include "afm/mapping/PingMapper.hpp"

#include <cmath>

namespace afm::mapping {

PingMapper::PingMapper(const Zone& zone, double cellM, const DetectParams& detect, const GridNames& names)
    : zone_(zone),
      out_{GridMaps(GridSpec::forZone(zone.south, zone.north, zone.west, zone.east, cellM, names)), {}},
      detector_(detect) {}

void PingMapper::add(const PingSample& p) {
  GridMaps& maps = out_.maps;
  const auto cell = maps.spec().cellAt(p.north, p.east);
  const bool inside = zone_.contains(p.north, p.east);
  if (cell && inside) maps.visit(*cell, p.t);
  if (!std::isfinite(p.rawDepthM) || !std::isfinite(p.filteredDepthM)) return;
  if (cell) maps.addDepth(*cell, p.filteredDepthM);
  const bool feature = detector_.update(p.north, p.east, p.filteredDepthM);
  if (feature && cell && inside) {
    const bool known = maps.isFeature(*cell);
    maps.addFeature(*cell, p.filteredDepthM, p.t);
    if (!known) out_.hits.push_back({p.t, static_cast<double>(maps.featureCellCount())});
  }
}

PingMap mapPings(const std::vector<PingSample>& pings, const Zone& zone, double cellM, const DetectParams& detect,
                 const GridNames& names) {
  PingMapper mapper(zone, cellM, detect, names);
  for (const PingSample& p : pings) mapper.add(p);
  return mapper.take();
}

}  // namespace afm::mapping
