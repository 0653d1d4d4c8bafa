#include "afm/sim/Altimeter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/Random.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::sim {
namespace {

using terrain::Ned;
using terrain::TerrainHint;
using terrain::Tin;
using terrain::TinTerrain;
using terrain::Vertex;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHalf = 10 * kDeg;  // half angle of the default 20° cone

std::vector<double> steps(double lo, double hi, double step) {
  std::vector<double> v;
  for (double x = lo; x <= hi + 1e-9; x += step) v.push_back(x);
  return v;
}

//! A TIN over the rectilinear grid norths × easts with depth(north, east) at the vertices.
//! Delaunay keeps each triangle inside one grid cell, so a depth that is planar between
//! consecutive rows and columns is reproduced exactly.
Tin gridTin(const std::vector<double>& norths, const std::vector<double>& easts,
            const std::function<double(double, double)>& depth) {
  std::vector<Vertex> pts;
  for (double n : norths) {
    for (double e : easts) pts.push_back({n, e, depth(n, e)});
  }
  return terrain::triangulate(pts, terrain::DuplicateRule::First);
}

TinTerrain flat(double depthM) {
  return TinTerrain(gridTin(steps(-100, 100, 10), steps(-100, 100, 10), [=](double, double) { return depthM; }));
}

//! The plane depth = d0 + gN·north + gE·east over [-100, 100]², vertices `spacing` apart.
TinTerrain plane(double d0, double gN, double gE, double spacing = 10) {
  return TinTerrain(gridTin(steps(-100, 100, spacing), steps(-100, 100, spacing),
                            [=](double n, double e) { return d0 + gN * n + gE * e; }));
}

//! A Terrain that forwards to another. Not a TinTerrain, so beamGeometry
//! cannot take its analytic shortcut and always casts its rays.
class Forwarding final : public terrain::Terrain {
 public:
  explicit Forwarding(const terrain::Terrain& t) : t_(t) {}
  [[nodiscard]] std::optional<double> depthAt(double n, double e, TerrainHint& h) const override {
    return t_.depthAt(n, e, h);
  }
  [[nodiscard]] std::optional<terrain::BottomSample> sampleAt(double n, double e, TerrainHint& h) const override {
    return t_.sampleAt(n, e, h);
  }
  [[nodiscard]] std::optional<terrain::RayHit> intersectRay(const Ned& o, const Ned& d, double maxRangeM,
                                                            TerrainHint& h) const override {
    return t_.intersectRay(o, d, maxRangeM, h);
  }

 private:
  const terrain::Terrain& t_;
};

//! Noise-free parameters with a cone of exactly 20° (the default, 0.349066 rad, is 20° to
//! six decimals, which would show at the 1e-9 m the geometry tests ask for).
AltimeterParams exact(bool specular = true) {
  AltimeterParams p;
  p.coneFullAngleRad = 2 * kHalf;
  p.specular = specular;
  return p;
}

// The vehicle sits off the grid lines, so no ray starts on an edge or a vertex.
const Ned kOrigin{0.3, 0.7, 2.0};

TEST(Altimeter, BeamAxisIsTheBodyDownAxis) {
  const Ned level = beamAxis(1.234, 0.0);
  EXPECT_DOUBLE_EQ(level.north, 0.0);
  EXPECT_DOUBLE_EQ(level.east, 0.0);
  EXPECT_DOUBLE_EQ(level.down, 1.0);
  // Nose up by 30° heading east: the belly (and the beam) turn forward, to the east.
  const Ned a = beamAxis(90 * kDeg, 30 * kDeg);
  EXPECT_NEAR(a.north, 0.0, 1e-15);
  EXPECT_NEAR(a.east, 0.5, 1e-15);
  EXPECT_NEAR(a.down, std::cos(30 * kDeg), 1e-15);
  const Ned b = beamAxis(-2.0, -0.4);
  EXPECT_NEAR(b.north * b.north + b.east * b.east + b.down * b.down, 1.0, 1e-15);
}

TEST(Altimeter, LevelOverAFlatBottomMeasuresTheAltitude) {
  const TinTerrain t = flat(10);
  TerrainHint hint;
  const auto g = beamGeometry(t, kOrigin, beamAxis(0.3, 0.0), exact(), hint);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->rangeM, 8.0, 1e-12);
  EXPECT_NEAR(g->incidenceRad, 0.0, 1e-12);
  EXPECT_NEAR(g->point.north, kOrigin.north, 1e-12);
  EXPECT_NEAR(g->point.east, kOrigin.east, 1e-12);
  EXPECT_NEAR(g->point.down, 10.0, 1e-12);
  RandomStream rng(1);
  const Ping ping = simulatePing(t, kOrigin, 0.3, 0.0, exact(), rng, hint);
  EXPECT_EQ(ping.status, PingStatus::Valid);
  EXPECT_TRUE(ping.hasRange());
  EXPECT_NEAR(ping.slantRangeM, 8.0, 1e-12);
  EXPECT_NEAR(ping.trueRangeM, 8.0, 1e-12);
}

