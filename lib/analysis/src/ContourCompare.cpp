#include "afm/analysis/ContourCompare.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"

namespace afm::analysis {

S44Order parseS44Order(const std::string& name) {
  if (name == "exclusive") return S44Order::Exclusive;
  if (name == "special") return S44Order::Special;
  if (name == "1a") return S44Order::Order1a;
  if (name == "1b") return S44Order::Order1b;
  if (name == "2") return S44Order::Order2;
  throw UsageError(option("s44_order") + " '" + name +
                   "' is not an IHO S-44 order; give exclusive, special, 1a, 1b or 2");
}

std::string s44OrderName(S44Order order) {
  switch (order) {
    case S44Order::Exclusive:
      return "exclusive";
    case S44Order::Special:
      return "special";
    case S44Order::Order1a:
      return "1a";
    case S44Order::Order1b:
      return "1b";
    case S44Order::Order2:
      return "2";
  }
  return "";
}

double s44HorizontalUncertaintyM(S44Order order, double depthM) {
  const double d = std::max(0.0, depthM);
  switch (order) {
    case S44Order::Exclusive:
      return 1.0;
    case S44Order::Special:
      return 2.0;
    case S44Order::Order1a:
    case S44Order::Order1b:
      return 5.0 + 0.05 * d;
    case S44Order::Order2:
      return 20.0 + 0.10 * d;
  }
  return 0;
}

std::vector<Polyline> clipToRect(const std::vector<Polyline>& lines, const Rect& r) {
  if (!(r.minX < r.maxX) || !(r.minY < r.maxY)) {
    throw UsageError("the zone [" + formatDouble(r.minX) + ", " + formatDouble(r.maxX) + "] x [" +
                     formatDouble(r.minY) + ", " + formatDouble(r.maxY) +
                     "] is empty; give west < east and south < north");
  }
  std::vector<Polyline> out;
  for (const auto& line : lines) {
    Polyline cur;
    auto flush = [&] {
      if (cur.size() >= 2) out.push_back(std::move(cur));
      cur.clear();
    };
    for (std::size_t i = 1; i < line.size(); ++i) {
      const geo::XY a = line[i - 1], b = line[i];
      if (a.x == b.x && a.y == b.y) continue;
      const double dx = b.x - a.x, dy = b.y - a.y;
      const std::array<double, 4> p = {-dx, dx, -dy, dy};
      const std::array<double, 4> q = {a.x - r.minX, r.maxX - a.x, a.y - r.minY, r.maxY - a.y};
      double t0 = 0, t1 = 1;
      bool inside = true;
      for (std::size_t k = 0; k < 4 && inside; ++k) {
        if (p[k] == 0) {
          if (q[k] < 0) inside = false;
          continue;
        }
        const double t = q[k] / p[k];
        if (p[k] < 0) {
          t0 = std::max(t0, t);
        } else {
          t1 = std::min(t1, t);
        }
        if (t0 > t1) inside = false;
      }
      if (!inside || !(t0 < t1)) {
        flush();
        continue;
      }
      const geo::XY p0 = t0 == 0 ? a : geo::XY{a.x + t0 * dx, a.y + t0 * dy};
      const geo::XY p1 = t1 == 1 ? b : geo::XY{a.x + t1 * dx, a.y + t1 * dy};
      if (!cur.empty() && t0 == 0) {
        cur.push_back(p1);
      } else {
        flush();
        cur = {p0, p1};
      }
      if (t1 < 1) flush();
    }
    flush();
  }
  return out;
}

namespace {

//! The pieces densify() cuts a segment of `len` > 0 into.
double piecesOf(double len, double stepM) {
  return std::max(1.0, std::ceil(len / stepM - 1e-9));
}

//! What densify() would make of some line sets at a step: pieces, segments of positive
//! length, their total and longest length.
struct DensifySize {
  double pieces = 0;
  std::size_t segments = 0;
  double lengthM = 0;
  double longestM = 0;
};

template <typename Segment>
void forEachSegment(const std::vector<const std::vector<Polyline>*>& sets, Segment&& segment) {
  for (const auto* lines : sets) {
    for (const auto& line : *lines) {
      for (std::size_t i = 1; i < line.size(); ++i) {
        const double len = std::hypot(line[i].x - line[i - 1].x, line[i].y - line[i - 1].y);
        if (len > 0) segment(len);
      }
    }
  }
}

DensifySize densifySize(const std::vector<const std::vector<Polyline>*>& sets, double stepM) {
  DensifySize n;
  forEachSegment(sets, [&](double len) {
    n.pieces += piecesOf(len, stepM);
    ++n.segments;
    n.lengthM += len;
    n.longestM = std::max(n.longestM, len);
  });
  return n;
}

//! Refuses a step that cuts `sets` (named `what`) into more pieces than the limit, before any
//! is made. The limit is kMaxDensifySamples, or one piece a segment for lines of more segments:
//! a step of at least the longest segment always fits.
//! Returns the pieces the step makes when it fits.
double checkDensify(const std::vector<const std::vector<Polyline>*>& sets, double stepM, const std::string& what) {
  const DensifySize n = densifySize(sets, stepM);
  const double most = std::max(static_cast<double>(kMaxDensifySamples), static_cast<double>(n.segments));
  if (!(n.pieces > most)) return n.pieces;
  const auto fits = [&](double step) { return densifySize(sets, step).pieces <= most; };
  // The pieces only fall as the step grows: halve the interval between a step below which
  // none fits (the given one, or length / limit) and one that fits (the longest segment).
  double lo = std::max(stepM, n.lengthM / most);
  double hi = std::max(n.longestM, lo);
  for (int i = 0; i < 60 && hi > lo * (1 + 1e-6); ++i) {
    const double mid = std::sqrt(lo) * std::sqrt(hi);
    (fits(mid) ? hi : lo) = mid;
  }
  // The smallest step of two significant digits from there: at most a step or two above `lo`.
  double fit = roundUpTwoDigits(lo);
  for (int i = 0; i < 100 && !fits(fit); ++i) fit = roundUpTwoDigits(fit * 1.01);
  throw UsageError(option("densify_m") + " is " + formatDouble(stepM) + ", which would cut the " +
                   formatDouble(roundMm(n.lengthM)) + " m of " + what + " into " + formatCount(n.pieces) +
                   " sample points, more than the limit of " + formatCount(most) + "; give a " + option("densify_m") +
                   " of at least " + formatDouble(fit) + " m");
}

}  // namespace

double densifyCount(const std::vector<Polyline>& lines, double stepM) {
  return densifySize({&lines}, stepM).pieces;
}

std::vector<std::pair<geo::XY, double>> densify(const std::vector<Polyline>& lines, double stepM) {
  const double total = checkDensify({&lines}, stepM, "lines");
  std::vector<std::pair<geo::XY, double>> out;
  out.reserve(static_cast<std::size_t>(total));
  for (const auto& line : lines) {
    for (std::size_t i = 1; i < line.size(); ++i) {
      const auto& a = line[i - 1];
      const auto& b = line[i];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      if (len <= 0) continue;
      const auto pieces = static_cast<std::size_t>(piecesOf(len, stepM));
      const double w = len / static_cast<double>(pieces);
      for (std::size_t k = 0; k < pieces; ++k) {
        const double f = (static_cast<double>(k) + 0.5) / static_cast<double>(pieces);
        out.push_back({{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)}, w});
      }
    }
  }
  return out;
}

