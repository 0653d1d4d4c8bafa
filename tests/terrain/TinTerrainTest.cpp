#include "afm/terrain/Terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "TerrainTestData.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Random.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {
namespace {

using test::jitteredGrid;

// The tilted plane depth = a + b*north + c*east over [0, 100] x [0, 150].
constexpr double kA = 20.0, kB = 0.05, kC = -0.12;
constexpr double kNorthMax = 100.0, kEastMax = 150.0;
double plane(double n, double e) {
  return kA + kB * n + kC * e;
}

Tin planeTin() {
  return triangulate(jitteredGrid(0, kNorthMax, 0, kEastMax, 5, 0.35, 101, plane), DuplicateRule::Shoalest);
}

// The cone depth = k*r about (0, 0) over [-20, 20]^2, its apex a vertex.
constexpr double kK = 0.75;
double cone(double n, double e) {
  return kK * std::hypot(n, e);
}

Tin coneTin() {
  auto pts = jitteredGrid(-20, 20, -20, 20, 1.0, 0.3, 202, cone);
  pts.push_back({0.0, 0.0, 0.0});
  return triangulate(pts, DuplicateRule::Shoalest);
}

Ned upNormal(double b, double c) {
  const double len = std::sqrt(1.0 + b * b + c * c);
  return {b / len, c / len, -1.0 / len};
}

TEST(TinTerrain, DepthOnATiltedPlaneEqualsThePlaneEverywhereInside) {
  const TinTerrain terrain(planeTin());
  RandomStream rng(1);
  TerrainHint hint;
  for (int i = 0; i < 5000; ++i) {
    const double n = rng.uniform(0.0, kNorthMax);
    const double e = rng.uniform(0.0, kEastMax);
    const auto d = terrain.depthAt(n, e, hint);
    ASSERT_TRUE(d.has_value()) << n << ", " << e;
    ASSERT_NEAR(*d, plane(n, e), 1e-9) << n << ", " << e;
  }
  // The corners and the border of the hull are inside too.
  for (auto [n, e] : {std::pair{0.0, 0.0},
                      {kNorthMax, 0.0},
                      {0.0, kEastMax},
                      {kNorthMax, kEastMax},
                      {0.0, 77.7},
                      {kNorthMax, 33.3},
                      {44.4, 0.0},
                      {55.5, kEastMax}}) {
    TerrainHint fresh;
    const auto d = terrain.depthAt(n, e, fresh);
    ASSERT_TRUE(d.has_value()) << n << ", " << e;
    EXPECT_NEAR(*d, plane(n, e), 1e-9) << n << ", " << e;
  }
}

TEST(TinTerrain, NormalAndSlopeOfATiltedPlaneAreTheAnalyticOnes) {
  const TinTerrain terrain(planeTin());
  const Ned expected = upNormal(kB, kC);
  const double slope = std::atan(std::hypot(kB, kC));
  RandomStream rng(2);
  TerrainHint hint;
  for (int i = 0; i < 2000; ++i) {
    const double n = rng.uniform(0.0, kNorthMax);
    const double e = rng.uniform(0.0, kEastMax);
    const auto s = terrain.sampleAt(n, e, hint);
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(s->depth, plane(n, e), 1e-9);
    EXPECT_NEAR(s->normal.north, expected.north, 1e-9);
    EXPECT_NEAR(s->normal.east, expected.east, 1e-9);
    EXPECT_NEAR(s->normal.down, expected.down, 1e-9);
    EXPECT_LT(s->normal.down, 0.0);  // points up into the water
    EXPECT_NEAR(s->slopeRad, slope, 1e-9);
    EXPECT_GE(s->triangle, 0);
    EXPECT_EQ(s->triangle, hint.triangle);
  }
}

TEST(TinTerrain, AFlatBottomHasAVerticalNormalAndNoSlope) {
  const TinTerrain terrain(
      triangulate(jitteredGrid(0, 10, 0, 10, 1, 0.3, 5, [](double, double) { return 7.5; }), DuplicateRule::Shoalest));
  TerrainHint hint;
  const auto s = terrain.sampleAt(3.3, 6.6, hint);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->depth, 7.5);
  EXPECT_NEAR(s->normal.north, 0.0, 1e-15);
  EXPECT_NEAR(s->normal.east, 0.0, 1e-15);
  EXPECT_NEAR(s->normal.down, -1.0, 1e-15);
  EXPECT_NEAR(s->slopeRad, 0.0, 1e-7);
}