TEST(Altimeter, PitchInsideTheHalfAngleStillSeesTheFootOfThePerpendicular) {
  // The axis is 5° off the vertical: the vertical, inside the 10° half angle, is the
  // shortest way to the bottom, so the range is still the altitude, not 8/cos 5°.
  const TinTerrain t = flat(10);
  for (double heading : {0.0, 1.0, -2.5}) {
    for (double pitch : {5 * kDeg, -5 * kDeg}) {
      TerrainHint hint;
      const auto g = beamGeometry(t, kOrigin, beamAxis(heading, pitch), exact(), hint);
      ASSERT_TRUE(g.has_value());
      EXPECT_NEAR(g->rangeM, 8.0, 1e-12);
      EXPECT_NEAR(g->incidenceRad, 5 * kDeg, 1e-12);
      EXPECT_NEAR(g->point.north, kOrigin.north, 1e-12);
      EXPECT_NEAR(g->point.east, kOrigin.east, 1e-12);
      RandomStream rng(2);
      EXPECT_EQ(simulatePing(t, kOrigin, heading, pitch, exact(), rng, hint).status, PingStatus::Valid);
    }
  }
}

TEST(Altimeter, PitchBeyondTheHalfAngleLosesTheEchoOrSeesTheConeEdge) {
  const TinTerrain t = flat(10);
  const double pitch = 15 * kDeg;
  TerrainHint hint;
  RandomStream rng(3);
  // Specular: the flat bottom's normal is 15° from the beam, outside the 10° half angle.
  const Ping lost = simulatePing(t, kOrigin, 0.7, pitch, exact(true), rng, hint);
  EXPECT_EQ(lost.status, PingStatus::Specular);
  EXPECT_FALSE(lost.hasRange());
  // Without specular loss the nearest in-cone point lies on the cone's edge nearest the
  // vertical, 15° − 10° = 5° off it: range 8 / cos 5°.
  const Ping seen = simulatePing(t, kOrigin, 0.7, pitch, exact(false), rng, hint);
  EXPECT_EQ(seen.status, PingStatus::Valid);
  EXPECT_NEAR(seen.slantRangeM, 8.0 / std::cos(5 * kDeg), 1e-9);
  const auto g = beamGeometry(t, kOrigin, beamAxis(0.7, pitch), exact(false), hint);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->incidenceRad, 15 * kDeg, 1e-12);
  EXPECT_NEAR(g->point.down, 10.0, 1e-12);
  // The edge point lies 8·tan 5° from the vehicle, forward along the heading.
  EXPECT_NEAR(g->point.north - kOrigin.north, 8.0 * std::tan(5 * kDeg) * std::cos(0.7), 1e-9);
  EXPECT_NEAR(g->point.east - kOrigin.east, 8.0 * std::tan(5 * kDeg) * std::sin(0.7), 1e-9);
  // The axis itself would have measured 8 / cos 15°.
  EXPECT_LT(g->rangeM, 8.0 / std::cos(15 * kDeg));
}

