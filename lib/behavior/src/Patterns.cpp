#include "afm/behavior/Patterns.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "afm/core/Error.hpp"
#include "afm/core/Units.hpp"

namespace afm::behavior {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

double distance(Point2 a, Point2 b) {
  return std::hypot(a.north - b.north, a.east - b.east);
}

//! An angle wrapped to [0, 2π) strictly (wrapTwoPi(−tiny) rounds to 2π).
double wrapHeading(double a) {
  const double h = wrapTwoPi(a);
  return h >= kTwoPi ? 0.0 : h;
}

//! The bearing from `from` to `to` in [0, 2π) (0 when they coincide).
double bearing(Point2 from, Point2 to) {
  return wrapHeading(std::atan2(to.east - from.east, to.north - from.north));
}

std::string fmt(const char* format, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

//! True when the ray from p along heading h (t ≥ 0) meets the zone (slab test).
bool rayHitsZone(Point2 p, double h, const Zone& z) {
  double tMin = 0, tMax = std::numeric_limits<double>::infinity();
  const auto slab = [&](double origin, double dir, double lo, double hi) {
    if (std::abs(dir) < 1e-12) return origin >= lo && origin <= hi;
    double t1 = (lo - origin) / dir, t2 = (hi - origin) / dir;
    if (t1 > t2) std::swap(t1, t2);
    tMin = std::max(tMin, t1);
    tMax = std::min(tMax, t2);
    return tMin <= tMax;
  };
  return slab(p.north, std::cos(h), z.south, z.north) && slab(p.east, std::sin(h), z.west, z.east);
}

}  // namespace

// ---------------------------------------------------------------------------------------- Path

Path::Path(std::vector<Point2> points) : points_(std::move(points)) {
  cumulative_.reserve(points_.size());
  double s = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) s += distance(points_[i - 1], points_[i]);
    cumulative_.push_back(s);
  }
}

std::size_t Path::segmentAt(double s) const {
  if (points_.size() < 2) return 0;
  s = std::clamp(s, 0.0, length());
  // The first vertex beyond s ends the segment holding s (zero-length segments are skipped).
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  if (it == cumulative_.end()) {
    // s = length: the last segment of positive length (or the last one of all).
    std::size_t j = points_.size() - 1;
    while (j > 1 && cumulative_[j - 1] >= cumulative_[j]) --j;
    return j - 1;
  }
  return static_cast<std::size_t>(it - cumulative_.begin()) - 1;
}

Point2 Path::at(double s) const {
  if (points_.empty()) return {};
  if (points_.size() == 1 || s <= 0) return points_.front();
  if (s >= length()) return points_.back();
  const std::size_t i = segmentAt(s);
  const Point2 a = points_[i], b = points_[i + 1];
  const double len = cumulative_[i + 1] - cumulative_[i];
  const double f = len > 0 ? (s - cumulative_[i]) / len : 0.0;
  return {a.north + f * (b.north - a.north), a.east + f * (b.east - a.east)};
}

double Path::project(Point2 p, double from, double to) const {
  if (points_.size() < 2) return 0;
  from = std::clamp(from, 0.0, length());
  to = std::clamp(to, from, length());
  double bestS = from;
  double bestD2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = segmentAt(from); i + 1 < points_.size() && cumulative_[i] <= to; ++i) {
    const Point2 a = points_[i], b = points_[i + 1];
    const double len = cumulative_[i + 1] - cumulative_[i];
    // Arc length along this segment of p's foot, limited to the part of [from, to] on it.
    double u = 0;
    if (len > 0) u = ((p.north - a.north) * (b.north - a.north) + (p.east - a.east) * (b.east - a.east)) / len;
    u = std::clamp(u, std::max(from - cumulative_[i], 0.0), std::min(to - cumulative_[i], len));
    const double f = len > 0 ? u / len : 0.0;
    const double dn = a.north + f * (b.north - a.north) - p.north;
    const double de = a.east + f * (b.east - a.east) - p.east;
    const double d2 = dn * dn + de * de;
    if (d2 < bestD2) {
      bestD2 = d2;
      bestS = cumulative_[i] + u;
    }
  }
  return std::clamp(bestS, from, to);
}

// ------------------------------------------------------------------------------------ Patterns

Path spiralPath(Point2 centre, double intervalM, double maxRadiusM, double stepM) {
  if (!(intervalM > 0)) throw SimulationError("spiral: the search interval must be positive");
  if (!(stepM > 0)) throw SimulationError("spiral: the step must be positive");
  if (!(maxRadiusM >= 0)) throw SimulationError("spiral: the radius must not be negative");
  const double b = intervalM;
  const auto point = [&](double theta) {
    const double r = b * theta;
    return Point2{centre.north + r * std::cos(theta), centre.east + r * std::sin(theta)};
  };
  // The chord between the spiral's points at θ1 and θ2 (law of cosines).
  const auto chord = [&](double t1, double t2) {
    const double r1 = b * t1, r2 = b * t2;
    return std::sqrt(std::max(r1 * r1 + r2 * r2 - 2 * r1 * r2 * std::cos(t2 - t1), 0.0));
  };
  const double thetaMax = maxRadiusM / b;
  std::vector<Point2> pts{centre};
  double theta = 0;
  while (theta < thetaMax) {
    const double r = b * theta;
    double dTheta = stepM / std::sqrt(r * r + b * b);  // arc ≈ step; then make the chord = step
    for (int k = 0; k < 30; ++k) {
      const double c = chord(theta, theta + dTheta);
      if (std::abs(c - stepM) <= 1e-12 * stepM || c <= 0) break;
      dTheta *= stepM / c;
    }
    theta = std::min(theta + dTheta, thetaMax);
    pts.push_back(point(theta));
  }
  return Path(std::move(pts));
}