TEST(TinTerrain, DepthAtEveryVertexOfAConeIsTheVertexDepth) {
  const Tin tin = coneTin();
  const TinTerrain terrain(tin);
  TerrainHint hint;
  for (const auto& v : tin.vertices) {
    const auto d = terrain.depthAt(v.north, v.east, hint);
    ASSERT_TRUE(d.has_value()) << v.north << ", " << v.east;
    EXPECT_EQ(*d, v.depth) << v.north << ", " << v.east;
    TerrainHint fresh;
    EXPECT_EQ(terrain.depthAt(v.north, v.east, fresh), v.depth);
  }
  TerrainHint apex;
  EXPECT_EQ(terrain.depthAt(0.0, 0.0, apex), 0.0);
}

TEST(TinTerrain, DepthExactlyOnAnEdgeIsTheMeanOfItsEndsWhicheverTriangleIsTried) {
  const Tin tin = coneTin();
  const TinTerrain terrain(tin);
  TerrainHint along;  // carried from query to query, as along a track
  for (const auto& t : tin.triangles) {
    for (int i = 0; i < 3; ++i) {
      const auto& a = tin.vertices[static_cast<std::size_t>(t[i])];
      const auto& b = tin.vertices[static_cast<std::size_t>(t[(i + 1) % 3])];
      const double n = 0.5 * (a.north + b.north);
      const double e = 0.5 * (a.east + b.east);
      TerrainHint fresh;
      const auto d = terrain.depthAt(n, e, fresh);
      ASSERT_TRUE(d.has_value()) << n << ", " << e;
      EXPECT_NEAR(*d, 0.5 * (a.depth + b.depth), 1e-9) << n << ", " << e;
      const auto again = terrain.depthAt(n, e, along);
      ASSERT_TRUE(again.has_value());
      EXPECT_NEAR(*again, *d, 1e-9);
    }
  }
}

TEST(TinTerrain, DepthOnAConeIsALinearInterpolationOfItsTriangle) {
  const Tin tin = coneTin();
  const TinTerrain terrain(tin);
  RandomStream rng(3);
  TerrainHint hint;
  for (int i = 0; i < 5000; ++i) {
    const double n = rng.uniform(-20.0, 20.0);
    const double e = rng.uniform(-20.0, 20.0);
    const auto s = terrain.sampleAt(n, e, hint);
    ASSERT_TRUE(s.has_value());
    const auto& tri = tin.triangles[static_cast<std::size_t>(s->triangle)];
    const Vertex& a = tin.vertices[static_cast<std::size_t>(tri[0])];
    const Vertex& b = tin.vertices[static_cast<std::size_t>(tri[1])];
    const Vertex& c = tin.vertices[static_cast<std::size_t>(tri[2])];
    // The point lies in the triangle the sample names.
    EXPECT_GE(test::orient2(a.north, a.east, b.north, b.east, n, e), -1e-9);
    EXPECT_GE(test::orient2(b.north, b.east, c.north, c.east, n, e), -1e-9);
    EXPECT_GE(test::orient2(c.north, c.east, a.north, a.east, n, e), -1e-9);
    // The cone is convex, so a chord lies on or below it (deeper), by at most k times the
    // longest edge.
    const double edge =
        std::max({std::hypot(a.north - b.north, a.east - b.east), std::hypot(b.north - c.north, b.east - c.east),
                  std::hypot(c.north - a.north, c.east - a.east)});
    EXPECT_GE(s->depth, cone(n, e) - 1e-12);
    EXPECT_LE(s->depth, cone(n, e) + kK * edge);
    EXPECT_GE(s->depth, std::min({a.depth, b.depth, c.depth}) - 1e-12);
    EXPECT_LE(s->depth, std::max({a.depth, b.depth, c.depth}) + 1e-12);
  }
}

TEST(TinTerrain, OutsideTheHullThereIsNoData) {
  const TinTerrain terrain(planeTin());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (auto [n, e] : {std::pair{-0.001, 50.0},
                      {50.0, -0.001},
                      {kNorthMax + 0.001, 50.0},
                      {50.0, kEastMax + 0.001},
                      {-10.0, -10.0},
                      {500.0, 500.0},
                      {-1e9, 1e9},
                      {nan, 10.0},
                      {10.0, nan},
                      {inf, 10.0}}) {
    TerrainHint hint;
    EXPECT_FALSE(terrain.depthAt(n, e, hint).has_value()) << n << ", " << e;
    TerrainHint hint2;
    EXPECT_FALSE(terrain.sampleAt(n, e, hint2).has_value()) << n << ", " << e;
    TerrainHint hint3;
    EXPECT_EQ(terrain.locate(n, e, hint3), -1) << n << ", " << e;
    // Also when the hint comes from a query inside.
    TerrainHint inside;
    ASSERT_TRUE(terrain.depthAt(50.0, 75.0, inside).has_value());
    EXPECT_FALSE(terrain.depthAt(n, e, inside).has_value()) << n << ", " << e;
  }
}