TEST(Altimeter, AGentleSlopeGivesThePerpendicularDistance) {
  // depth = 10 + tan 6°·north, vehicle level at depth 2 over north 0.3: the vertical
  // distance h = 8 + tan 6°·0.3, the perpendicular one h·cos 6°. The normal is 6° off the
  // vertical, inside the cone, so the foot of the perpendicular is the nearest point.
  const double beta = 6 * kDeg;
  const TinTerrain t = plane(10, std::tan(beta), 0);
  const double h = 10 + std::tan(beta) * kOrigin.north - kOrigin.down;
  TerrainHint hint;
  const auto g = beamGeometry(t, kOrigin, beamAxis(0, 0), exact(), hint);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->rangeM, h * std::cos(beta), 1e-9);
  EXPECT_NEAR(g->incidenceRad, beta, 1e-12);
  // The foot lies up-slope (south) of the vehicle, h·cos β·sin β away.
  EXPECT_NEAR(g->point.north, kOrigin.north - h * std::cos(beta) * std::sin(beta), 1e-9);
  RandomStream rng(4);
  EXPECT_EQ(simulatePing(t, kOrigin, 0, 0, exact(), rng, hint).status, PingStatus::Valid);
}

TEST(Altimeter, ASteepSlopeIsSpecularOrSeenOnTheConeEdge) {
  // depth = 10 + tan β·north with β = 20°, vehicle level. The normal is 20° off the
  // vertical, outside the 10° half angle: specular loss. Without it, the nearest in-cone
  // point lies on the edge ray tilted α = 10° up-slope (south), u = (−sin α, 0, cos α).
  // Along u the ray is r·cos α below the vehicle and the bottom rises by tan β·r·sin α, so
  //   r·cos α = h − tan β·r·sin α  ⇒  r = h / (cos α + tan β·sin α) = h·cos β / cos(β − α),
  // the perpendicular distance h·cos β divided by the cosine of the normal's angle to u.
  const double beta = 20 * kDeg;
  const TinTerrain t = plane(10, std::tan(beta), 0);
  const double h = 10 + std::tan(beta) * kOrigin.north - kOrigin.down;
  const double expected = h * std::cos(beta) / std::cos(beta - kHalf);
  TerrainHint hint;
  RandomStream rng(5);
  EXPECT_EQ(simulatePing(t, kOrigin, 0, 0, exact(true), rng, hint).status, PingStatus::Specular);
  const Ping seen = simulatePing(t, kOrigin, 0, 0, exact(false), rng, hint);
  EXPECT_EQ(seen.status, PingStatus::Valid);
  EXPECT_NEAR(seen.slantRangeM, expected, 1e-9);
  const auto g = beamGeometry(t, kOrigin, beamAxis(0, 0), exact(false), hint);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->rangeM, expected, 1e-9);
  EXPECT_NEAR(g->incidenceRad, beta, 1e-12);
  EXPECT_NEAR(g->point.north, kOrigin.north - expected * std::sin(kHalf), 1e-9);
  EXPECT_NEAR(g->point.east, kOrigin.east, 1e-9);
  EXPECT_NEAR(g->point.down, kOrigin.down + expected * std::cos(kHalf), 1e-9);
}

TEST(Altimeter, AnyPlaneAndAttitudeGiveTheAnalyticNearestInConeDistance) {
  // For the plane depth = d0 + gN·north + gE·east, the up normal is n = (gN, gE, −1)/|·|
  // and the perpendicular distance d = h·cos β (h the vertical distance, tan β = |g|).
  // With φ the angle between −axis and n: the nearest in-cone distance is d when φ ≤ α
  // (the foot is inside the cone), else d / cos(φ − α) (the edge ray nearest to −n).
  // Each plane is tried on a 10 m grid with the vehicle 0.76 m from a vertex (the cone's
  // shadow spans several triangles: rays are cast) and on a 100 m grid with the vehicle
  // 17.7 m from any edge (the shadow fits in it: the analytic shortcut), both also
  // through a plain Terrain that always casts rays.
  RandomStream rng(6);
  for (int i = 0; i < 40; ++i) {
    const double slope = rng.uniform(0, 35 * kDeg);
    const double azimuth = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double gN = std::tan(slope) * std::cos(azimuth);
    const double gE = std::tan(slope) * std::sin(azimuth);
    const double d0 = rng.uniform(6, 20);
    const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double pitch = rng.uniform(-25 * kDeg, 25 * kDeg);
    const Ned a = beamAxis(heading, pitch);
    const double len = std::sqrt(1 + gN * gN + gE * gE);
    const Ned n{gN / len, gE / len, -1 / len};
    const double phi = std::acos(-(a.north * n.north + a.east * n.east + a.down * n.down));
    for (const auto& [spacing, at] : {std::pair{10.0, kOrigin}, std::pair{100.0, Ned{25.0, 50.0, 2.0}}}) {
      // The plane passes d0 below the vehicle's position.
      const double c0 = d0 - gN * at.north - gE * at.east;
      const TinTerrain tin = plane(c0, gN, gE, spacing);
      const Forwarding plain(tin);
      const double h = d0 - at.down;
      const double d = h / len;
      const double expected = phi <= kHalf ? d : d / std::cos(phi - kHalf);
      for (const terrain::Terrain* t :
           {static_cast<const terrain::Terrain*>(&tin), static_cast<const terrain::Terrain*>(&plain)}) {
        TerrainHint hint;
        const auto g = beamGeometry(*t, at, a, exact(false), hint);
        ASSERT_TRUE(g.has_value()) << i;
        EXPECT_NEAR(g->rangeM, expected, 1e-9 * expected) << i << " slope " << slope / kDeg << " phi " << phi / kDeg;
        EXPECT_NEAR(g->incidenceRad, phi, 1e-9) << i;
        // The point is on the bottom and at the reported range.
        EXPECT_NEAR(g->point.down, c0 + gN * g->point.north + gE * g->point.east, 1e-9) << i;
        EXPECT_NEAR(std::hypot(g->point.north - at.north, g->point.east - at.east, g->point.down - at.down), g->rangeM,
                    1e-9)
            << i;
      }
    }
  }
}

