#include "afm/sim/Altimeter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "afm/core/Error.hpp"

namespace afm::sim {
namespace {

using terrain::Ned;
using terrain::RayHit;
using terrain::TerrainHint;

inline double dot(const Ned& a, const Ned& b) {
  return a.north * b.north + a.east * b.east + a.down * b.down;
}
inline double norm(const Ned& a) {
  return std::sqrt(dot(a, a));
}
inline Ned scaled(const Ned& a, double s) {
  return {a.north * s, a.east * s, a.down * s};
}
inline Ned plus(const Ned& a, const Ned& b) {
  return {a.north + b.north, a.east + b.east, a.down + b.down};
}
inline Ned cross(const Ned& a, const Ned& b) {
  return {a.east * b.down - a.down * b.east, a.down * b.north - a.north * b.down, a.north * b.east - a.east * b.north};
}

//! The angle between the reversed axis −a (unit) and the bottom normal n (unit), accurate
//! near 0 (atan2 of sine and cosine rather than acos of the cosine).
inline double incidence(const Ned& a, const Ned& n) {
  return std::atan2(norm(cross(a, n)), -dot(a, n));
}

//! The ring of edge rays: the cone's edge sampled at kRing equally spaced azimuths, the first
//! one towards the direction of steepest approach to the bottom plane at the axis.
constexpr std::size_t kRing = 8;
constexpr std::array<double, kRing> kRingCos = {1.0,  std::numbers::sqrt2 / 2,  0.0, -std::numbers::sqrt2 / 2,
                                                -1.0, -std::numbers::sqrt2 / 2, 0.0, std::numbers::sqrt2 / 2};
constexpr std::array<double, kRing> kRingSin = {0.0, std::numbers::sqrt2 / 2,  1.0,  std::numbers::sqrt2 / 2,
                                                0.0, -std::numbers::sqrt2 / 2, -1.0, -std::numbers::sqrt2 / 2};

//! Whether the disc of `radius` about the horizontal position of `p` lies inside triangle t.
bool insideTriangle(const terrain::Tin& tin, std::int32_t t, const Ned& p, double radius) {
  if (t < 0 || static_cast<std::size_t>(t) >= tin.triangles.size()) return false;
  const auto& tri = tin.triangles[static_cast<std::size_t>(t)];
  for (std::size_t i = 0; i < 3; ++i) {
    const terrain::Vertex& a = tin.vertices[static_cast<std::size_t>(tri[i])];
    const terrain::Vertex& b = tin.vertices[static_cast<std::size_t>(tri[(i + 1) % 3])];
    const double en = b.north - a.north;
    const double ee = b.east - a.east;
    // Twice the signed area of (a, b, p), > 0 with p left of a→b (inside: counter-clockwise).
    const double area = ee * (p.north - a.north) - en * (p.east - a.east);
    if (!(area > 0) || area * area < radius * radius * (en * en + ee * ee)) return false;
  }
  return true;
}

//! Below this sine the normal is taken as parallel to the axis (no direction of approach).
constexpr double kParallel = 1e-12;

}  // namespace

const char* toString(PingStatus s) {
  switch (s) {
    case PingStatus::Valid:
      return "valid";
    case PingStatus::False:
      return "false_return";
    case PingStatus::OutOfRange:
      return "out_of_range";
    case PingStatus::Specular:
      return "specular";
    case PingStatus::Dropout:
      return "dropout";
  }
  return "unknown";
}

terrain::Ned beamAxis(double headingRad, double pitchRad) {
  const double st = std::sin(pitchRad);
  return {st * std::cos(headingRad), st * std::sin(headingRad), std::cos(pitchRad)};
}

std::optional<BeamGeometry> beamGeometry(const terrain::Terrain& terrain, const terrain::Ned& origin,
                                         const terrain::Ned& axis, const AltimeterParams& p,
                                         terrain::TerrainHint& hint) {
  const double axisLen = norm(axis);
  if (!(axisLen > 0) || !std::isfinite(axisLen) || !(p.maxRangeM > 0)) return std::nullopt;
  const Ned a = scaled(axis, 1.0 / axisLen);
  double alpha = 0.5 * p.coneFullAngleRad;
  if (!(alpha > 0)) alpha = 0;
  alpha = std::min(alpha, 0.5 * std::numbers::pi - 1e-6);  // the edge must still point below the horizon of the axis

  // The triangle under the vehicle: every ray starts its walk there (and the caller's hint
  // stays there for the next ping, a few decimetres along the track).
  if (!terrain.depthAt(origin.north, origin.east, hint)) return std::nullopt;
  const TerrainHint start = hint;

  std::optional<RayHit> best;
  auto cast = [&](const Ned& dir, double reach) {
    if (!(reach > 0)) return;
    TerrainHint h = start;
    auto hit = terrain.intersectRay(origin, dir, reach, h);
    if (hit && (!best || hit->range < best->range)) best = hit;
  };
  auto limit = [&] { return best ? std::min(p.maxRangeM, best->range) : p.maxRangeM; };
  auto finish = [&]() -> std::optional<BeamGeometry> {
    if (!best) return std::nullopt;
    BeamGeometry g;
    g.rangeM = best->range;
    g.incidenceRad = incidence(a, best->normal);
    g.point = best->point;
    return g;
  };

  // 1. The axis, and the bottom plane where it lands (a level bottom when it meets none
  // within range: the cone's edge nearer the vertical may still reach it).
  cast(a, p.maxRangeM);
  if (alpha == 0) return finish();
  const Ned n = best ? best->normal : Ned{0, 0, -1};
  const double cosPhi = -dot(a, n);
  const double phi = incidence(a, n);
  // −n = cos φ·a + sin φ·w: w, across the axis, is the direction of steepest approach; the
  // cone's edge ray towards it is u = cos α·a + sin α·w.
  Ned e1 = plus(scaled(n, -1.0), scaled(a, -cosPhi));
  const double sinPhi = norm(e1);
  if (sinPhi > kParallel) {
    e1 = scaled(e1, 1.0 / sinPhi);
  } else {
    // The normal is along the axis: the ring's orientation does not matter.
    const Ned ref = std::abs(a.north) < 0.9 ? Ned{1, 0, 0} : Ned{0, 1, 0};
    e1 = plus(ref, scaled(a, -dot(ref, a)));
    e1 = scaled(e1, 1.0 / norm(e1));
  }
  const double ca = std::cos(alpha);
  const double sa = std::sin(alpha);

  // Over a TinTerrain the hit triangle's plane answers analytically for any ray whose
  // horizontal path stays inside that triangle (the bottom there is that plane).
  const auto* tinTerrain = dynamic_cast<const terrain::TinTerrain*>(&terrain);
  const terrain::Tin* tin = best && tinTerrain != nullptr && cosPhi > 0 ? &tinTerrain->tin() : nullptr;
  const std::int32_t tri = best ? best->triangle : -1;
  const double dPerp = best ? best->range * cosPhi : 0;  // perpendicular distance to that plane
  if (tin != nullptr) {
    // The plane's nearest in-cone point. When the cone's horizontal shadow up to that range
    // lies inside the triangle, no other bottom is within reach: the answer is exact.
    const double r = phi <= alpha ? dPerp : dPerp / std::cos(phi - alpha);
    const double tilt = std::acos(std::clamp(a.down, -1.0, 1.0));
    const double shadow = r * std::sin(std::min(0.5 * std::numbers::pi, tilt + alpha));
    if (insideTriangle(*tin, tri, origin, shadow)) {
      const Ned u = phi <= alpha ? scaled(n, -1.0) : plus(scaled(a, ca), scaled(e1, sa));
      best->range = r;
      best->point = plus(origin, scaled(u, r));
      return finish();
    }
  }
  const bool originInside = tin != nullptr && insideTriangle(*tin, tri, origin, 0.0);
  auto trace = [&](const Ned& u, double reach) {
    if (!(reach > 0)) return;
    if (originInside) {
      const double c = -dot(n, u);
      const double s = c > 0 ? dPerp / c : std::numeric_limits<double>::infinity();
      if (s <= reach) {
        const Ned at = plus(origin, scaled(u, s));
        if (insideTriangle(*tin, tri, at, 0.0)) {
          if (s < best->range) {
            best->range = s;
            best->point = at;
            best->normal = n;
            best->triangle = tri;
          }
          return;
        }
      } else if (insideTriangle(*tin, tri, plus(origin, scaled(u, reach)), 0.0)) {
        return;  // above the plane all the way to `reach`
      }
    }
    cast(u, reach);
  };

  // 2. Normal inside the cone: the foot of the perpendicular on that plane, along −n.
  if (sinPhi > kParallel && phi <= alpha && cosPhi > 0) trace(scaled(n, -1.0), limit());
  // 3. The cone's edge: ray 0 is the edge ray towards −n (the nearest in-cone point of the
  // plane when the normal is outside the cone); the others catch a nearer wall or slope
  // that the plane at the axis does not show. Each ray only needs to reach the best so far.
  const Ned e2 = cross(a, e1);
  for (std::size_t i = 0; i < kRing; ++i) {
    const Ned side = plus(scaled(e1, kRingCos[i]), scaled(e2, kRingSin[i]));
    trace(plus(scaled(a, ca), scaled(side, sa)), limit());
  }
  return finish();
}

Ping simulatePing(const terrain::Terrain& terrain, const terrain::Ned& origin, double headingRad, double pitchRad,
                  const AltimeterParams& p, RandomStream& rng, terrain::TerrainHint& hint) {
  const auto g = beamGeometry(terrain, origin, beamAxis(headingRad, pitchRad), p, hint);
  // Always the same three draws, in this order, whatever the outcome: the stream's position
  // depends only on the number of pings.
  const double uDropout = rng.uniform();
  const double uFalse = rng.uniform();
  const double noise = rng.normal();

  Ping ping;
  if (g) ping.trueRangeM = g->rangeM;
  if (uDropout < p.dropoutFraction) {
    ping.status = PingStatus::Dropout;
    return ping;
  }
  if (uFalse < p.falseReturnFraction) {
    // Given uFalse < f, uFalse / f is uniform in [0, 1): the false range is uniform in (0, max].
    ping.status = PingStatus::False;
    ping.slantRangeM = p.maxRangeM * (1.0 - uFalse / p.falseReturnFraction);
    return ping;
  }
  if (!g) {
    ping.status = PingStatus::OutOfRange;
    return ping;
  }
  if (p.specular && g->incidenceRad > 0.5 * p.coneFullAngleRad) {
    ping.status = PingStatus::Specular;
    return ping;
  }
  ping.status = PingStatus::Valid;
  ping.slantRangeM = std::max(0.0, g->rangeM + p.rangeNoiseM * noise);
  return ping;
}

double bottomDepthFromRange(double vehicleDepthM, double slantRangeM, double pitchRad) {
  return vehicleDepthM + slantRangeM * std::cos(pitchRad);
}

MovingWindow::MovingWindow(std::size_t window) : buf_(window, 0.0) {
  if (window == 0) throw UsageError("the moving-window filter needs a window of at least one sample");
}

void MovingWindow::add(double value) {
  if (!std::isfinite(value)) return;
  if (count_ == buf_.size()) {
    sum_ -= buf_[next_];
  } else {
    ++count_;
  }
  buf_[next_] = value;
  sum_ += value;
  next_ = (next_ + 1) % buf_.size();
  // Once per turn of the ring, sum afresh so rounding cannot build up over a long mission.
  if (next_ == 0) {
    double s = 0;
    for (std::size_t i = 0; i < count_; ++i) s += buf_[i];
    sum_ = s;
  }
}

double MovingWindow::mean() const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return sum_ / static_cast<double>(count_);
}

void MovingWindow::clear() {
  next_ = 0;
  count_ = 0;
  sum_ = 0;
}

}  // namespace afm::sim