TEST(TinTerrain, MaskedTrianglesHaveNoData) {
  Tin tin = planeTin();
  // Mask every triangle whose centroid is in the disc of radius 15 m about (50, 75).
  std::vector<bool> masked(tin.triangles.size(), false);
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    double n = 0, e = 0;
    for (auto v : tin.triangles[t]) {
      n += tin.vertices[static_cast<std::size_t>(v)].north / 3.0;
      e += tin.vertices[static_cast<std::size_t>(v)].east / 3.0;
    }
    if (std::hypot(n - 50.0, e - 75.0) < 15.0) {
      tin.mask[t] = static_cast<std::uint8_t>(t % 2 == 0 ? kMaskLongEdge : kMaskExcluded | kMaskOutsideClip);
      masked[t] = true;
    }
  }
  ASSERT_GT(tin.maskedCount(), 10U);
  const TinTerrain terrain(tin);
  RandomStream rng(4);
  int inMask = 0;
  TerrainHint hint;
  for (int i = 0; i < 5000; ++i) {
    const double n = rng.uniform(0.0, kNorthMax);
    const double e = rng.uniform(0.0, kEastMax);
    TerrainHint where;
    const std::int32_t t = terrain.locate(n, e, where);  // masked triangles are still located
    ASSERT_GE(t, 0);
    const auto d = terrain.depthAt(n, e, hint);
    const auto s = terrain.sampleAt(n, e, hint);
    if (masked[static_cast<std::size_t>(t)]) {
      ++inMask;
      EXPECT_FALSE(d.has_value());
      EXPECT_FALSE(s.has_value());
    } else {
      ASSERT_TRUE(d.has_value());
      EXPECT_NEAR(*d, plane(n, e), 1e-9);
      ASSERT_TRUE(s.has_value());
      EXPECT_EQ(s->triangle, t);
    }
  }
  EXPECT_GT(inMask, 50);
}

TEST(TinTerrain, QueriesAlongATrackWithAHintMatchQueriesWithout) {
  for (const Tin& tin : {planeTin(), coneTin()}) {
    const TinTerrain terrain(tin);
    double minN = 1e300, maxN = -1e300, minE = 1e300, maxE = -1e300;
    for (const auto& v : tin.vertices) {
      minN = std::min(minN, v.north);
      maxN = std::max(maxN, v.north);
      minE = std::min(minE, v.east);
      maxE = std::max(maxE, v.east);
    }
    // A lawnmower track with wander, 0.37 m steps, that leaves the surface and comes back.
    const double cn = (minN + maxN) / 2, ce = (minE + maxE) / 2;
    const double hn = (maxN - minN) / 2, he = (maxE - minE) / 2;
    TerrainHint along;
    int outside = 0, inside = 0;
    for (int i = 0; i < 20000; ++i) {
      const double s = i * 0.37;
      const double n = cn + 1.15 * hn * std::sin(s / (0.9 * he));
      const double e = ce + 1.1 * he * std::sin(s / (2.3 * he) + 0.3) + 0.5 * std::sin(s / 3.0);
      TerrainHint fresh;
      const auto withHint = terrain.sampleAt(n, e, along);
      const auto withoutHint = terrain.sampleAt(n, e, fresh);
      ASSERT_EQ(withHint.has_value(), withoutHint.has_value()) << "step " << i;
      if (withHint) {
        ++inside;
        ASSERT_EQ(withHint->triangle, withoutHint->triangle) << "step " << i;
        ASSERT_EQ(withHint->depth, withoutHint->depth) << "step " << i;
        TerrainHint fresh2;
        ASSERT_EQ(terrain.depthAt(n, e, fresh2), withHint->depth);
      } else {
        ++outside;
      }
    }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 100);
  }
}

TEST(TinTerrain, AnyHintIsSafe) {
  const TinTerrain terrain(planeTin());
  const auto nt = static_cast<std::int32_t>(terrain.tin().triangles.size());
  for (std::int32_t bad : {-5, -1, 0, nt - 1, nt, nt + 1000, std::numeric_limits<std::int32_t>::max()}) {
    TerrainHint hint{bad};
    const auto d = terrain.depthAt(33.0, 120.0, hint);
    ASSERT_TRUE(d.has_value()) << bad;
    EXPECT_NEAR(*d, plane(33.0, 120.0), 1e-9);
  }
}