struct SegmentIndex::Impl {
  std::vector<std::array<double, 4>> segs;  // ax, ay, bx, by
  double minX = 0, minY = 0, cell = 1;
  std::int64_t nx = 0, ny = 0;
  std::vector<std::vector<std::uint32_t>> buckets;

  [[nodiscard]] static double segDist(const std::array<double, 4>& s, double x, double y) {
    const double dx = s[2] - s[0], dy = s[3] - s[1];
    const double len2 = dx * dx + dy * dy;
    double f = 0;
    if (len2 > 0) f = std::clamp(((x - s[0]) * dx + (y - s[1]) * dy) / len2, 0.0, 1.0);
    return std::hypot(x - (s[0] + f * dx), y - (s[1] + f * dy));
  }
  [[nodiscard]] std::int64_t cx(double x) const { return static_cast<std::int64_t>(std::floor((x - minX) / cell)); }
  [[nodiscard]] std::int64_t cy(double y) const { return static_cast<std::int64_t>(std::floor((y - minY) / cell)); }
};

SegmentIndex::SegmentIndex(const std::vector<Polyline>& lines) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  double maxX = -std::numeric_limits<double>::infinity(), maxY = maxX;
  m.minX = m.minY = std::numeric_limits<double>::infinity();
  for (const auto& line : lines) {
    for (std::size_t i = 1; i < line.size(); ++i) {
      m.segs.push_back({line[i - 1].x, line[i - 1].y, line[i].x, line[i].y});
      for (const auto& p : {line[i - 1], line[i]}) {
        m.minX = std::min(m.minX, p.x);
        m.minY = std::min(m.minY, p.y);
        maxX = std::max(maxX, p.x);
        maxY = std::max(maxY, p.y);
      }
    }
  }
  if (m.segs.empty()) return;
  const double extent = std::max({maxX - m.minX, maxY - m.minY, 1e-6});
  m.cell = std::max(extent / std::max(1.0, std::sqrt(static_cast<double>(m.segs.size()))), extent / 2048.0);
  m.nx = m.cx(maxX) + 1;
  m.ny = m.cy(maxY) + 1;
  m.buckets.resize(static_cast<std::size_t>(m.nx * m.ny));
  for (std::size_t i = 0; i < m.segs.size(); ++i) {
    const auto& s = m.segs[i];
    const auto x0 = m.cx(std::min(s[0], s[2])), x1 = m.cx(std::max(s[0], s[2]));
    const auto y0 = m.cy(std::min(s[1], s[3])), y1 = m.cy(std::max(s[1], s[3]));
    for (auto y = y0; y <= y1; ++y) {
      for (auto x = x0; x <= x1; ++x)
        m.buckets[static_cast<std::size_t>(y * m.nx + x)].push_back(static_cast<std::uint32_t>(i));
    }
  }
}