TEST(Altimeter, TheAnalyticShortcutAgreesWithCastingRaysOverARoughBottom) {
  // A rough bottom on a jittered 8 m grid: wherever the cone's shadow fits in one triangle
  // the TinTerrain answer is analytic, elsewhere it casts rays; a plain Terrain always casts.
  RandomStream jitter(16);
  std::vector<Vertex> pts;
  for (double n = -64; n <= 64; n += 8) {
    for (double e = -64; e <= 64; e += 8) {
      const bool border = std::abs(n) == 64 || std::abs(e) == 64;
      const double nn = border ? n : n + jitter.uniform(-2.4, 2.4);
      const double ee = border ? e : e + jitter.uniform(-2.4, 2.4);
      pts.push_back({nn, ee, 8 + 2 * std::sin(nn / 7) * std::cos(ee / 5) + 0.4 * std::sin(nn / 1.3 + ee / 2.1)});
    }
  }
  const TinTerrain tin(terrain::triangulate(pts, terrain::DuplicateRule::First));
  const Forwarding plain(tin);
  RandomStream rng(17);
  for (int i = 0; i < 1000; ++i) {
    const Ned at{rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(1, 4)};
    const Ned a = beamAxis(rng.uniform(-3, 3), rng.uniform(-15 * kDeg, 15 * kDeg));
    TerrainHint h1, h2;
    const auto fast = beamGeometry(tin, at, a, exact(false), h1);
    const auto slow = beamGeometry(plain, at, a, exact(false), h2);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << i;
    ASSERT_TRUE(fast.has_value()) << i;
    EXPECT_NEAR(fast->rangeM, slow->rangeM, 1e-9) << i;
    EXPECT_NEAR(fast->incidenceRad, slow->incidenceRad, 1e-9) << i;
    // Never farther than the axis itself.
    TerrainHint h3;
    const auto axisHit = tin.intersectRay(at, a, 40, h3);
    ASSERT_TRUE(axisHit.has_value());
    EXPECT_LE(fast->rangeM, axisHit->range + 1e-12);
  }
}