Path lawnmowerPath(const Zone& zone, double spacingM, int axis, Point2 start) {
  if (!(spacingM > 0)) throw SimulationError("lawnmower: the lane spacing must be positive");
  if (!(zone.north >= zone.south) || !(zone.east >= zone.west))
    throw SimulationError("lawnmower: the zone's limits are inverted");
  if (axis < 0 || axis > 2) throw SimulationError("lawnmower: unknown lane axis " + std::to_string(axis));
  const double height = zone.north - zone.south, width = zone.east - zone.west;
  const bool eastWest = axis == 2 || (axis == 0 && width > height);
  // The corner nearest `start`: the nearer north limit and the nearer east limit.
  const bool fromSouth = std::abs(start.north - zone.south) <= std::abs(start.north - zone.north);
  const bool fromWest = std::abs(start.east - zone.west) <= std::abs(start.east - zone.east);

  // Lane offsets from the starting edge, across the lanes.
  const double across = eastWest ? height : width;
  std::vector<double> offsets;
  if (across <= spacingM) {
    offsets.push_back(across / 2);
  } else {
    const auto n = static_cast<std::size_t>(std::ceil(across / spacingM - 1e-9));
    for (std::size_t i = 0; i < n; ++i)
      offsets.push_back(std::min(spacingM / 2 + static_cast<double>(i) * spacingM, across - spacingM / 2));
  }

  std::vector<Point2> pts;
  pts.reserve(2 * offsets.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const bool forward = i % 2 == 0;  // away from the starting corner along the lane
    if (eastWest) {
      const double n = fromSouth ? zone.south + offsets[i] : zone.north - offsets[i];
      const double e0 = fromWest == forward ? zone.west : zone.east;
      const double e1 = fromWest == forward ? zone.east : zone.west;
      pts.push_back({n, e0});
      pts.push_back({n, e1});
    } else {
      const double e = fromWest ? zone.west + offsets[i] : zone.east - offsets[i];
      const double n0 = fromSouth == forward ? zone.south : zone.north;
      const double n1 = fromSouth == forward ? zone.north : zone.south;
      pts.push_back({n0, e});
      pts.push_back({n1, e});
    }
  }
  return Path(std::move(pts));
}

Path expandingBoxPath(Point2 centre, double spacingM, double maxHalfWidthM) {
  if (!(spacingM > 0)) throw SimulationError("expanding box: the spacing must be positive");
  if (!(maxHalfWidthM >= 0)) throw SimulationError("expanding box: the half width must not be negative");
  constexpr double kDn[4] = {1, 0, -1, 0};  // north, east, south, west: clockwise
  constexpr double kDe[4] = {0, 1, 0, -1};
  const double limit = maxHalfWidthM * (1 + 1e-12) + 1e-9;
  std::vector<Point2> pts{centre};
  double n = 0, e = 0;  // relative to the centre
  for (int leg = 0;; ++leg) {
    const int lap = leg / 2 + 1;  // legs come in pairs of one length
    const double len = static_cast<double>(lap) * spacingM;
    const double nn = n + kDn[leg % 4] * len, ne = e + kDe[leg % 4] * len;
    if (std::abs(nn) > limit || std::abs(ne) > limit) break;
    n = nn;
    e = ne;
    pts.push_back({centre.north + n, centre.east + e});
  }
  return Path(std::move(pts));
}

Path clipSegmentToZone(Point2 a, Point2 b, const Zone& zone) {
  // Liang and Barsky: a + t·(b − a), t in [0, 1], cut by each of the four edges.
  const double dn = b.north - a.north, de = b.east - a.east;
  double t0 = 0, t1 = 1;
  // The edge keeps the points with p·t ≤ q.
  const auto keep = [&](double p, double q) {
    if (p == 0) return q >= 0;
    const double r = q / p;
    if (p < 0) {
      t0 = std::max(t0, r);
    } else {
      t1 = std::min(t1, r);
    }
    return t0 <= t1;
  };
  if (!keep(-dn, a.north - zone.south) || !keep(dn, zone.north - a.north) || !keep(-de, a.east - zone.west) ||
      !keep(de, zone.east - a.east)) {
    return Path();
  }
  return Path({{a.north + t0 * dn, a.east + t0 * de}, {a.north + t1 * dn, a.east + t1 * de}});
}