TEST(TinTerrain, ATinWithoutTrianglesIsRejected) {
  EXPECT_THROW(TinTerrain(Tin{}), GeometryError);
}

// The analytic intersection of origin + t*unit(dir) with the plane, as a range.
double planeHitRange(const Ned& o, const Ned& dir) {
  const double len = std::sqrt(dir.north * dir.north + dir.east * dir.east + dir.down * dir.down);
  const Ned d{dir.north / len, dir.east / len, dir.down / len};
  return (plane(o.north, o.east) - o.down) / (d.down - kB * d.north - kC * d.east);
}

TEST(TinTerrain, AStraightDownRayMeetsThePlaneBelowItsOrigin) {
  const TinTerrain terrain(planeTin());
  const Ned origin{42.0, 67.0, 1.5};
  TerrainHint hint;
  const auto hit = terrain.intersectRay(origin, {0, 0, 3.0}, 100.0, hint);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range, plane(42.0, 67.0) - 1.5, 1e-6);
  EXPECT_NEAR(hit->point.north, 42.0, 1e-12);
  EXPECT_NEAR(hit->point.east, 67.0, 1e-12);
  EXPECT_NEAR(hit->point.down, plane(42.0, 67.0), 1e-6);
  const Ned n = upNormal(kB, kC);
  EXPECT_NEAR(hit->normal.north, n.north, 1e-9);
  EXPECT_NEAR(hit->normal.east, n.east, 1e-9);
  EXPECT_NEAR(hit->normal.down, n.down, 1e-9);
  EXPECT_GE(hit->triangle, 0);
  EXPECT_EQ(hint.triangle, hit->triangle);
  // A range too short to reach the bottom gives no hit.
  TerrainHint h2;
  EXPECT_FALSE(terrain.intersectRay(origin, {0, 0, 1}, hit->range - 0.01, h2).has_value());
  TerrainHint h3;
  EXPECT_TRUE(terrain.intersectRay(origin, {0, 0, 1}, hit->range + 0.01, h3).has_value());
}

TEST(TinTerrain, ObliqueRaysMeetThePlaneWhereTheAnalyticIntersectionIs) {
  const TinTerrain terrain(planeTin());
  RandomStream rng(5);
  TerrainHint hint;
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const Ned o{rng.uniform(5.0, 95.0), rng.uniform(5.0, 145.0), rng.uniform(-5.0, 2.0)};
    // Down and outwards, between nearly vertical and 80 degrees from the vertical.
    const double az = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double off = rng.uniform(0.0, 80.0) * std::numbers::pi / 180.0;
    const double scale = rng.uniform(0.1, 10.0);  // the direction need not be unit length
    const Ned dir{scale * std::sin(off) * std::cos(az), scale * std::sin(off) * std::sin(az), scale * std::cos(off)};
    const double r = planeHitRange(o, dir);
    ASSERT_GT(r, 0);
    const double len = std::sqrt(dir.north * dir.north + dir.east * dir.east + dir.down * dir.down);
    const Ned p{o.north + dir.north / len * r, o.east + dir.east / len * r, o.down + dir.down / len * r};
    // How far inside the rectangular hull the analytic hit is (negative: outside).
    const double margin = std::min({p.north, kNorthMax - p.north, p.east, kEastMax - p.east});
    const auto hit = terrain.intersectRay(o, dir, 1000.0, hint);
    if (margin < -0.01) {
      EXPECT_FALSE(hit.has_value()) << "ray " << i << " leaves the surface before it meets the bottom";
      continue;
    }
    if (margin < 0.01) continue;  // too close to the edge to tell
    ASSERT_TRUE(hit.has_value()) << "ray " << i;
    ++hits;
    EXPECT_NEAR(hit->range, r, 1e-6) << "ray " << i;
    EXPECT_NEAR(hit->point.north, p.north, 1e-6);
    EXPECT_NEAR(hit->point.east, p.east, 1e-6);
    EXPECT_NEAR(hit->point.down, p.down, 1e-6);
    EXPECT_NEAR(hit->point.down, plane(hit->point.north, hit->point.east), 1e-6);
    // The triangle named is the one that holds the hit.
    TerrainHint fresh;
    const auto s = terrain.sampleAt(hit->point.north, hit->point.east, fresh);
    ASSERT_TRUE(s.has_value());
    if (s->triangle != hit->triangle) {
      // Only allowed when the hit lies on their shared edge or vertex.
      const auto& tri = terrain.tin().triangles[static_cast<std::size_t>(hit->triangle)];
      double minOrient = 1e300;
      for (std::size_t k = 0; k < 3; ++k) {
        const Vertex& a = terrain.tin().vertices[static_cast<std::size_t>(tri[(k + 1) % 3])];
        const Vertex& b = terrain.tin().vertices[static_cast<std::size_t>(tri[(k + 2) % 3])];
        minOrient =
            std::min(minOrient, test::orient2(a.north, a.east, b.north, b.east, hit->point.north, hit->point.east));
      }
      EXPECT_GT(minOrient, -1e-6) << "ray " << i;
    }
    EXPECT_EQ(hint.triangle, hit->triangle);
  }
  EXPECT_GT(hits, 2000);
}

