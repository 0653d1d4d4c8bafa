#include "PolygonMask.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace afm::terrain {

PolygonMask::PolygonMask(const std::vector<geo::Polygon>& polygons) {
  double minY = std::numeric_limits<double>::infinity();
  double maxY = -minY;
  std::size_t edges = 0;
  for (const auto& poly : polygons) {
    for (const auto& ring : poly) {
      for (const auto& p : ring) {
        minY = std::min(minY, p.y);
        maxY = std::max(maxY, p.y);
      }
      edges += ring.size();
    }
  }
  if (!std::isfinite(minY)) return;
  strips_ = static_cast<int>(std::clamp<std::size_t>(edges / 8 + 1, 1, 65536));
  minY_ = minY;
  stripM_ = std::max((maxY - minY) / strips_, 1e-9);
  buckets_.resize(static_cast<std::size_t>(strips_));
  for (std::size_t pi = 0; pi < polygons.size(); ++pi) {
    for (const auto& ring : polygons[pi]) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const geo::XY& a = ring[i];
        const geo::XY& b = ring[(i + 1) % ring.size()];
        if (a.y == b.y) continue;  // horizontal edges never cross a horizontal ray
        const int s0 = std::clamp(static_cast<int>((std::min(a.y, b.y) - minY_) / stripM_), 0, strips_ - 1);
        const int s1 = std::clamp(static_cast<int>((std::max(a.y, b.y) - minY_) / stripM_), 0, strips_ - 1);
        for (int s = s0; s <= s1; ++s)
          buckets_[static_cast<std::size_t>(s)].push_back({a.x, a.y, b.x, b.y, static_cast<int>(pi)});
      }
    }
  }
}

bool PolygonMask::contains(double east, double north) const {
  if (buckets_.empty()) return false;
  const double s = (north - minY_) / stripM_;
  if (s < 0 || s > strips_) return false;
  const auto& bucket = buckets_[static_cast<std::size_t>(std::clamp(static_cast<int>(s), 0, strips_ - 1))];
  // Edges are grouped by polygon, so the parity of each polygon is complete when its group ends.
  int current = -1;
  bool inside = false;
  for (const Edge& e : bucket) {
    if (e.polygon != current) {
      if (inside) return true;
      current = e.polygon;
      inside = false;
    }
    if ((e.y0 > north) != (e.y1 > north)) {
      const double x = e.x0 + (north - e.y0) * (e.x1 - e.x0) / (e.y1 - e.y0);
      if (x > east) inside = !inside;
    }
  }
  return inside;
}

}  // namespace afm::terrain
