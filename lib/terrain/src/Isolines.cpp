#include "afm/terrain/Isolines.hpp"

#include "afm/core/Memory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"

namespace afm::terrain {
namespace {

//! The digits after the decimal point of the shortest text of `v` ("0.05" has 2, "1e-07" 7,
//! "2.5e-05" 6), or 99 when it has too many for decimal snapping to mean anything.
int decimalPlaces(double v) {
  const std::string s = formatDouble(v);
  const auto e = s.find_first_of("eE");
  const std::string mantissa = s.substr(0, e);
  const auto dot = mantissa.find('.');
  int places = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  if (e != std::string::npos) places -= std::stoi(s.substr(e + 1));
  return std::clamp(places, 0, 99);
}

struct Tracer {
  const Tin& tin;
  const std::vector<double>& depth;  // the vertices' depths, contiguous (a third of the bytes to fetch)
  std::vector<std::int32_t>& stamp;
  double level;
  std::int32_t levelIndex;

  [[nodiscard]] bool deep(std::int32_t v) const { return depth[static_cast<std::size_t>(v)] >= level; }

  //! The entry and exit edges of a crossing triangle, chosen so the deep side is on the right.
  //! Returns false when the level does not cross the triangle.
  bool edges(std::int32_t t, int& entry, int& exit) const {
    const auto& tri = tin.triangles[static_cast<std::size_t>(t)];
    const int code = (deep(tri[0]) ? 1 : 0) | (deep(tri[1]) ? 2 : 0) | (deep(tri[2]) ? 4 : 0);
    // The vertex that differs from the other two, and whether it is the deep one.
    int k = 0;
    bool isolatedDeep = false;
    switch (code) {
      case 1:
        k = 0;
        isolatedDeep = true;
        break;
      case 2:
        k = 1;
        isolatedDeep = true;
        break;
      case 4:
        k = 2;
        isolatedDeep = true;
        break;
      case 6:
        k = 0;
        break;
      case 5:
        k = 1;
        break;
      case 3:
        k = 2;
        break;
      default:
        return false;
    }
    entry = isolatedDeep ? (k + 1) % 3 : (k + 2) % 3;
    exit = isolatedDeep ? (k + 2) % 3 : (k + 1) % 3;
    return true;
  }

  [[nodiscard]] bool usable(std::int32_t t) const {
    return t != kNoNeighbor && tin.mask[static_cast<std::size_t>(t)] == 0;
  }

  //! The crossing on edge `e` of triangle `t`, computed from the lower vertex index so that
  //! both triangles sharing the edge give bit-identical points.
  [[nodiscard]] Point2 crossing(std::int32_t t, int e) const {
    const auto& tri = tin.triangles[static_cast<std::size_t>(t)];
    std::int32_t a = tri[static_cast<std::size_t>((e + 1) % 3)];
    std::int32_t b = tri[static_cast<std::size_t>((e + 2) % 3)];
    if (a > b) std::swap(a, b);
    const Vertex& va = tin.vertices[static_cast<std::size_t>(a)];
    const Vertex& vb = tin.vertices[static_cast<std::size_t>(b)];
    const double f = (level - va.depth) / (vb.depth - va.depth);
    // A vertex at the level is the crossing itself: va + 1 * (vb - va) may miss vb by a
    // rounding, which would put a second, almost equal point into the line.
    if (f <= 0.0) return {va.north, va.east};
    if (f >= 1.0) return {vb.north, vb.east};
    return {va.north + f * (vb.north - va.north), va.east + f * (vb.east - va.east)};
  }

  static bool same(const Point2& a, const Point2& b) { return a.north == b.north && a.east == b.east; }