TEST(Altimeter, AWallInsideTheConeIsSeenThoughTheAxisMissesIt) {
  // A flat bottom at 10 m and, 0.5 m from the vehicle towards north, east, south or west, a
  // wall rising 3 m per metre to a ledge at 3 m. The axis meets the flat bottom at 8 m (its
  // plane says nothing of the wall), but the cone's edge on the wall's side, 10° off the
  // vertical, meets the wall first: with s = r·sin α the distance out towards the wall,
  //   r·cos α = 10 − 2 − 3·(s − 0.5)  ⇒  r = (8 + 3·0.5) / (cos α + 3·sin α) ≈ 6.31 m.
  // The wall's normal is atan 3 ≈ 71.6° from the vertical, so that edge ray (towards −n) is
  // also the wall's nearest in-cone point.
  const double top = 0.5 + 7.0 / 3.0;
  const double expected = (8 + 3 * 0.5) / (std::cos(kHalf) + 3 * std::sin(kHalf));
  for (const auto& [dn, de] : {std::pair{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}}) {
    std::vector<double> norths = steps(-100, 100, 10);
    std::vector<double> easts = steps(-100, 100, 10);
    for (double off : {0.5, 1.0, 2.0, top}) {
      for (double sign : {-1.0, 1.0}) {
        norths.push_back(kOrigin.north + sign * off);
        easts.push_back(kOrigin.east + sign * off);
      }
    }
    const TinTerrain t(gridTin(norths, easts, [&, dn = dn, de = de](double n, double e) {
      const double out = (n - kOrigin.north) * dn + (e - kOrigin.east) * de;
      if (out <= 0.5) return 10.0;
      if (out >= top) return 3.0;
      return 10.0 - 3.0 * (out - 0.5);
    }));
    TerrainHint hint;
    const auto g = beamGeometry(t, kOrigin, beamAxis(0, 0), exact(false), hint);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR(g->rangeM, expected, 1e-9) << dn << ", " << de;
    EXPECT_LT(g->rangeM, 8.0);
    EXPECT_NEAR(g->incidenceRad, std::atan(3.0), 1e-9);
    EXPECT_NEAR(g->point.north, kOrigin.north + dn * expected * std::sin(kHalf), 1e-9);
    EXPECT_NEAR(g->point.east, kOrigin.east + de * expected * std::sin(kHalf), 1e-9);
    // With specular loss on, the wall (the nearest return) faces away from the transducer.
    RandomStream rng(7);
    EXPECT_EQ(simulatePing(t, kOrigin, 0, 0, exact(true), rng, hint).status, PingStatus::Specular);
  }
}

TEST(Altimeter, BeyondMaximumRangeOrOffTheTerrainIsOutOfRange) {
  RandomStream rng(8);
  {
    // 58 m below, and the cone's edge 58 / cos 10° away: beyond 40 m.
    const TinTerrain deep = flat(60);
    TerrainHint hint;
    EXPECT_FALSE(beamGeometry(deep, kOrigin, beamAxis(0, 0), exact(), hint).has_value());
    const Ping ping = simulatePing(deep, kOrigin, 0, 0, exact(), rng, hint);
    EXPECT_EQ(ping.status, PingStatus::OutOfRange);
    EXPECT_FALSE(ping.hasRange());
    EXPECT_EQ(ping.trueRangeM, 0.0);
    // Within a longer range it is seen.
    AltimeterParams longer = exact();
    longer.maxRangeM = 60;
    const auto g = beamGeometry(deep, kOrigin, beamAxis(0, 0), longer, hint);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR(g->rangeM, 58.0, 1e-9);
  }
  {
    // Pitched 5° with the bottom 39.9 m below: the axis (40.05 m) is out of range, but the
    // vertical, inside the cone, is not: the foot of the perpendicular of a level bottom.
    const TinTerrain t = flat(41.9);
    TerrainHint hint;
    const auto g = beamGeometry(t, kOrigin, beamAxis(1.0, 5 * kDeg), exact(), hint);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR(g->rangeM, 39.9, 1e-9);
    EXPECT_NEAR(g->incidenceRad, 5 * kDeg, 1e-12);
  }
  {
    // Pitched 15° with the bottom 39.5 m below: the axis (40.9 m) is out of range, but the
    // cone edge nearest the vertical (5° off it, 39.65 m) is not.
    const TinTerrain t = flat(41.5);
    TerrainHint hint;
    const auto g = beamGeometry(t, kOrigin, beamAxis(0, 15 * kDeg), exact(false), hint);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR(g->rangeM, 39.5 / std::cos(5 * kDeg), 1e-9);
  }
  const TinTerrain t = flat(10);
  for (const Ned& outside : {Ned{150, 0, 2}, Ned{0, -100.5, 2}, Ned{-300, 300, 2}}) {
    TerrainHint hint;
    EXPECT_FALSE(beamGeometry(t, outside, beamAxis(0, 0), exact(), hint).has_value());
    EXPECT_EQ(simulatePing(t, outside, 0, 0, exact(), rng, hint).status, PingStatus::OutOfRange);
  }
  // Over a masked triangle.
  Tin masked = gridTin(steps(-100, 100, 10), steps(-100, 100, 10), [](double, double) { return 10.0; });
  for (auto& m : masked.mask) m = terrain::kMaskExcluded;
  const TinTerrain land(std::move(masked));
  TerrainHint hint;
  EXPECT_FALSE(beamGeometry(land, kOrigin, beamAxis(0, 0), exact(), hint).has_value());
  EXPECT_EQ(simulatePing(land, kOrigin, 0, 0, exact(), rng, hint).status, PingStatus::OutOfRange);
}