SegmentIndex::~SegmentIndex() = default;

double SegmentIndex::distance(double x, double y) const {
  const auto& m = *impl_;
  double best = std::numeric_limits<double>::infinity();
  if (m.segs.empty()) return best;
  const std::int64_t ix = m.cx(x), iy = m.cy(y);
  auto visit = [&](std::int64_t gx, std::int64_t gy) {
    for (std::uint32_t s : m.buckets[static_cast<std::size_t>(gy * m.nx + gx)])
      best = std::min(best, Impl::segDist(m.segs[s], x, y));
  };
  // Rings of cells at Chebyshev distance k around the point's cell; after ring k, anything
  // unvisited lies at least k cells away.
  const std::int64_t kMin = std::max({std::int64_t{0}, -ix, ix - (m.nx - 1), -iy, iy - (m.ny - 1)});
  const std::int64_t kMax = std::max({ix, m.nx - 1 - ix, iy, m.ny - 1 - iy});
  for (std::int64_t k = kMin; k <= kMax; ++k) {
    const std::int64_t x0 = std::max<std::int64_t>(0, ix - k), x1 = std::min(m.nx - 1, ix + k);
    const std::int64_t y0 = std::max<std::int64_t>(0, iy - k), y1 = std::min(m.ny - 1, iy + k);
    if (iy - k >= 0) {
      for (auto gx = x0; gx <= x1; ++gx) visit(gx, iy - k);
    }
    if (k > 0 && iy + k < m.ny) {
      for (auto gx = x0; gx <= x1; ++gx) visit(gx, iy + k);
    }
    for (auto gy = std::max(y0, iy - k + 1); gy <= std::min(y1, iy + k - 1); ++gy) {
      if (ix - k >= 0) visit(ix - k, gy);
      if (k > 0 && ix + k < m.nx) visit(ix + k, gy);
    }
    if (best <= static_cast<double>(k) * m.cell) break;
  }
  return best;
}

double totalLength(const std::vector<Polyline>& lines) {
  double len = 0;
  for (const auto& l : lines) {
    for (std::size_t i = 1; i < l.size(); ++i) len += std::hypot(l[i].x - l[i - 1].x, l[i].y - l[i - 1].y);
  }
  return len;
}

