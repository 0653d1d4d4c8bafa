#include "afm/terrain/Terrain.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "afm/core/Error.hpp"

namespace afm::terrain {
namespace {

//! Twice the signed area of (a, b, p) in the east-north plane: > 0 when p is left of a→b.
inline double orient(const Vertex& a, const Vertex& b, double north, double east) {
  return (b.east - a.east) * (north - a.north) - (b.north - a.north) * (east - a.east);
}

}  // namespace

TinTerrain::TinTerrain(Tin tin) : tin_(std::move(tin)) {
  if (tin_.triangles.empty()) throw GeometryError("the TIN has no triangles");
  const TinBounds extent = tin_.bounds();
  minNorth_ = extent.minNorth;
  minEast_ = extent.minEast;
  const double maxNorth = extent.maxNorth, maxEast = extent.maxEast;
  // About one bucket per 16 triangles keeps walks from a bucket short.
  const double area = std::max((maxNorth - minNorth_) * (maxEast - minEast_), 1e-6);
  bucketM_ = std::max(std::sqrt(area * 16.0 / static_cast<double>(tin_.triangles.size())), 1e-3);
  rows_ = std::clamp(static_cast<int>((maxNorth - minNorth_) / bucketM_) + 1, 1, 4096);
  cols_ = std::clamp(static_cast<int>((maxEast - minEast_) / bucketM_) + 1, 1, 4096);
  bucketM_ = std::max((maxNorth - minNorth_) / rows_, (maxEast - minEast_) / cols_) * (1.0 + 1e-9) + 1e-9;
  buckets_.assign(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_), -1);
  for (std::size_t t = 0; t < tin_.triangles.size(); ++t) {
    const auto& tri = tin_.triangles[t];
    const double n = (tin_.vertices[tri[0]].north + tin_.vertices[tri[1]].north + tin_.vertices[tri[2]].north) / 3.0;
    const double e = (tin_.vertices[tri[0]].east + tin_.vertices[tri[1]].east + tin_.vertices[tri[2]].east) / 3.0;
    const int r = std::clamp(static_cast<int>((n - minNorth_) / bucketM_), 0, rows_ - 1);
    const int c = std::clamp(static_cast<int>((e - minEast_) / bucketM_), 0, cols_ - 1);
    auto& b = buckets_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)];
    if (b < 0) b = static_cast<std::int32_t>(t);
  }
  // Empty buckets borrow a neighbour's triangle (breadth-first), so every bucket has a start.
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < buckets_.size(); ++i) {
    if (buckets_[i] >= 0) queue.push_back(i);
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int r = static_cast<int>(i / static_cast<std::size_t>(cols_));
    const int c = static_cast<int>(i % static_cast<std::size_t>(cols_));
    const int dr[4] = {-1, 1, 0, 0};
    const int dc[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
      const int rr = r + dr[k];
      const int cc = c + dc[k];
      if (rr < 0 || cc < 0 || rr >= rows_ || cc >= cols_) continue;
      const std::size_t j =
          static_cast<std::size_t>(rr) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(cc);
      if (buckets_[j] < 0) {
        buckets_[j] = buckets_[i];
        queue.push_back(j);
      }
    }
  }
}

TinTerrain::~TinTerrain() = default;

std::int32_t TinTerrain::startTriangle(double north, double east) const {
  const int r = std::clamp(static_cast<int>((north - minNorth_) / bucketM_), 0, rows_ - 1);
  const int c = std::clamp(static_cast<int>((east - minEast_) / bucketM_), 0, cols_ - 1);
  return buckets_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)];
}

std::int32_t TinTerrain::locate(double north, double east, TerrainHint& hint) const {
  if (!std::isfinite(north) || !std::isfinite(east)) return -1;
  std::int32_t t = hint.triangle;
  if (t < 0 || static_cast<std::size_t>(t) >= tin_.triangles.size()) t = startTriangle(north, east);
  // Visibility walk: cross any edge that has the point on its outer side. It terminates on a
  // Delaunay triangulation; the step limit only guards against a corrupt file.
  const std::size_t limit = tin_.triangles.size() + 8;
  std::int32_t previous = -1;
  for (std::size_t step = 0; step < limit; ++step) {
    const auto& tri = tin_.triangles[static_cast<std::size_t>(t)];
    const auto& nb = tin_.neighbors[static_cast<std::size_t>(t)];
    int exitEdge = -1;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t i = (k + step) % 3;              // rotate the first edge tried, so no cycle can persist
      if (previous >= 0 && nb[i] == previous) continue;  // the point is inside the edge we came through
      const Vertex& a = tin_.vertices[static_cast<std::size_t>(tri[(i + 1) % 3])];
      const Vertex& b = tin_.vertices[static_cast<std::size_t>(tri[(i + 2) % 3])];
      if (orient(a, b, north, east) < 0) {
        exitEdge = static_cast<int>(i);
        break;
      }
    }
    if (exitEdge < 0) {
      hint.triangle = t;
      return t;
    }
    const std::int32_t n = tin_.neighbors[static_cast<std::size_t>(t)][static_cast<std::size_t>(exitEdge)];
    if (n == kNoNeighbor) {
      hint.triangle = t;
      return -1;
    }
    previous = t;
    t = n;
  }
  return -1;
}