  //! Removes the spikes a line makes out along an edge whose two ends lie exactly at the level
  //! and back (A, B, A becomes A): such an edge bounds no deeper water, and the spike would
  //! repeat a point. A ring that is all spike (an isolated edge at the level) becomes empty.
  static void removeSpikes(std::vector<Point2>& pts, bool closed) {
    // Most lines have no spike: check first, so that they are not copied.
    bool any = closed && (pts.size() < 4 || same(pts[pts.size() - 2], pts[1]));
    for (std::size_t i = 1; i < pts.size() && !any; ++i) {
      any = same(pts[i], pts[i - 1]) || (i >= 2 && same(pts[i], pts[i - 2]));
    }
    if (!any) return;
    std::vector<Point2> out;
    out.reserve(pts.size());
    for (const auto& p : pts) {
      if (!out.empty() && same(out.back(), p)) continue;
      if (out.size() >= 2 && same(out[out.size() - 2], p)) {
        out.pop_back();
        continue;
      }
      out.push_back(p);
    }
    if (closed) {
      // The ring out[0], ..., out[m-1] = out[0] may turn back at its first point as well.
      std::size_t b = 0;
      std::size_t e = out.size();  // the ring is out[b .. e-1], with out[e-1] == out[b]
      while (e - b >= 4 && same(out[e - 2], out[b + 1])) {
        ++b;
        --e;
      }
      if (e - b < 4) {
        out.clear();
      } else {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(e), out.end());
        out.erase(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(b));
      }
    }
    pts = std::move(out);
  }

  static void append(std::vector<Point2>& pts, Point2 p) {
    if (pts.empty() || pts.back().north != p.north || pts.back().east != p.east) pts.push_back(p);
  }

  Isoline trace(std::int32_t start) {
    Isoline line;
    line.level = level;
    int entry = 0;
    int exit = 0;
    edges(start, entry, exit);
    const int startEntry = entry;
    append(line.points, crossing(start, entry));
    std::int32_t t = start;
    bool closed = false;
    for (;;) {
      stamp[static_cast<std::size_t>(t)] = levelIndex;
      edges(t, entry, exit);
      append(line.points, crossing(t, exit));
      const std::int32_t n = tin.neighbors[static_cast<std::size_t>(t)][static_cast<std::size_t>(exit)];
      if (n == start) {
        closed = true;
        break;
      }
      if (!usable(n) || stamp[static_cast<std::size_t>(n)] == levelIndex) break;
      t = n;
    }
    if (!closed) {
      // Extend backwards from the start through its entry edge.
      std::vector<Point2> back;
      std::int32_t n = tin.neighbors[static_cast<std::size_t>(start)][static_cast<std::size_t>(startEntry)];
      while (usable(n) && stamp[static_cast<std::size_t>(n)] != levelIndex) {
        stamp[static_cast<std::size_t>(n)] = levelIndex;
        edges(n, entry, exit);
        back.push_back(crossing(n, entry));
        n = tin.neighbors[static_cast<std::size_t>(n)][static_cast<std::size_t>(entry)];
      }
      if (!back.empty()) {
        std::vector<Point2> all;
        all.reserve(back.size() + line.points.size());
        for (auto it = back.rbegin(); it != back.rend(); ++it) append(all, *it);
        for (const auto& p : line.points) append(all, p);
        line.points = std::move(all);
      }
    } else {
      // A ring: the last point equals the first.
      if (line.points.size() > 1) {
        const auto& f = line.points.front();
        const auto& l = line.points.back();
        if (f.north != l.north || f.east != l.east) line.points.push_back(f);
      }
    }
    line.closed = closed;
    removeSpikes(line.points, closed);
    for (std::size_t i = 1; i < line.points.size(); ++i) {
      // sqrt, not std::hypot: no overflow is possible at map scales, and hypot costs
      // several times more (a third of the whole tracing time).
      const double dn = line.points[i].north - line.points[i - 1].north;
      const double de = line.points[i].east - line.points[i - 1].east;
      line.lengthM += std::sqrt(dn * dn + de * de);
    }
    return line;
  }
};

}  // namespace

