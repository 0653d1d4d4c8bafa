#include "afm/mapping/Ranking.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/core/Units.hpp"

namespace afm::mapping {

RankMethod parseRankMethod(std::string_view name) {
  if (name == "lookup") return RankMethod::Lookup;
  if (name == "directional") return RankMethod::Directional;
  if (name == "cost") return RankMethod::Cost;
  throw UsageError("unknown waypoint method '" + std::string(name) + "' (expected lookup, directional or cost)");
}

const char* rankMethodName(RankMethod m) {
  switch (m) {
    case RankMethod::Lookup:
      return "lookup";
    case RankMethod::Directional:
      return "directional";
    case RankMethod::Cost:
      return "cost";
  }
  return "?";
}

int headingOctant(double headingRad) {
  if (!std::isfinite(headingRad)) return 0;
  const double k = std::floor(wrapTwoPi(headingRad) / (kPi / 4) + 0.5);
  return static_cast<int>(k) % 8;
}

namespace {

// Position of an offset along its Chebyshev ring of radius r (8r cells), clockwise from
// straight north (r, 0).
int ringPosition(CellOffset o, int r) {
  const int dr = o.dRow, dc = o.dCol;
  if (dr == r && dc >= 0) return dc;      // top edge, east half: 0..r
  if (dc == r) return r + (r - dr);       // east edge: r..3r
  if (dr == -r) return 3 * r + (r - dc);  // bottom edge: 3r..5r
  if (dc == -r) return 5 * r + (dr + r);  // west edge: 5r..7r
  return 7 * r + (dc + r);                // top edge, west half: 7r..8r−1
}

CellOffset ringOffset(int pos, int r) {
  pos %= 8 * r;
  if (pos <= r) return {r, pos};
  if (pos <= 3 * r) return {r - (pos - r), r};
  if (pos <= 5 * r) return {-r, r - (pos - 3 * r)};
  if (pos <= 7 * r) return {(pos - 5 * r) - r, -r};
  return {r, (pos - 7 * r) - r};
}

}  // namespace

CellOffset rotateOffset(CellOffset o, int octant) {
  const int r = std::max(std::abs(o.dRow), std::abs(o.dCol));
  if (r == 0) return o;
  const int k = ((octant % 8) + 8) % 8;
  return ringOffset(ringPosition(o, r) + k * r, r);
}

std::array<CellOffset, 24> directionalTable(double headingRad) {
  const int k = headingOctant(headingRad);
  std::array<CellOffset, 24> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = rotateOffset(kDirectionalNorthTable[i], k);
  return t;
}

std::optional<Cell> nearestCandidate(const CandidateSet& candidates, const GridMaps& /*maps*/, Cell from) {
  std::optional<Cell> best;
  long long bestD2 = std::numeric_limits<long long>::max();
  for (const Cell& c : candidates.cellSet()) {  // row-major order: strict < keeps the first
    const long long dr = c.row - from.row, dc = c.col - from.col;
    const long long d2 = dr * dr + dc * dc;
    if (d2 < bestD2) {
      bestD2 = d2;
      best = c;
    }
  }
  return best;
}

std::optional<Cell> chooseCandidate(const CandidateSet& candidates, const GridMaps& maps, RankMethod method,
                                    double north, double east, double headingRad, double costAlpha, double costBeta) {
  if (candidates.empty()) return std::nullopt;
  const GridSpec& spec = maps.spec();
  if (method == RankMethod::Cost) {
    std::optional<Cell> best;
    double bestW = std::numeric_limits<double>::infinity();
    for (const Cell& c : candidates.cellSet()) {
      const Point2 p = spec.centre(c);
      const double dn = p.north - north, de = p.east - east;
      const double d2 = dn * dn + de * de;
      const double turn = d2 > 0 ? std::abs(wrapPi(std::atan2(de, dn) - headingRad)) : 0.0;
      const double w = costAlpha * d2 + costBeta * turn;
      if (!best || w < bestW) {
        bestW = w;
        best = c;
      }
    }
    return best;
  }
  const Cell here = spec.cellAtUnbounded(north, east);
  const auto tryTable = [&](const std::array<CellOffset, 24>& table) -> std::optional<Cell> {
    for (const CellOffset& o : table) {
      const Cell c{here.row + o.dRow, here.col + o.dCol};
      if (candidates.contains(c)) return c;
    }
    return std::nullopt;
  };
  const auto hit = method == RankMethod::Lookup ? tryTable(kLookupTable) : tryTable(directionalTable(headingRad));
  if (hit) return hit;
  return nearestCandidate(candidates, maps, here);
}

}  // namespace afm::mapping