TEST(TinTerrain, ANearlyHorizontalRayCrossesManyTrianglesBeforeItMeetsThePlane) {
  const TinTerrain terrain(planeTin());
  // From the west end, heading east where the plane shoals (c < 0): the ray sinks slowly.
  const Ned o{50.0, 1.0, 5.0};
  const Ned dir{0.02, 1.0, 0.03};
  const double r = planeHitRange(o, dir);
  TerrainHint hint;
  const auto hit = terrain.intersectRay(o, dir, 500.0, hint);
  ASSERT_TRUE(hit.has_value());
  EXPECT_GT(r, 100.0);
  EXPECT_NEAR(hit->range, r, 1e-6);
  EXPECT_NEAR(hit->point.down, plane(hit->point.north, hit->point.east), 1e-6);
}

TEST(TinTerrain, RaysThatNeverMeetTheBottomGiveNoHit) {
  const TinTerrain terrain(planeTin());
  TerrainHint hint;
  // Straight up, and up and away, from above the bottom.
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {0, 0, -1}, 1000.0, hint).has_value());
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {0.3, 0.2, -1}, 1000.0, hint).has_value());
  // Horizontal above the bottom: leaves the surface at its edge.
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {1, 0, 0}, 1000.0, hint).has_value());
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {0, -1, 0}, 1000.0, hint).has_value());
  // Downwards, but leaving the surface first.
  EXPECT_FALSE(terrain.intersectRay({50, 140, -50}, {0, 1, 0.01}, 1000.0, hint).has_value());
  // A zero direction or a non-positive range.
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {0, 0, 0}, 1000.0, hint).has_value());
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {0, 0, 1}, 0.0, hint).has_value());
  EXPECT_FALSE(terrain.intersectRay({50, 75, 0}, {0, 0, 1}, -5.0, hint).has_value());
  // From outside the surface.
  EXPECT_FALSE(terrain.intersectRay({-10, 75, 0}, {0, 0, 1}, 1000.0, hint).has_value());
}

TEST(TinTerrain, ARayStopsAtAMaskedTriangle) {
  Tin tin = planeTin();
  const TinTerrain unmasked(tin);
  TerrainHint h;
  const auto t = unmasked.locate(50.0, 75.0, h);
  ASSERT_GE(t, 0);
  tin.mask[static_cast<std::size_t>(t)] = kMaskExcluded;
  const TinTerrain terrain(tin);
  TerrainHint hint;
  EXPECT_FALSE(terrain.intersectRay({50.0, 75.0, 0.0}, {0, 0, 1}, 1000.0, hint).has_value());
  // An oblique ray that passes over the masked triangle and would meet the bottom beyond it,
  // at east = 100 m: the plane is 22.5 - 0.12 * east deep along north = 50 m.
  const Ned o{50.0, 60.0, 0.0};
  const Ned dir{0.0, 1.0, 0.2625};
  TerrainHint hint2;
  EXPECT_FALSE(terrain.intersectRay(o, dir, 1000.0, hint2).has_value());
  // The unmasked TIN gives hits for both.
  TerrainHint hint3;
  EXPECT_TRUE(unmasked.intersectRay({50.0, 75.0, 0.0}, {0, 0, 1}, 1000.0, hint3).has_value());
  TerrainHint hint4;
  const auto beyond = unmasked.intersectRay(o, dir, 1000.0, hint4);
  ASSERT_TRUE(beyond.has_value());
  EXPECT_NEAR(beyond->point.east, 100.0, 1e-6);
  EXPECT_NEAR(beyond->point.north, 50.0, 1e-9);
}

}  // namespace
}  // namespace afm::terrain
