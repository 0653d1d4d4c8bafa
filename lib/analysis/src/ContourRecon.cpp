#include "afm/analysis/ContourRecon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>

#include "afm/mapping/LevelCrossings.hpp"

namespace afm::analysis {

double polylineLength(const std::vector<Point2>& points) {
  double len = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    len += std::hypot(points[i].north - points[i - 1].north, points[i].east - points[i - 1].east);
  }
  return len;
}

double defaultEdgelLinkM(std::optional<double> cellM) {
  constexpr double kTrackChordM = 40;  // TrenchFinderParams::maxChordM's default (a test checks it)
  return std::max(kTrackChordM, defaultEdgelPairM(cellM));
}

double defaultEdgelPairM(std::optional<double> cellM) {
  return cellM ? 3 * *cellM : 30.0;
}

std::vector<Edgel> findEdgels(const std::vector<PingSample>& pings, double levelM, double maxPairGapM) {
  mapping::CrossingParams params;
  params.levelM = levelM;
  params.maxPairM = maxPairGapM;
  params.maxBridgeM = 2 * maxPairGapM;
  mapping::LevelCrossings finder(params);
  std::vector<Edgel> out;
  for (const auto& p : pings) {
    if (p.afterGap) finder.noReturnAt(p.gapM);
    finder.sample({p.t, p.north, p.east, p.rawDepthM, p.depthM});
    if (const auto& c = finder.crossing()) out.push_back({c->t, c->north, c->east, c->sample, c->toDeep});
  }
  return out;
}

namespace {

//! A uniform bucket grid of edgels with cells of the link distance.
class EdgelIndex {
 public:
  EdgelIndex(const std::vector<Edgel>& edgels, double cellM) : edgels_(edgels), cellM_(cellM) {
    for (std::size_t i = 0; i < edgels.size(); ++i)
      buckets_[key(cellOf(edgels[i].north), cellOf(edgels[i].east))].push_back(i);
  }

  //! The best unused edgel to follow `end` (coming from `prev` when given), or nullopt.
  [[nodiscard]] std::optional<std::size_t> next(std::size_t end, std::optional<std::size_t> prev,
                                                const std::vector<char>& used, double maxGapM) const {
    const auto& e = edgels_[end];
    double dirN = 0, dirE = 0;
    if (prev) {
      dirN = e.north - edgels_[*prev].north;
      dirE = e.east - edgels_[*prev].east;
      const double n = std::hypot(dirN, dirE);
      if (n > 0) {
        dirN /= n;
        dirE /= n;
      } else {
        dirN = dirE = 0;
      }
    }
    const std::int64_t r0 = cellOf(e.north), c0 = cellOf(e.east);
    std::optional<std::size_t> best;
    double bestScore = std::numeric_limits<double>::infinity();
    for (std::int64_t dr = -1; dr <= 1; ++dr) {
      for (std::int64_t dc = -1; dc <= 1; ++dc) {
        const auto it = buckets_.find(key(r0 + dr, c0 + dc));
        if (it == buckets_.end()) continue;
        for (std::size_t j : it->second) {
          if (used[j] != 0) continue;
          const double vn = edgels_[j].north - e.north, ve = edgels_[j].east - e.east;
          const double d = std::hypot(vn, ve);
          if (d > maxGapM) continue;
          double factor = 1;
          if (d > 0 && (dirN != 0 || dirE != 0)) factor = 2 - (vn * dirN + ve * dirE) / d;
          const double score = d * factor;
          if (score < bestScore || (score == bestScore && best && j < *best)) {
            bestScore = score;
            best = j;
          }
        }
      }
    }
    return best;
  }

 private:
  [[nodiscard]] std::int64_t cellOf(double v) const { return static_cast<std::int64_t>(std::floor(v / cellM_)); }
  static std::pair<std::int64_t, std::int64_t> key(std::int64_t r, std::int64_t c) { return {r, c}; }

  const std::vector<Edgel>& edgels_;
  double cellM_;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>> buckets_;
};

}  // namespace

std::vector<ReconLine> chainEdgels(const std::vector<Edgel>& edgels, double maxGapM, std::size_t* isolated) {
  std::vector<ReconLine> lines;
  std::size_t single = 0;
  if (maxGapM <= 0 || edgels.empty()) {
    if (isolated != nullptr) *isolated = edgels.size();
    return lines;
  }
  std::vector<std::size_t> order(edgels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return edgels[a].t < edgels[b].t; });
  const EdgelIndex index(edgels, maxGapM);
  std::vector<char> used(edgels.size(), 0);
  for (std::size_t seed : order) {
    if (used[seed] != 0) continue;
    used[seed] = 1;
    std::deque<std::size_t> chain{seed};
    while (true) {
      std::optional<std::size_t> prev;
      if (chain.size() >= 2) prev = chain[chain.size() - 2];
      const auto n = index.next(chain.back(), prev, used, maxGapM);
      if (!n) break;
      used[*n] = 1;
      chain.push_back(*n);
    }
    while (true) {
      std::optional<std::size_t> prev;
      if (chain.size() >= 2) prev = chain[1];
      const auto n = index.next(chain.front(), prev, used, maxGapM);
      if (!n) break;
      used[*n] = 1;
      chain.push_front(*n);
    }
    if (chain.size() < 2) {
      ++single;
      continue;
    }
    ReconLine line;
    line.edgels = chain.size();
    for (std::size_t i : chain) line.points.push_back({edgels[i].north, edgels[i].east});
    const double length = polylineLength(line.points);
    const auto& a = line.points.front();
    const auto& b = line.points.back();
    if (chain.size() >= 3 && std::hypot(a.north - b.north, a.east - b.east) <= maxGapM && length > 3 * maxGapM) {
      line.closed = true;
      line.points.push_back(a);
    }
    line.lengthM = polylineLength(line.points);
    lines.push_back(std::move(line));
  }
  if (isolated != nullptr) *isolated = single;
  return lines;
}

