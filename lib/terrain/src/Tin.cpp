#include "afm/terrain/Tin.hpp"

#include <algorithm>

#include "afm/core/Error.hpp"

namespace afm::terrain {

std::size_t Tin::maskedCount() const {
  return static_cast<std::size_t>(std::count_if(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; }));
}

TinBounds Tin::bounds() const {
  TinBounds b;
  for (const auto& v : vertices) {
    b.minNorth = std::min(b.minNorth, v.north);
    b.maxNorth = std::max(b.maxNorth, v.north);
    b.minEast = std::min(b.minEast, v.east);
    b.maxEast = std::max(b.maxEast, v.east);
    b.minDepth = std::min(b.minDepth, v.depth);
    b.maxDepth = std::max(b.maxDepth, v.depth);
  }
  return b;
}

void Tin::validate(const std::string& what) const {
  const auto nv = static_cast<std::int64_t>(vertices.size());
  const auto nt = static_cast<std::int64_t>(triangles.size());
  if (neighbors.size() != triangles.size() || mask.size() != triangles.size()) {
    throw GeometryError(what + " is inconsistent: triangle, neighbour and mask counts differ");
  }
  for (std::int64_t t = 0; t < nt; ++t) {
    const auto& tri = triangles[static_cast<std::size_t>(t)];
    const auto& nb = neighbors[static_cast<std::size_t>(t)];
    for (int i = 0; i < 3; ++i) {
      if (tri[i] < 0 || tri[i] >= nv) {
        throw GeometryError(what + " is corrupt: triangle " + std::to_string(t) + " names vertex " +
                            std::to_string(tri[i]) + " of " + std::to_string(nv));
      }
      const std::int32_t n = nb[i];
      if (n == kNoNeighbor) continue;
      if (n < 0 || n >= nt) {
        throw GeometryError(what + " is corrupt: triangle " + std::to_string(t) + " names neighbour " +
                            std::to_string(n) + " of " + std::to_string(nt));
      }
      const auto& back = neighbors[static_cast<std::size_t>(n)];
      if (back[0] != t && back[1] != t && back[2] != t) {
        throw GeometryError(what + " is corrupt: triangles " + std::to_string(t) + " and " + std::to_string(n) +
                            " disagree about their adjacency");
      }
    }
  }
}

}  // namespace afm::terrain