std::vector<Isoline> isolines(const Tin& tin, std::vector<double> levels) {
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  const std::size_t nt = tin.triangles.size();
  // One pass over the triangles buckets each one under the levels it crosses:
  // level L crosses a triangle when min depth < L <= max depth.
  // The pass is bound by memory: read the depths from a contiguous copy.
  std::vector<double> depth;
  depth.reserve(tin.vertices.size());
  adviseHugePages(depth.data(), tin.vertices.size() * sizeof(double));
  for (const auto& v : tin.vertices) depth.push_back(v.depth);
  std::vector<std::vector<std::int32_t>> crossing(levels.size());
  for (std::size_t t = 0; t < nt; ++t) {
    if (tin.mask[t] != 0) continue;
    const auto& tri = tin.triangles[t];
    const double d0 = depth[static_cast<std::size_t>(tri[0])];
    const double d1 = depth[static_cast<std::size_t>(tri[1])];
    const double d2 = depth[static_cast<std::size_t>(tri[2])];
    const double lo = std::min({d0, d1, d2});
    const double hi = std::max({d0, d1, d2});
    auto it = std::upper_bound(levels.begin(), levels.end(), lo);
    for (; it != levels.end() && *it <= hi; ++it) {
      crossing[static_cast<std::size_t>(it - levels.begin())].push_back(static_cast<std::int32_t>(t));
    }
  }
  std::vector<std::int32_t> stamp;
  stamp.reserve(nt);
  adviseHugePages(stamp.data(), nt * sizeof(std::int32_t));
  stamp.assign(nt, -1);
  std::vector<Isoline> out;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    Tracer tracer{tin, depth, stamp, levels[l], static_cast<std::int32_t>(l)};
    for (std::int32_t t : crossing[l]) {
      if (stamp[static_cast<std::size_t>(t)] == static_cast<std::int32_t>(l)) continue;
      Isoline line = tracer.trace(t);
      if (line.points.size() >= 2) out.push_back(std::move(line));
    }
  }
  return out;
}

std::vector<double> contourLevels(const Tin& tin, const std::vector<double>& explicitLevels,
                                  std::optional<double> intervalM, bool requireInside) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    if (tin.mask[t] != 0) continue;
    for (std::int32_t v : tin.triangles[t]) {
      lo = std::min(lo, tin.vertices[static_cast<std::size_t>(v)].depth);
      hi = std::max(hi, tin.vertices[static_cast<std::size_t>(v)].depth);
    }
  }
  std::vector<double> levels;
  for (double l : explicitLevels) {
    if (!std::isfinite(l)) throw UsageError("contour level '" + formatDouble(l) + "' is not a number");
    levels.push_back(l);
  }
  if (intervalM) {
    if (!(*intervalM > 0)) {
      throw UsageError("value of " + option("interval") + " is " + formatDouble(*intervalM) + ", but should be > 0");
    }
    if (std::isfinite(lo)) {
      const double step = *intervalM;
      // One multiple more on each side than the quotients promise: lo / step and hi / step
      // may round across an integer. The filter below keeps those strictly above lo and up
      // to hi, the levels that cross the data.
      const double first = std::floor(lo / step);
      const double last = std::floor(hi / step) + 1.0;
      if (last - first > 100000) {
        throw UsageError(option("interval") + " " + formatDouble(step) +
                         " gives more than 100000 levels; use a larger interval");
      }
      const int decimals = decimalPlaces(step);
      // An integer count of the multiples: where first is past 2^53, k + 1.0 is k again, and a
      // loop stepping k would never end.
      const auto count = static_cast<long long>(last - first);
      for (long long i = 0; i <= count; ++i) {
        const double k = first + static_cast<double>(i);
        // k * 0.1 is 0.30000000000000004 for k = 3: snap to the decimal multiple, 0.3.
        double level = k * step;
        if (decimals <= 15 && std::abs(level) * std::pow(10.0, decimals) < 0x1p52) {
          level = roundDecimals(level, decimals);
        }
        if (level > lo && level <= hi) levels.push_back(level);
      }
    }
  }
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  if (requireInside) {
    if (levels.empty() && !intervalM)
      throw UsageError("no contour level given; use " + option("levels") + " or " + option("interval"));
    if (levels.empty()) {
      throw GeometryError("no multiple of " + option("interval") + " " + formatDouble(*intervalM) +
                          " m lies inside the depth range of the TIN, " + formatFixed(lo, 2) + " to " +
                          formatFixed(hi, 2) + " m");
    }
    for (double l : levels) {
      if (!(l > lo && l <= hi)) {
        throw GeometryError("contour level " + formatDouble(l) + " m lies outside the depth range of the TIN, " +
                            formatFixed(lo, 2) + " to " + formatFixed(hi, 2) + " m");
      }
    }
  }
  return levels;
}

}  // namespace afm::terrain