namespace {

//! The smallest value whose cumulative weight reaches q of the total (values sorted by value).
double weightedQuantile(const std::vector<std::pair<double, double>>& sorted, double total, double q) {
  double acc = 0;
  for (const auto& [v, w] : sorted) {
    acc += w;
    if (acc >= q * total * (1 - 1e-12)) return v;
  }
  return sorted.empty() ? 0 : sorted.back().first;
}

DistanceStats stats(const std::vector<std::pair<geo::XY, double>>& samples, const std::vector<double>& d,
                    double tolerance) {
  DistanceStats s;
  s.samples = samples.size();
  std::vector<std::pair<double, double>> dw;
  dw.reserve(samples.size());
  double within = 0, sum = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double w = samples[i].second;
    s.lengthM += w;
    sum += w * d[i];
    if (d[i] <= tolerance) within += w;
    s.maxM = std::max(s.maxM, d[i]);
    dw.emplace_back(d[i], w);
  }
  std::sort(dw.begin(), dw.end());
  if (s.lengthM > 0) {
    s.meanM = sum / s.lengthM;
    s.withinShare = within / s.lengthM;
  }
  s.medianM = weightedQuantile(dw, s.lengthM, 0.5);
  s.p95M = weightedQuantile(dw, s.lengthM, 0.95);
  return s;
}

SideStats sideStats(std::vector<std::pair<double, double>> dw, double reconLength) {
  SideStats s;
  s.samples = dw.size();
  double sum = 0;
  for (const auto& [d, w] : dw) {
    s.lengthM += w;
    sum += d * w;
  }
  std::sort(dw.begin(), dw.end());
  if (s.lengthM > 0) s.meanM = sum / s.lengthM;
  s.p95M = weightedQuantile(dw, s.lengthM, 0.95);
  s.share = reconLength > 0 ? s.lengthM / reconLength : 0;
  return s;
}

}  // namespace

CompareResult compareContours(const std::vector<Polyline>& recon, const std::vector<Polyline>& truth,
                              const CompareOptions& options) {
  if (!(options.densifyM > 0)) {
    throw UsageError(option("densify_m") + " is " + formatDouble(options.densifyM) +
                     ", but should be greater than 0 m");
  }
  if (!(options.toleranceM > 0)) {
    throw UsageError(option("tolerance_m") + " is " + formatDouble(options.toleranceM) +
                     ", but should be greater than 0 m");
  }
  const double reconLen = totalLength(recon), truthLen = totalLength(truth);
  if (!(reconLen > 0) && !options.allowEmptyRecon) {
    throw GeometryError("the reconstructed contour has no line of positive length");
  }
  if (!(truthLen > 0)) throw GeometryError("the true contour has no line of positive length");
  // Both sets together, before either is cut (densify checks each alone).
  checkDensify({&recon, &truth}, options.densifyM, "the recon and the truth");
  const SegmentIndex truthIdx(truth), reconIdx(recon);
  const auto rs = densify(recon, options.densifyM);
  const auto ts = densify(truth, options.densifyM);
  std::vector<double> rd(rs.size()), td(ts.size());
  for (std::size_t i = 0; i < rs.size(); ++i) rd[i] = truthIdx.distance(rs[i].first.x, rs[i].first.y);
  for (std::size_t i = 0; i < ts.size(); ++i) td[i] = reconIdx.distance(ts[i].first.x, ts[i].first.y);

  CompareResult r;
  // With a true surface, each recon sample's true depth: the recon is judged where it has one.
  std::vector<std::optional<double>> rdepth;
  if (options.truthDepth) {
    rdepth.reserve(rs.size());
    for (const auto& [p, w] : rs) rdepth.push_back(options.truthDepth(p.x, p.y));
  }
  auto onData = [&](double x, double y) { return !options.truthDepth || options.truthDepth(x, y).has_value(); };
  if (options.truthDepth) {
    std::vector<std::pair<geo::XY, double>> judged;
    std::vector<double> judgedD;
    for (std::size_t i = 0; i < rs.size(); ++i) {
      if (rdepth[i]) {
        judged.push_back(rs[i]);
        judgedD.push_back(rd[i]);
      } else {
        ++r.offData;
        r.offTruthLengthM += rs[i].second;
      }
    }
    r.reconToTruth = stats(judged, judgedD, options.toleranceM);
    const double sampledM = r.offTruthLengthM + r.reconToTruth.lengthM;
    r.offTruthShare = sampledM > 0 ? r.offTruthLengthM / sampledM : 0;
  } else {
    r.reconToTruth = stats(rs, rd, options.toleranceM);
  }
  r.truthToRecon = stats(ts, td, options.toleranceM);
  // Line ends are not midpoints of a piece: let them count for the largest distance too.
  for (const auto& l : recon) {
    if (l.empty()) continue;
    for (const auto& p : {l.front(), l.back()})
      if (onData(p.x, p.y)) r.reconToTruth.maxM = std::max(r.reconToTruth.maxM, truthIdx.distance(p.x, p.y));
  }
  for (const auto& l : truth) {
    if (l.empty()) continue;
    for (const auto& p : {l.front(), l.back()})
      r.truthToRecon.maxM = std::max(r.truthToRecon.maxM, reconIdx.distance(p.x, p.y));
  }
  r.hausdorffM = std::max(r.reconToTruth.maxM, r.truthToRecon.maxM);
  r.lengthRatio = reconLen / truthLen;

  if (options.truthDepth) {
    r.signedAvailable = true;
    std::vector<std::pair<double, double>> shoal, deep;
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const auto& depth = rdepth[i];
      if (!depth) continue;
      if (*depth < options.levelM) {
        shoal.emplace_back(rd[i], rs[i].second);
        if (rd[i] > options.toleranceM) {
          ++r.shoalViolations;
          r.shoalViolationLengthM += rs[i].second;
        }
      } else {
        deep.emplace_back(rd[i], rs[i].second);
      }
    }
    r.shoal = sideStats(std::move(shoal), r.reconToTruth.lengthM);
    r.deep = sideStats(std::move(deep), r.reconToTruth.lengthM);
  }
  return r;
}