namespace {

struct Segment {
  std::int64_t from = 0;  // edge ids
  std::int64_t to = 0;
  Point2 p, q;
};

}  // namespace

std::vector<ReconLine> gridIsolines(const mapping::GridSpec& grid, const std::vector<double>& meanDepths,
                                    double levelM) {
  std::vector<ReconLine> lines;
  if (grid.rows < 2 || grid.cols < 2 || meanDepths.size() != grid.cellCount()) return lines;
  const std::int64_t cols = grid.cols;
  auto value = [&](int r, int c) { return meanDepths[static_cast<std::size_t>(r) * grid.cols + c]; };
  auto hEdge = [&](int r, int c) { return 2 * (r * cols + c); };
  auto vEdge = [&](int r, int c) { return 2 * (r * cols + c) + 1; };
  // The crossing on the edge between nodes a and b, always interpolated from a's side so that
  // both squares sharing the edge get the very same point.
  auto crossing = [&](int ra, int ca, int rb, int cb) {
    const double da = value(ra, ca), db = value(rb, cb);
    const double f = (levelM - da) / (db - da);
    const auto pa = grid.centre({ra, ca});
    const auto pb = grid.centre({rb, cb});
    return Point2{pa.north + f * (pb.north - pa.north), pa.east + f * (pb.east - pa.east)};
  };

  std::vector<Segment> segs;
  for (int r = 0; r + 1 < grid.rows; ++r) {
    for (int c = 0; c + 1 < grid.cols; ++c) {
      const int cr[4] = {r, r, r + 1, r + 1};
      const int cc[4] = {c, c + 1, c + 1, c};
      double d[4];
      bool deep[4];
      bool nodata = false;
      for (int k = 0; k < 4; ++k) {
        d[k] = value(cr[k], cc[k]);
        if (!std::isfinite(d[k])) nodata = true;
        deep[k] = d[k] >= levelM;
      }
      if (nodata) continue;
      // Edge k joins corner k and corner k+1: bottom, right, top, left.
      const std::int64_t edgeId[4] = {hEdge(r, c), vEdge(r, c + 1), hEdge(r + 1, c), vEdge(r, c)};
      auto edgePoint = [&](int k) {
        switch (k) {
          case 0:
            return crossing(r, c, r, c + 1);
          case 1:
            return crossing(r, c + 1, r + 1, c + 1);
          case 2:
            return crossing(r + 1, c, r + 1, c + 1);
          default:
            return crossing(r, c, r + 1, c);
        }
      };
      std::vector<int> crossed;
      for (int k = 0; k < 4; ++k) {
        if (deep[k] != deep[(k + 1) % 4]) crossed.push_back(k);
      }
      if (crossed.empty()) continue;
      // Pairs of crossed edges, each with a reference corner on one side of the segment.
      std::vector<std::array<int, 3>> pairs;  // edge a, edge b, reference corner
      if (crossed.size() == 2) {
        int ref = 0;
        for (int k = 1; k < 4; ++k) {
          if (std::abs(d[k] - levelM) > std::abs(d[ref] - levelM)) ref = k;
        }
        pairs.push_back({crossed[0], crossed[1], ref});
      } else {
        const bool centreDeep = (d[0] + d[1] + d[2] + d[3]) / 4 >= levelM;
        for (int k = 0; k < 4; ++k) {
          if (deep[k] != centreDeep) pairs.push_back({(k + 3) % 4, k, k});
        }
      }
      for (const auto& [ea, eb, ref] : pairs) {
        Segment s{edgeId[ea], edgeId[eb], edgePoint(ea), edgePoint(eb)};
        const auto rc = grid.centre({cr[ref], cc[ref]});
        // x = east, y = north: a positive cross product puts the reference on the left.
        const double cross =
            (s.q.east - s.p.east) * (rc.north - s.p.north) - (s.q.north - s.p.north) * (rc.east - s.p.east);
        const bool refLeft = cross > 0;
        if (refLeft == deep[ref]) {
          std::swap(s.from, s.to);
          std::swap(s.p, s.q);
        }
        segs.push_back(s);
      }
    }
  }

  std::unordered_map<std::int64_t, std::size_t> startAt;
  std::unordered_map<std::int64_t, std::size_t> endAt;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    startAt.emplace(segs[i].from, i);
    endAt.emplace(segs[i].to, i);
  }
  std::vector<char> used(segs.size(), 0);
  auto walk = [&](std::size_t first) {
    ReconLine line;
    line.points.push_back(segs[first].p);
    std::size_t cur = first;
    while (true) {
      used[cur] = 1;
      const auto& q = segs[cur].q;
      const auto& last = line.points.back();
      if (q.north != last.north || q.east != last.east) line.points.push_back(q);
      const auto it = startAt.find(segs[cur].to);
      if (it == startAt.end()) break;
      if (it->second == first) {
        line.closed = true;
        break;
      }
      if (used[it->second] != 0) break;
      cur = it->second;
    }
    if (line.closed) {
      const auto& a = line.points.front();
      const auto& b = line.points.back();
      if (a.north != b.north || a.east != b.east) line.points.push_back(a);
    }
    line.edgels = line.points.size() - (line.closed ? 1 : 0);
    line.lengthM = polylineLength(line.points);
    if (line.points.size() >= 2) lines.push_back(std::move(line));
  };
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (used[i] == 0 && endAt.find(segs[i].from) == endAt.end()) walk(i);
  }
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (used[i] == 0) walk(i);
  }
  return lines;
}

}  // namespace afm::analysis