struct Counts {
  int valid = 0, falseReturns = 0, outOfRange = 0, specular = 0, dropout = 0;
  double falseSum = 0, falseMin = 1e300, falseMax = -1e300;
};

Counts run(const terrain::Terrain& t, const AltimeterParams& p, std::uint64_t seed, int pings) {
  Counts c;
  RandomStream rng(seed);
  TerrainHint hint;
  for (int i = 0; i < pings; ++i) {
    const Ping ping = simulatePing(t, kOrigin, 0, 0, p, rng, hint);
    switch (ping.status) {
      case PingStatus::Valid:
        ++c.valid;
        break;
      case PingStatus::False:
        ++c.falseReturns;
        c.falseSum += ping.slantRangeM;
        c.falseMin = std::min(c.falseMin, ping.slantRangeM);
        c.falseMax = std::max(c.falseMax, ping.slantRangeM);
        break;
      case PingStatus::OutOfRange:
        ++c.outOfRange;
        break;
      case PingStatus::Specular:
        ++c.specular;
        break;
      case PingStatus::Dropout:
        ++c.dropout;
        break;
    }
  }
  return c;
}

constexpr int kPings = 20000;

TEST(Altimeter, DropoutsOccurAtTheGivenRate) {
  const TinTerrain t = flat(10);
  AltimeterParams p = exact();
  p.dropoutFraction = 0.3;
  const Counts c = run(t, p, 9, kPings);
  EXPECT_NEAR(c.dropout / double(kPings), 0.3, 0.01);
  EXPECT_EQ(c.dropout + c.valid, kPings);
}

TEST(Altimeter, FalseReturnsOccurAtTheGivenRateWithUniformRanges) {
  const TinTerrain t = flat(10);
  AltimeterParams p = exact();
  p.falseReturnFraction = 0.2;
  const Counts c = run(t, p, 10, kPings);
  EXPECT_NEAR(c.falseReturns / double(kPings), 0.2, 0.01);
  EXPECT_EQ(c.falseReturns + c.valid, kPings);
  // Uniform in (0, 40]: mean 20 (standard error 40/√12/√4000 ≈ 0.18).
  EXPECT_NEAR(c.falseSum / c.falseReturns, 20.0, 0.6);
  EXPECT_GT(c.falseMin, 0.0);
  EXPECT_LT(c.falseMin, 0.1);
  EXPECT_LE(c.falseMax, 40.0);
  EXPECT_GT(c.falseMax, 39.9);
  // A false return comes from the water column: it answers even where the bottom is out of range.
  const TinTerrain deep = flat(100);
  const Counts d = run(deep, p, 11, kPings);
  EXPECT_NEAR(d.falseReturns / double(kPings), 0.2, 0.01);
  EXPECT_EQ(d.falseReturns + d.outOfRange, kPings);
  // Dropouts come first: of the pings that are not dropped, the false-return share is kept.
  p.dropoutFraction = 0.3;
  const Counts both = run(t, p, 12, kPings);
  EXPECT_NEAR(both.dropout / double(kPings), 0.3, 0.01);
  EXPECT_NEAR(both.falseReturns / double(kPings), 0.7 * 0.2, 0.01);
}

TEST(Altimeter, RangeNoiseHasTheGivenStandardDeviation) {
  const TinTerrain t = flat(10);
  AltimeterParams p = exact();
  p.rangeNoiseM = 0.1;
  RandomStream rng(13);
  TerrainHint hint;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kPings; ++i) {
    const Ping ping = simulatePing(t, kOrigin, 0, 0, p, rng, hint);
    ASSERT_EQ(ping.status, PingStatus::Valid);
    EXPECT_NEAR(ping.trueRangeM, 8.0, 1e-12);
    sum += ping.slantRangeM;
    sum2 += ping.slantRangeM * ping.slantRangeM;
  }
  const double mean = sum / kPings;
  const double sigma = std::sqrt((sum2 - kPings * mean * mean) / (kPings - 1));
  EXPECT_NEAR(mean, 8.0, 0.003);  // standard error 0.1/√20000 ≈ 0.0007
  EXPECT_NEAR(sigma, 0.1, 0.003);
}