Path wagonWheelPath(Point2 centre, double radiusM, int spokes) {
  if (spokes < 1) throw SimulationError("wagon wheel: there must be at least one spoke");
  if (!(radiusM >= 0)) throw SimulationError("wagon wheel: the radius must not be negative");
  std::vector<Point2> pts{centre};
  for (int k = 0; k < spokes; ++k) {
    const double b = kTwoPi * k / spokes;
    pts.push_back({centre.north + radiusM * std::cos(b), centre.east + radiusM * std::sin(b)});
    pts.push_back(centre);
  }
  return Path(std::move(pts));
}

// -------------------------------------------------------------------------------- PathFollower

PathFollower::PathFollower(Path path, double lookaheadM) : path_(std::move(path)), lookahead_(lookaheadM) {
  if (!(lookaheadM > 0)) throw SimulationError("path follower: the look-ahead must be positive");
}

double PathFollower::heading(double north, double east) {
  const Point2 v{north, east};
  const double len = path_.length();
  s_ = path_.project(v, s_, s_ + 2 * lookahead_);
  const double carrotS = std::min(s_ + lookahead_, len);
  const Point2 carrot = path_.at(carrotS);
  if (s_ + lookahead_ >= len && distance(v, path_.at(len)) <= lookahead_) done_ = true;
  if (distance(v, carrot) > 1e-9) return bearing(v, carrot);
  // On the carrot: fly the path's direction there.
  if (path_.points().size() < 2 || len <= 0) return 0;
  const std::size_t i = path_.segmentAt(carrotS);
  return bearing(path_.points()[i], path_.points()[i + 1]);
}

// ------------------------------------------------------------------------------ PatternBehavior

PatternBehavior::PatternBehavior(std::string name, int priority, Path path, double lookaheadM, bool repeat)
    : Behavior(std::move(name), priority),
      follower_(path, lookaheadM),
      original_(std::move(path)),
      lookahead_(lookaheadM),
      repeat_(repeat) {}

Request PatternBehavior::step(const Perception& p, std::vector<Event>& events) {
  Request r;
  if (reported_) return r;  // flown once, no repeat: leave heading to others
  double h = follower_.heading(p.north, p.east);
  if (follower_.done()) {
    if (repeat_) {
      events.push_back(
          {p.timeS, name(), "pattern_done", fmt("flew the %.0f m pattern; starting again", original_.length())});
      follower_ = PathFollower(original_, lookahead_);
      h = follower_.heading(p.north, p.east);
    } else {
      events.push_back({p.timeS, name(), "pattern_done", fmt("flew the %.0f m pattern", original_.length())});
      reported_ = true;
    }
  }
  r.headingRad = h;
  return r;
}

std::string PatternBehavior::state() const {
  if (reported_) return "done";
  return "leg " + std::to_string(follower_.path().segmentAt(follower_.progressM()) + 1);
}

// ----------------------------------------------------------------------------- ReactiveBehavior

ReactiveBehavior::ReactiveBehavior(std::string name, int priority, Zone zone, RandomStream rng)
    : Behavior(std::move(name), priority), zone_(zone), rng_(rng) {}

Request ReactiveBehavior::step(const Perception& p, std::vector<Event>& events) {
  const Point2 v{p.north, p.east};
  const bool inside = zone_.contains(p.north, p.east);
  if (inside) {
    if (heading_ < 0) {
      heading_ = wrapHeading(rng_.uniform(0, kTwoPi));
      events.push_back({p.timeS, name(), "state", fmt("straight: random heading %.1f deg", radToDeg(heading_))});
    }
    outside_ = false;
  } else if (!outside_ || heading_ < 0 || !rayHitsZone(v, heading_, zone_)) {
    // Left the zone (or the held heading no longer leads back into it): a heading within
    // ±60° of the bearing to the centre, among those whose rays reach the zone. Seen from
    // outside, the zone spans less than 180° about the centre's bearing, between its corners.
    const double c = bearing(v, zone_.centre());
    double lo = 0, hi = 0;
    for (const Point2 corner : {Point2{zone_.south, zone_.west}, Point2{zone_.south, zone_.east},
                                Point2{zone_.north, zone_.west}, Point2{zone_.north, zone_.east}}) {
      const double rel = wrapPi(bearing(v, corner) - c);
      lo = std::min(lo, rel);
      hi = std::max(hi, rel);
    }
    const double cone = degToRad(60);
    lo = std::max(lo, -cone);
    hi = std::min(hi, cone);
    const bool redraw = outside_ && heading_ >= 0;
    heading_ = wrapHeading(c + rng_.uniform(lo, hi));
    outside_ = true;
    events.push_back({p.timeS, name(), "state",
                      fmt(redraw ? "turning back: the held heading misses the zone; new heading %.1f deg "
                                   "(zone centre at %.1f deg)"
                                 : "turning back: left the zone; new heading %.1f deg (zone centre at %.1f deg)",
                          radToDeg(heading_), radToDeg(c))});
  }
  Request r;
  r.headingRad = heading_;
  return r;
}

}  // namespace afm::behavior