double TinTerrain::interpolate(std::int32_t t, double north, double east) const {
  const auto& tri = tin_.triangles[static_cast<std::size_t>(t)];
  const Vertex& a = tin_.vertices[static_cast<std::size_t>(tri[0])];
  const Vertex& b = tin_.vertices[static_cast<std::size_t>(tri[1])];
  const Vertex& c = tin_.vertices[static_cast<std::size_t>(tri[2])];
  // Barycentric weights from the three sub-triangles, normalised by their sum, and the depth
  // as the nearest vertex's plus the weighted differences: at a vertex the other two weights
  // vanish exactly, so its own depth comes back unchanged, and a flat triangle gives its depth.
  const double oa = orient(b, c, north, east);
  const double ob = orient(c, a, north, east);
  const double oc = orient(a, b, north, east);
  const double area = oa + ob + oc;
  const double wa = oa / area, wb = ob / area, wc = oc / area;
  if (wa >= wb && wa >= wc) return a.depth + wb * (b.depth - a.depth) + wc * (c.depth - a.depth);
  if (wb >= wc) return b.depth + wa * (a.depth - b.depth) + wc * (c.depth - b.depth);
  return c.depth + wa * (a.depth - c.depth) + wb * (b.depth - c.depth);
}

Ned TinTerrain::normalOf(std::int32_t t) const {
  const auto& tri = tin_.triangles[static_cast<std::size_t>(t)];
  const Vertex& a = tin_.vertices[static_cast<std::size_t>(tri[0])];
  const Vertex& b = tin_.vertices[static_cast<std::size_t>(tri[1])];
  const Vertex& c = tin_.vertices[static_cast<std::size_t>(tri[2])];
  const double u[3] = {b.north - a.north, b.east - a.east, b.depth - a.depth};
  const double v[3] = {c.north - a.north, c.east - a.east, c.depth - a.depth};
  Ned n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n.north * n.north + n.east * n.east + n.down * n.down);
  const double s = (n.down > 0 ? -1.0 : 1.0) / len;
  return {n.north * s, n.east * s, n.down * s};
}

std::optional<double> TinTerrain::depthAt(double north, double east, TerrainHint& hint) const {
  const std::int32_t t = locate(north, east, hint);
  if (t < 0 || tin_.mask[static_cast<std::size_t>(t)] != 0) return std::nullopt;
  return interpolate(t, north, east);
}

std::optional<BottomSample> TinTerrain::sampleAt(double north, double east, TerrainHint& hint) const {
  const std::int32_t t = locate(north, east, hint);
  if (t < 0 || tin_.mask[static_cast<std::size_t>(t)] != 0) return std::nullopt;
  BottomSample s;
  s.depth = interpolate(t, north, east);
  s.normal = normalOf(t);
  s.slopeRad = std::acos(std::clamp(-s.normal.down, -1.0, 1.0));
  s.triangle = t;
  return s;
}

std::optional<RayHit> TinTerrain::intersectRay(const Ned& origin, const Ned& direction, double maxRangeM,
                                               TerrainHint& hint) const {
  const double len =
      std::sqrt(direction.north * direction.north + direction.east * direction.east + direction.down * direction.down);
  if (!(len > 0) || !(maxRangeM > 0)) return std::nullopt;
  const Ned d{direction.north / len, direction.east / len, direction.down / len};
  std::int32_t t = locate(origin.north, origin.east, hint);
  if (t < 0) return std::nullopt;
  // Walk the horizontal projection of the segment through the triangles it crosses. In each
  // triangle the height of the ray above the bottom is linear in the range, so a sign change
  // between where the segment enters and leaves the triangle is the hit.
  const double endNorth = origin.north + d.north * maxRangeM;
  const double endEast = origin.east + d.east * maxRangeM;
  double tIn = 0.0;
  std::int32_t previous = -1;
  const std::size_t limit = tin_.triangles.size() + 8;
  for (std::size_t step = 0; step < limit; ++step) {
    if (tin_.mask[static_cast<std::size_t>(t)] != 0) return std::nullopt;
    const auto& tri = tin_.triangles[static_cast<std::size_t>(t)];
    double tOut = maxRangeM;
    int exitEdge = -1;
    for (int i = 0; i < 3; ++i) {
      const std::int32_t n = tin_.neighbors[static_cast<std::size_t>(t)][static_cast<std::size_t>(i)];
      if (n == previous && previous >= 0) continue;
      const Vertex& a = tin_.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>((i + 1) % 3)])];
      const Vertex& b = tin_.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>((i + 2) % 3)])];
      const double s0 = orient(a, b, origin.north, origin.east);
      const double s1 = orient(a, b, endNorth, endEast);
      if (s1 >= 0 || s1 >= s0) continue;  // the segment does not leave through this edge
      const double tc = s0 / (s0 - s1) * maxRangeM;
      if (tc < tOut) {
        tOut = std::max(tc, tIn);
        exitEdge = i;
      }
    }
    // Height of the bottom below the ray at the entry and exit ranges.
    auto gap = [&](double r) {
      const double n = origin.north + d.north * r;
      const double e = origin.east + d.east * r;
      return interpolate(t, n, e) - (origin.down + d.down * r);
    };
    const double g0 = gap(tIn);
    const double g1 = gap(tOut);
    if (g0 <= 0 || g1 <= 0) {
      double r = tIn;
      if (g0 > 0) r = tIn + (tOut - tIn) * g0 / (g0 - g1);
      RayHit hit;
      hit.range = r;
      hit.point = {origin.north + d.north * r, origin.east + d.east * r, origin.down + d.down * r};
      hit.normal = normalOf(t);
      hit.triangle = t;
      hint.triangle = t;
      return hit;
    }
    if (exitEdge < 0) return std::nullopt;  // the segment ends above the bottom
    const std::int32_t n = tin_.neighbors[static_cast<std::size_t>(t)][static_cast<std::size_t>(exitEdge)];
    if (n == kNoNeighbor) return std::nullopt;
    previous = t;
    t = n;
    tIn = tOut;
  }
  return std::nullopt;
}

}  // namespace afm::terrain