namespace {

double s6(double v) {
  return roundDecimals(v, 6);
}

nlohmann::json toJson(const DistanceStats& s) {
  if (s.samples == 0) {
    // Nothing judged (no recon in the zone, or none on the truth's data): no distances.
    return {{"samples", 0},
            {"length_m", 0.0},
            {"mean_m", nullptr},
            {"median_m", nullptr},
            {"p95_m", nullptr},
            {"max_m", nullptr},
            {"within_tolerance_share", nullptr}};
  }
  return {{"samples", s.samples},
          {"length_m", roundMm(s.lengthM)},
          {"mean_m", roundMm(s.meanM)},
          {"median_m", roundMm(s.medianM)},
          {"p95_m", roundMm(s.p95M)},
          {"max_m", roundMm(s.maxM)},
          {"within_tolerance_share", s6(s.withinShare)}};
}

nlohmann::json toJson(const SideStats& s) {
  if (s.samples == 0) {
    // No recon on this side: its share is 0 and it has no distances.
    return {{"samples", 0}, {"length_m", 0.0}, {"share", 0.0}, {"mean_m", nullptr}, {"p95_m", nullptr}};
  }
  return {{"samples", s.samples},
          {"length_m", roundMm(s.lengthM)},
          {"share", s6(s.share)},
          {"mean_m", roundMm(s.meanM)},
          {"p95_m", roundMm(s.p95M)}};
}

}  // namespace

nlohmann::json toJson(const CompareResult& r) {
  nlohmann::json j;
  j["recon_to_truth"] = toJson(r.reconToTruth);
  j["truth_to_recon"] = toJson(r.truthToRecon);
  j["hausdorff_m"] = roundMm(r.hausdorffM);
  j["completeness"] = s6(r.truthToRecon.withinShare);
  j["correctness"] = r.reconToTruth.samples > 0 ? nlohmann::json(s6(r.reconToTruth.withinShare)) : nlohmann::json();
  j["length_ratio"] = s6(r.lengthRatio);
  if (r.signedAvailable) {
    j["recon_off_truth"] = {
        {"samples", r.offData}, {"length_m", roundMm(r.offTruthLengthM)}, {"share", s6(r.offTruthShare)}};
    j["signed"] = {{"unsafe_side", "shoal"},
                   {"shoal", toJson(r.shoal)},
                   {"deep", toJson(r.deep)},
                   {"off_truth_samples", r.offData},
                   {"shoal_violations", r.shoalViolations},
                   {"shoal_violation_length_m", roundMm(r.shoalViolationLengthM)}};
  } else {
    j["recon_off_truth"] = nullptr;
    j["signed"] = nullptr;
    j["signed_unavailable"] =
        "the truth is a vector file without depths, so the side of the truth each recon point lies on is unknown; "
        "give the truth as a .afmtin for the signed displacement";
  }
  return j;
}

}  // namespace afm::analysis
