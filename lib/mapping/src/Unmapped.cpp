#include "afm/mapping/Unmapped.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "afm/core/Error.hpp"

namespace afm::mapping {

namespace {

constexpr long long kNone = -1;

// 1-D squared distance transform of f (kNone = no site there) by the lower envelope of
// the parabolas y = (x − q)² + f[q] of the sites (Felzenszwalb & Huttenlocher 2012).
// Writes d[i] = min_q (i − q)² + f[q], or kNone when f has no site. O(n).
void transform1d(const long long* f, long long* d, int n, std::vector<int>& v, std::vector<double>& z) {
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  int k = -1;
  const auto height = [&](int q) { return static_cast<double>(f[q]) + static_cast<double>(q) * q; };
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNone) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -HUGE_VAL;
      z[1] = HUGE_VAL;
      continue;
    }
    // z[0] = −∞, so the loop stops at k = 0 at the latest.
    double s = (height(q) - height(v[static_cast<std::size_t>(k)])) / (2.0 * (q - v[static_cast<std::size_t>(k)]));
    while (s <= z[static_cast<std::size_t>(k)]) {
      --k;
      s = (height(q) - height(v[static_cast<std::size_t>(k)])) / (2.0 * (q - v[static_cast<std::size_t>(k)]));
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = HUGE_VAL;
  }
  if (k < 0) {
    std::fill(d, d + n, kNone);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    const long long dq = q - p;
    d[q] = dq * dq + f[p];
  }
}

// The cells no circle may hold: visited, or in `alsoExcluded` (those outside the grid ignored).
std::vector<unsigned char> blockedCells(const GridMaps& maps, const std::vector<Cell>& alsoExcluded) {
  const GridSpec& spec = maps.spec();
  const std::vector<int>& visits = maps.visitCounts();
  std::vector<unsigned char> site(visits.size());
  for (std::size_t i = 0; i < visits.size(); ++i) site[i] = visits[i] > 0 ? 1 : 0;
  for (const Cell& c : alsoExcluded) {
    if (spec.contains(c)) site[static_cast<std::size_t>(spec.index(c))] = 1;
  }
  return site;
}

}  // namespace

std::vector<long long> squaredDistanceTransform(const std::vector<unsigned char>& site, int rows, int cols) {
  if (rows < 0 || cols < 0 || site.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw Error("squaredDistanceTransform: the mask does not hold rows·cols cells");
  }
  const auto nr = static_cast<std::size_t>(rows), nc = static_cast<std::size_t>(cols);
  std::vector<long long> out(nr * nc, kNone);
  if (nr == 0 || nc == 0) return out;
  std::vector<int> v;
  std::vector<double> z;
  // Pass 1, along the columns: the distance (in rows) to the nearest site of the same
  // column, by a sweep north and a sweep south over whole rows (cache-friendly); its
  // square is the 1-D transform of the column. kNone where the column has no site.
  constexpr int kFar = std::numeric_limits<int>::max() / 2;  // "no site": kFar + rows cannot overflow
  std::vector<int> up(nr * nc);
  for (std::size_t c = 0; c < nc; ++c) up[c] = site[c] != 0 ? 0 : kFar;
  for (std::size_t i = nc; i < nr * nc; ++i) up[i] = site[i] != 0 ? 0 : up[i - nc] + 1;
  std::vector<int> down(nc, kFar);
  for (std::size_t r = nr; r-- > 0;) {
    for (std::size_t c = 0; c < nc; ++c) {
      const std::size_t i = r * nc + c;
      down[c] = site[i] != 0 ? 0 : down[c] + 1;
      const long long d = std::min(up[i], down[c]);
      out[i] = d >= kFar ? kNone : d * d;
    }
  }
  // Pass 2, along each row (over columns), in place through a copy of the row.
  std::vector<long long> g(nc);
  for (std::size_t r = 0; r < nr; ++r) {
    std::copy(out.begin() + static_cast<std::ptrdiff_t>(r * nc),
              out.begin() + static_cast<std::ptrdiff_t>((r + 1) * nc), g.begin());
    transform1d(g.data(), out.data() + r * nc, cols, v, z);
  }
  return out;
}

std::optional<Circle> largestUnmappedRegion(const GridMaps& maps, const std::vector<Cell>& alsoExcluded) {
  const GridSpec& spec = maps.spec();
  const std::vector<unsigned char> site = blockedCells(maps, alsoExcluded);
  const std::vector<long long> d2 = squaredDistanceTransform(site, spec.rows, spec.cols);

  std::optional<Circle> best;
  double bestR = -1;  // in cells
  for (int r = 0; r < spec.rows; ++r) {
    const double edgeRow = std::min(r + 0.5, spec.rows - r - 0.5);
    if (edgeRow <= bestR) continue;
    for (int c = 0; c < spec.cols; ++c) {
      const auto i = static_cast<std::size_t>(spec.index({r, c}));
      if (site[i] != 0) continue;
      const double edge = std::min(edgeRow, std::min(c + 0.5, spec.cols - c - 0.5));
      if (edge <= bestR) continue;  // cannot beat the best (strictly), skip the square root
      const double radius = d2[i] < 0 ? edge : std::min(std::sqrt(static_cast<double>(d2[i])), edge);
      if (radius > bestR) {
        bestR = radius;
        const Point2 p = spec.centre({r, c});
        best = Circle{p.north, p.east, radius * spec.cellM, Cell{r, c}};
      }
    }
  }
  return best;
}

std::optional<Circle> largestUnmappedRegionBesideFeature(const GridMaps& maps, const FeatureSide& side,
                                                         const std::vector<Cell>& alsoExcluded) {
  const GridSpec& spec = maps.spec();
  const std::vector<unsigned char> site = blockedCells(maps, alsoExcluded);
  const std::vector<long long> d2 = squaredDistanceTransform(site, spec.rows, spec.cols);
  // Every free cell by its radius, largest first, row-major among equals; the first whose
  // border holds the feature's side wins, so the border is scanned only for those tried.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < site.size(); ++i) {
    if (site[i] == 0 && d2[i] > 0) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d2[a] > d2[b]; });
  const std::vector<double>& depth = maps.meanDepths();
  for (const std::size_t i : order) {
    const int r = static_cast<int>(i / static_cast<std::size_t>(spec.cols));
    const int c = static_cast<int>(i % static_cast<std::size_t>(spec.cols));
    const double radius = std::sqrt(static_cast<double>(d2[i]));
    const double border = radius + 1.5;
    const int reach = static_cast<int>(std::ceil(border));
    int onSide = 0, known = 0;
    for (int rr = std::max(0, r - reach); rr <= std::min(spec.rows - 1, r + reach); ++rr) {
      for (int cc = std::max(0, c - reach); cc <= std::min(spec.cols - 1, c + reach); ++cc) {
        if (std::hypot(rr - r, cc - c) > border) continue;
        const double d = depth[static_cast<std::size_t>(spec.index({rr, cc}))];
        if (!std::isfinite(d)) continue;
        ++known;
        if (side.holds(d)) ++onSide;
      }
    }
    if (known > 0 && 2 * onSide >= known) {
      const Point2 p = spec.centre({r, c});
      return Circle{p.north, p.east, radius * spec.cellM, Cell{r, c}};
    }
  }
  return std::nullopt;
}

}  // namespace afm::mapping