TEST(Altimeter, NoisyRangesAreNeverNegative) {
  // 5 cm above the bottom with 1 m of noise: about half the draws would go negative.
  const TinTerrain t = flat(2.05);
  AltimeterParams p = exact();
  p.rangeNoiseM = 1.0;
  RandomStream rng(14);
  TerrainHint hint;
  int zeros = 0;
  for (int i = 0; i < 2000; ++i) {
    const Ping ping = simulatePing(t, kOrigin, 0, 0, p, rng, hint);
    ASSERT_EQ(ping.status, PingStatus::Valid);
    ASSERT_GE(ping.slantRangeM, 0.0);
    zeros += ping.slantRangeM == 0.0 ? 1 : 0;
  }
  EXPECT_GT(zeros, 800);
  EXPECT_LT(zeros, 1200);
}

TEST(Altimeter, TheSameSeedGivesTheSamePingsAndEachPingDrawsThreeTimes) {
  const TinTerrain t = plane(10, 0.3, -0.2);  // 19.8° slope: specular at some attitudes
  AltimeterParams p;
  p.rangeNoiseM = 0.05;
  p.dropoutFraction = 0.1;
  p.falseReturnFraction = 0.05;
  auto track = [&](std::uint64_t seed, std::vector<Ping>& out) {
    RandomStream rng(seed);
    TerrainHint hint;
    for (int i = 0; i < 500; ++i) {
      // Along a track that leaves the terrain after 400 pings, pitching back and forth.
      const Ned at{-80 + 0.5 * i, 3.0, 1.0};
      out.push_back(simulatePing(t, at, 0.0, 20 * kDeg * std::sin(0.05 * i), p, rng, hint));
    }
    return rng;
  };
  std::vector<Ping> a, b, c;
  RandomStream ra = track(99, a);
  RandomStream rb = track(99, b);
  (void)track(100, c);
  int differ = 0, specular = 0, outside = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].slantRangeM, b[i].slantRangeM);
    EXPECT_EQ(a[i].trueRangeM, b[i].trueRangeM);
    differ += a[i].status != c[i].status || a[i].slantRangeM != c[i].slantRangeM ? 1 : 0;
    specular += a[i].status == PingStatus::Specular ? 1 : 0;
    outside += a[i].status == PingStatus::OutOfRange ? 1 : 0;
  }
  EXPECT_GT(differ, 100);
  EXPECT_GT(specular, 10);
  EXPECT_GT(outside, 50);
  // Whatever the outcome, every ping drew uniform, uniform, normal: the stream ends where
  // 500 such triples end.
  RandomStream reference(99);
  for (int i = 0; i < 500; ++i) {
    (void)reference.uniform();
    (void)reference.uniform();
    (void)reference.normal();
  }
  const std::uint64_t after = reference.next();
  EXPECT_EQ(ra.next(), after);
  EXPECT_EQ(rb.next(), after);
  // Also without noise or losses: the draws do not depend on the parameters either.
  p = AltimeterParams{};
  std::vector<Ping> quiet;
  RandomStream rq = track(99, quiet);
  EXPECT_EQ(rq.next(), after);
  // With the same draws, a source switched on changes only its own outcomes: the noise of
  // each valid ping is the same whether or not dropouts are simulated.
  p.rangeNoiseM = 0.05;
  std::vector<Ping> noisy, noisyWithDropouts;
  (void)track(99, noisy);
  p.dropoutFraction = 0.3;
  (void)track(99, noisyWithDropouts);
  int kept = 0;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    if (noisyWithDropouts[i].status == PingStatus::Dropout) continue;
    ++kept;
    EXPECT_EQ(noisyWithDropouts[i].status, noisy[i].status) << i;
    EXPECT_EQ(noisyWithDropouts[i].slantRangeM, noisy[i].slantRangeM) << i;
  }
  EXPECT_GT(kept, 250);
}

TEST(Altimeter, AHintCarriedAlongATrackChangesNothing) {
  const TinTerrain t = plane(12, 0.05, 0.15);
  TerrainHint carried;
  for (int i = 0; i < 300; ++i) {
    const Ned at{-60 + 0.4 * i, -20 + 0.3 * i, 2.0};
    const Ned axis = beamAxis(0.6, 8 * kDeg * std::cos(0.1 * i));
    TerrainHint fresh;
    const auto g1 = beamGeometry(t, at, axis, exact(false), carried);
    const auto g2 = beamGeometry(t, at, axis, exact(false), fresh);
    ASSERT_TRUE(g1.has_value() && g2.has_value()) << i;
    EXPECT_NEAR(g1->rangeM, g2->rangeM, 1e-12) << i;
    EXPECT_NEAR(g1->incidenceRad, g2->incidenceRad, 1e-12) << i;
  }
}

TEST(Altimeter, BottomDepthAddsTheVerticalPartOfTheRange) {
  EXPECT_DOUBLE_EQ(bottomDepthFromRange(2.0, 8.0, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(bottomDepthFromRange(1.5, 4.0, std::numbers::pi / 3), 1.5 + 4.0 * std::cos(std::numbers::pi / 3));
  EXPECT_DOUBLE_EQ(bottomDepthFromRange(3.0, 10.0, -0.2), 3.0 + 10.0 * std::cos(0.2));
  // The axis range of a vehicle pitched by 8° over a flat bottom 8 m below gives it back.
  EXPECT_NEAR(bottomDepthFromRange(2.0, 8.0 / std::cos(8 * kDeg), 8 * kDeg), 10.0, 1e-12);
}

TEST(MovingWindow, AveragesTheLastSamplesAndPartialWindows) {
  MovingWindow w(3);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(w.size(), 0U);
  EXPECT_TRUE(std::isnan(w.mean()));
  w.add(1);
  EXPECT_FALSE(w.empty());
  EXPECT_DOUBLE_EQ(w.mean(), 1.0);
  w.add(2);
  EXPECT_DOUBLE_EQ(w.mean(), 1.5);
  w.add(6);
  EXPECT_EQ(w.size(), 3U);
  EXPECT_DOUBLE_EQ(w.mean(), 3.0);
  w.add(10);  // 1 leaves
  EXPECT_EQ(w.size(), 3U);
  EXPECT_DOUBLE_EQ(w.mean(), 6.0);
  w.add(-4);  // 2 leaves
  EXPECT_DOUBLE_EQ(w.mean(), 4.0);
  w.add(std::nan(""));  // not a sample
  EXPECT_DOUBLE_EQ(w.mean(), 4.0);
  w.clear();
  EXPECT_TRUE(w.empty());
  EXPECT_TRUE(std::isnan(w.mean()));
  w.add(7);
  EXPECT_DOUBLE_EQ(w.mean(), 7.0);
  w.add(9);
  EXPECT_DOUBLE_EQ(w.mean(), 8.0);

  MovingWindow one(1);
  one.add(5);
  one.add(-2);
  EXPECT_DOUBLE_EQ(one.mean(), -2.0);
  EXPECT_THROW(MovingWindow(0), UsageError);
}

TEST(MovingWindow, StaysExactOverALongRun) {
  // Large and small values through a window of 5: a running sum alone would drift.
  MovingWindow w(5);
  RandomStream rng(15);
  std::vector<double> all;
  for (int i = 0; i < 100003; ++i) {
    const double v = (i % 7 == 0 ? 1e6 : 1.0) * rng.uniform(0, 10);
    all.push_back(v);
    w.add(v);
  }
  double s = 0;
  for (std::size_t i = all.size() - 5; i < all.size(); ++i) s += all[i];
  EXPECT_NEAR(w.mean(), s / 5, 1e-6);
}

TEST(Altimeter, StatusNames) {
  EXPECT_STREQ(toString(PingStatus::Valid), "valid");
  EXPECT_STREQ(toString(PingStatus::False), "false_return");
  EXPECT_STREQ(toString(PingStatus::OutOfRange), "out_of_range");
  EXPECT_STREQ(toString(PingStatus::Specular), "specular");
  EXPECT_STREQ(toString(PingStatus::Dropout), "dropout");
}

}  // namespace
}  // namespace afm::sim
