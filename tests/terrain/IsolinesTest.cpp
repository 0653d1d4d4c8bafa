#include "afm/terrain/Isolines.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <utility>

#include "TerrainTestData.hpp"
#include "afm/core/Error.hpp"
#include "afm/terrain/Synth.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {
namespace {

using test::jitteredGrid;
using test::polarRings;

double radius(const Point2& p) {
  return std::hypot(p.north, p.east);
}

// The longest edge that the level crosses (one end shallower, the other at least as deep).
double maxCrossedEdge(const Tin& tin, double level) {
  double h = 0;
  for (const auto& tri : tin.triangles) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Vertex& a = tin.vertices[static_cast<std::size_t>(tri[i])];
      const Vertex& b = tin.vertices[static_cast<std::size_t>(tri[(i + 1) % 3])];
      if ((a.depth < level) != (b.depth < level)) h = std::max(h, std::hypot(a.north - b.north, a.east - b.east));
    }
  }
  return h;
}

double maxEdge(const Tin& tin) {
  double h = 0;
  for (const auto& tri : tin.triangles) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Vertex& a = tin.vertices[static_cast<std::size_t>(tri[i])];
      const Vertex& b = tin.vertices[static_cast<std::size_t>(tri[(i + 1) % 3])];
      h = std::max(h, std::hypot(a.north - b.north, a.east - b.east));
    }
  }
  return h;
}

// Twice the signed area of a ring in the east-north plane (> 0: counter-clockwise from above).
double signedArea2(const std::vector<Point2>& pts) {
  double s = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    s += pts[i - 1].east * pts[i].north - pts[i].east * pts[i - 1].north;
  }
  return s;
}

bool same(const Point2& a, const Point2& b) {
  return a.north == b.north && a.east == b.east;
}

// What every isoline must satisfy: at least two points, consecutive points more than
// `minStep` apart (never equal), no spike out and straight back (A, B, A), a ring's last point
// equal to its first, the length of its polyline, and every point on the level of the TIN
// (the ends of an open line may lie on the edge of a masked triangle, where there is no data).
void expectWellFormed(const Isoline& line, const TinTerrain& terrain, double minStep = 0.0) {
  ASSERT_GE(line.points.size(), 2U);
  double length = 0;
  for (std::size_t i = 1; i < line.points.size(); ++i) {
    const double step =
        std::hypot(line.points[i].north - line.points[i - 1].north, line.points[i].east - line.points[i - 1].east);
    EXPECT_GT(step, minStep) << "points " << i - 1 << " and " << i << " of the " << line.level << " m line repeat ("
                             << line.points[i].north << ", " << line.points[i].east << ")";
    length += step;
    if (i >= 2) {
      EXPECT_FALSE(same(line.points[i], line.points[i - 2]))
          << "the " << line.level << " m line turns straight back at point " << i - 1;
    }
  }
  if (line.closed && line.points.size() >= 3) {
    EXPECT_FALSE(same(line.points[1], line.points[line.points.size() - 2]))
        << "the " << line.level << " m ring turns straight back at its first point";
  }
  EXPECT_NEAR(line.lengthM, length, 1e-9 * std::max(1.0, length));
  if (line.closed) {
    ASSERT_GE(line.points.size(), 4U);
    EXPECT_EQ(line.points.front().north, line.points.back().north);
    EXPECT_EQ(line.points.front().east, line.points.back().east);
  } else {
    EXPECT_FALSE(line.points.front().north == line.points.back().north &&
                 line.points.front().east == line.points.back().east);
  }
  TerrainHint hint;
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const auto& p = line.points[i];
    const auto d = terrain.depthAt(p.north, p.east, hint);
    const bool end = !line.closed && (i == 0 || i + 1 == line.points.size());
    if (!d && end) continue;
    ASSERT_TRUE(d.has_value()) << p.north << ", " << p.east;
    EXPECT_NEAR(*d, line.level, 1e-9) << p.north << ", " << p.east;
  }
}

std::map<double, std::vector<Isoline>> byLevel(const std::vector<Isoline>& lines) {
  std::map<double, std::vector<Isoline>> m;
  for (const auto& l : lines) m[l.level].push_back(l);
  return m;
}

// A circle of radius R, sampled as a TIN, has a ring at radius R for every level; the linear
// interpolation along an edge of length h puts it at most h^2 / (8 (R - h)) inside the circle.
void expectCircles(const Tin& tin, const std::vector<double>& levels, const std::function<double(double)>& radiusOf) {
  const TinTerrain terrain(tin);
  const auto lines = isolines(tin, levels);
  const auto m = byLevel(lines);
  ASSERT_EQ(m.size(), levels.size());
  for (double level : levels) {
    SCOPED_TRACE("level " + std::to_string(level));
    const double h = maxCrossedEdge(tin, level);
    ASSERT_EQ(m.count(level), 1U);
    const auto& ls = m.at(level);
    ASSERT_EQ(ls.size(), 1U) << "the circle is one ring";
    const Isoline& ring = ls.front();
    EXPECT_TRUE(ring.closed);
    expectWellFormed(ring, terrain);
    const double R = radiusOf(level);
    const double chord = h * h / (8 * (R - h));
    ASSERT_LT(chord, 1e-3 * R) << "sampling too coarse for a 0.1 % check";
    double sum = 0, worst = 0;
    for (const auto& p : ring.points) {
      const double r = radius(p);
      sum += r;
      worst = std::max(worst, std::abs(r - R));
      EXPECT_LE(r, R * (1 + 1e-12));  // a chord of a convex surface lies inside the circle
      EXPECT_GE(r, R - chord);
      EXPECT_NEAR(r, R, 1e-3 * R);
    }
    EXPECT_NEAR(sum / static_cast<double>(ring.points.size()), R, 1e-3 * R);
    EXPECT_LT(worst, 1e-3 * R);
    EXPECT_NEAR(ring.lengthM, 2 * std::numbers::pi * R, 1e-3 * 2 * std::numbers::pi * R);
    // Deeper (outside) on the right: counter-clockwise seen from above.
    EXPECT_NEAR(signedArea2(ring.points) / 2, std::numbers::pi * R * R, 2e-3 * std::numbers::pi * R * R);
  }
}

TEST(Isolines, AConeSampledOnRingsGivesCircles) {
  // depth = r; rings 0.1213 m apart (not a divisor of the levels), about 0.12 m between points.
  const Tin tin = triangulate(polarRings(82, 0.1213, 0.12, 11, [](double n, double e) { return std::hypot(n, e); }),
                              DuplicateRule::Shoalest);
  ASSERT_GT(tin.vertices.size(), 15000U);
  expectCircles(tin, {2, 3, 4, 5, 6, 7, 8}, [](double level) { return level; });
}

TEST(Isolines, AParaboloidSampledOnAJitteredGridGivesCircles) {
  // depth = r^2 / 10 over [-9.5, 9.5]^2: the level L is the circle of radius sqrt(10 L).
  const Tin tin = triangulate(
      jitteredGrid(-9.5, 9.5, -9.5, 9.5, 0.135, 0.3, 12, [](double n, double e) { return (n * n + e * e) / 10.0; }),
      DuplicateRule::Shoalest);
  ASSERT_GT(tin.vertices.size(), 19000U);
  expectCircles(tin, {2, 3, 4, 5, 6, 7, 8}, [](double level) { return std::sqrt(10.0 * level); });
}

TEST(Isolines, ALevelThroughRingVerticesVisitsEachOfThemOnce) {
  // Rings every 0.5 m with depth exactly the ring's radius: level L runs through ring 2L.
  const auto pts =
      polarRings(16, 0.5, 0.3, 13, [](double n, double e) { return std::round(2 * std::hypot(n, e)) / 2; });
  const Tin tin = triangulate(pts, DuplicateRule::Shoalest);
  const TinTerrain terrain(tin);
  const std::vector<double> levels{1.5, 2.0, 3.0, 4.5, 6.0};
  const auto m = byLevel(isolines(tin, levels));
  ASSERT_EQ(m.size(), levels.size());
  for (double level : levels) {
    SCOPED_TRACE("level " + std::to_string(level));
    std::set<std::pair<double, double>> ring;
    for (const auto& v : tin.vertices) {
      if (v.depth == level) ring.insert({v.north, v.east});
    }
    ASSERT_GT(ring.size(), 6U);
    ASSERT_EQ(m.at(level).size(), 1U);
    const Isoline& line = m.at(level).front();
    EXPECT_TRUE(line.closed);
    expectWellFormed(line, terrain, 1e-9);
    // The line is exactly the polygon of the ring's vertices: each once, plus the closing point.
    EXPECT_EQ(line.points.size(), ring.size() + 1);
    std::set<std::pair<double, double>> seen;
    for (std::size_t i = 0; i + 1 < line.points.size(); ++i) {
      const std::pair<double, double> p{line.points[i].north, line.points[i].east};
      EXPECT_TRUE(ring.count(p) == 1) << "point " << i << " (" << p.first << ", " << p.second << ") is not a vertex";
      EXPECT_TRUE(seen.insert(p).second) << "point " << i << " repeats";
    }
    EXPECT_EQ(seen, ring);
  }
}

TEST(Isolines, IntegerDepthsOnAGridGiveOneLinePerLevelThroughTheVertices) {
  // depth = east on the integer grid north 0..8, east 0..10.
  std::vector<Vertex> pts;
  for (int n = 0; n <= 8; ++n) {
    for (int e = 0; e <= 10; ++e) pts.push_back({double(n), double(e), double(e)});
  }
  const Tin tin = triangulate(pts, DuplicateRule::Shoalest);
  const TinTerrain terrain(tin);
  std::vector<double> levels;
  for (int k = 0; k <= 21; ++k) levels.push_back(0.5 * k);  // 0 .. 10.5
  const auto lines = isolines(tin, levels);
  const auto m = byLevel(lines);
  // Nothing at the shallowest depth (0) or beyond the deepest (10.5); one line at each other.
  EXPECT_EQ(m.count(0.0), 0U);
  EXPECT_EQ(m.count(10.5), 0U);
  EXPECT_EQ(lines.size(), 20U);
  for (const auto& [level, ls] : m) {
    SCOPED_TRACE("level " + std::to_string(level));
    ASSERT_EQ(ls.size(), 1U);
    const Isoline& line = ls.front();
    EXPECT_FALSE(line.closed);
    expectWellFormed(line, terrain, 1e-9);
    // A straight line east = level from the south edge to the north edge, walked north so
    // that the deeper east side is on the right.
    EXPECT_EQ(line.points.front().north, 0.0);
    EXPECT_EQ(line.points.back().north, 8.0);
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      EXPECT_EQ(line.points[i].east, level);
      if (i > 0) {
        EXPECT_GT(line.points[i].north, line.points[i - 1].north);
      }
    }
    EXPECT_DOUBLE_EQ(line.lengthM, 8.0);
    const bool integer = level == std::floor(level);
    // Through the 9 vertices at an integer level; between them also through each cell's diagonal.
    EXPECT_EQ(line.points.size(), integer ? 9U : 17U);
  }
}

TEST(Isolines, QuantisedDepthsWithFlatTerracesGiveClosedRingsWithoutRepeats) {
  // depth = round(r^2 / 8) on a jittered grid: terraces, and every level runs through vertices.
  const Tin tin = triangulate(
      jitteredGrid(-10, 10, -10, 10, 0.25, 0.3, 14, [](double n, double e) { return std::round((n * n + e * e) / 8); }),
      DuplicateRule::Shoalest);
  const TinTerrain terrain(tin);
  std::vector<double> levels;
  for (int k = 1; k <= 10; ++k) levels.push_back(k);
  const auto m = byLevel(isolines(tin, levels));
  ASSERT_EQ(m.size(), levels.size());
  for (double level : levels) {
    SCOPED_TRACE("level " + std::to_string(level));
    ASSERT_EQ(m.at(level).size(), 1U);
    const Isoline& ring = m.at(level).front();
    EXPECT_TRUE(ring.closed);
    expectWellFormed(ring, terrain, 1e-9);
    EXPECT_GT(signedArea2(ring.points), 0);
    std::set<std::pair<double, double>> seen;
    for (std::size_t i = 0; i + 1 < ring.points.size(); ++i) {
      EXPECT_TRUE(seen.insert({ring.points[i].north, ring.points[i].east}).second) << "point " << i << " repeats";
    }
    // The terrace edge lies between the circles r^2 = 8 (L - 1/2) and 8 (L + 1/2), give or take an edge.
    for (const auto& p : ring.points) {
      EXPECT_GT(radius(p), std::sqrt(8 * (level - 0.5)) - 0.5);
      EXPECT_LT(radius(p), std::sqrt(8 * (level + 0.5)) + 0.5);
    }
  }
}

// A TIN from vertices and counter-clockwise triangles, with the neighbours worked out.
Tin handMadeTin(std::vector<Vertex> vertices, std::vector<std::array<std::int32_t, 3>> triangles) {
  Tin tin;
  tin.vertices = std::move(vertices);
  tin.triangles = std::move(triangles);
  tin.neighbors.assign(tin.triangles.size(), {kNoNeighbor, kNoNeighbor, kNoNeighbor});
  tin.mask.assign(tin.triangles.size(), 0);
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> owner;  // directed edge -> triangle
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    for (std::size_t i = 0; i < 3; ++i) {
      owner[{tin.triangles[t][(i + 1) % 3], tin.triangles[t][(i + 2) % 3]}] = static_cast<std::int32_t>(t);
    }
  }
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    for (std::size_t i = 0; i < 3; ++i) {
      auto it = owner.find({tin.triangles[t][(i + 2) % 3], tin.triangles[t][(i + 1) % 3]});
      if (it != owner.end()) tin.neighbors[t][i] = it->second;
    }
  }
  tin.validate("the hand-made TIN");
  return tin;
}

TEST(Isolines, AnEdgeExactlyAtTheLevelAmongShallowerWaterMakesNoSpike) {
  // W and V are exactly at the 2 m level; V's other neighbours A, B and C are shallower, so
  // the edge W-V bounds no deeper water. East of W lies deeper water (3 m).
  //                 north east depth
  const Tin tin = handMadeTin({{0, 0, 2},      // 0 W
                               {0, -1, 2},     // 1 V
                               {1, -0.5, 1},   // 2 A
                               {-1, -0.5, 1},  // 3 B
                               {1, 1, 3},      // 4
                               {-1, 1, 3},     // 5
                               {0, -2, 1}},    // 6 C
                              {{1, 0, 2}, {1, 3, 0}, {0, 4, 2}, {0, 3, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 3}});
  const TinTerrain terrain(tin);
  const auto lines = isolines(tin, {2.0});
  ASSERT_EQ(lines.size(), 1U);
  const Isoline& line = lines.front();
  EXPECT_FALSE(line.closed);
  expectWellFormed(line, terrain, 1e-9);
  // From the middle of the hull edge B-5 through W to the middle of A-4: northwards, with the
  // deeper water (east) on the right.
  ASSERT_EQ(line.points.size(), 3U);
  EXPECT_EQ(line.points[0].north, -1.0);
  EXPECT_EQ(line.points[0].east, 0.25);
  EXPECT_EQ(line.points[1].north, 0.0);
  EXPECT_EQ(line.points[1].east, 0.0);
  EXPECT_EQ(line.points[2].north, 1.0);
  EXPECT_EQ(line.points[2].east, 0.25);
  EXPECT_DOUBLE_EQ(line.lengthM, 2 * std::hypot(1.0, 0.25));
  // An isolated edge at the level bounds nothing at all, like an isolated vertex.
  Tin alone = tin;
  alone.vertices[4].depth = 1;
  alone.vertices[5].depth = 1;
  EXPECT_TRUE(isolines(alone, {2.0}).empty());
  alone.vertices[1].depth = 1;
  EXPECT_TRUE(isolines(alone, {2.0}).empty());
}

TEST(Isolines, CentimetreSoundingsAtWholeMetreLevelsGiveNoSpikes) {
  // The synthetic soundings are rounded to centimetres, so whole-metre levels run through
  // many vertices, some on flat triangles and some on edges with both ends at the level.
  const Tin tin = triangulate(synthSoundings(SynthOptions{}), DuplicateRule::Shoalest);
  const TinTerrain terrain(tin);
  std::size_t atLevel = 0;
  for (const auto& v : tin.vertices) atLevel += v.depth == 4.0 || v.depth == 6.0 || v.depth == 10.0 ? 1 : 0;
  ASSERT_GT(atLevel, 100U);
  const auto lines = isolines(tin, {4.0, 6.0, 10.0});
  ASSERT_GT(lines.size(), 3U);
  for (const auto& line : lines) {
    SCOPED_TRACE("level " + std::to_string(line.level));
    expectWellFormed(line, terrain, 1e-9);
    if (::testing::Test::HasFailure()) break;
  }
}

constexpr double kA = 20.0, kB = 0.05, kC = -0.12;
double plane(double n, double e) {
  return kA + kB * n + kC * e;
}

TEST(Isolines, OpenLinesOfATiltedPlaneEndOnTheHull) {
  const Tin tin = triangulate(jitteredGrid(0, 100, 0, 150, 5, 0.35, 15, plane), DuplicateRule::Shoalest);
  const TinTerrain terrain(tin);
  const std::vector<double> levels{3, 5, 10, 15, 20, 24};
  const auto m = byLevel(isolines(tin, levels));
  ASSERT_EQ(m.size(), levels.size());
  for (double level : levels) {
    SCOPED_TRACE("level " + std::to_string(level));
    ASSERT_EQ(m.at(level).size(), 1U);
    const Isoline& line = m.at(level).front();
    EXPECT_FALSE(line.closed);
    expectWellFormed(line, terrain);
    for (const auto& p : line.points) EXPECT_NEAR(plane(p.north, p.east), level, 1e-9);
    // Both ends on the border of the rectangle, the rest inside it.
    auto border = [](const Point2& p) { return std::min({p.north, 100 - p.north, p.east, 150 - p.east}); };
    EXPECT_NEAR(border(line.points.front()), 0.0, 1e-9);
    EXPECT_NEAR(border(line.points.back()), 0.0, 1e-9);
    for (std::size_t i = 1; i + 1 < line.points.size(); ++i) EXPECT_GT(border(line.points[i]), -1e-9);
    // A straight line: its length is the distance between its ends.
    const Point2& f = line.points.front();
    const Point2& l = line.points.back();
    EXPECT_NEAR(line.lengthM, std::hypot(l.north - f.north, l.east - f.east), 1e-6);
    // Deeper on the right: the depth gradient (c east, b north) points to the right of each step.
    for (std::size_t i = 1; i < line.points.size(); ++i) {
      const double dn = line.points[i].north - line.points[i - 1].north;
      const double de = line.points[i].east - line.points[i - 1].east;
      EXPECT_GT(kC * dn - kB * de, 0) << "step " << i;
    }
  }
}

TEST(Isolines, AMaskedSectorOpensTheRingAtTheMask) {
  Tin tin = triangulate(polarRings(38, 0.2613, 0.25, 16, [](double n, double e) { return std::hypot(n, e); }),
                        DuplicateRule::Shoalest);
  // Mask every triangle whose centroid lies between bearings 0 and 30 degrees east of north.
  auto bearing = [](double n, double e) {
    const double a = std::atan2(e, n) * 180.0 / std::numbers::pi;
    return a < 0 ? a + 360.0 : a;
  };
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    double n = 0, e = 0;
    for (auto v : tin.triangles[t]) {
      n += tin.vertices[static_cast<std::size_t>(v)].north / 3;
      e += tin.vertices[static_cast<std::size_t>(v)].east / 3;
    }
    if (bearing(n, e) < 30.0) tin.mask[t] = kMaskExcluded;
  }
  const TinTerrain terrain(tin);
  const auto lines = isolines(tin, {5.0});
  ASSERT_EQ(lines.size(), 1U);
  const Isoline& line = lines.front();
  EXPECT_FALSE(line.closed);
  expectWellFormed(line, terrain);
  // Counter-clockwise from above is anticlockwise in bearing: from the 0-degree edge of the mask round to the 30.
  const double h = maxEdge(tin);
  const double slack = h / 5.0 * 180.0 / std::numbers::pi;  // degrees of one edge at r = 5
  auto apart = [](double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
  };
  EXPECT_LT(apart(bearing(line.points.front().north, line.points.front().east), 0.0), slack);
  EXPECT_LT(apart(bearing(line.points.back().north, line.points.back().east), 30.0), slack);
  for (const auto& p : line.points) {
    const double b = bearing(p.north, p.east);
    EXPECT_FALSE(b > slack && b < 30.0 - slack) << "a point inside the mask at bearing " << b;
    EXPECT_NEAR(radius(p), 5.0, 0.01);
  }
  // The length is that of the 330-degree arc.
  EXPECT_NEAR(line.lengthM, 2 * std::numbers::pi * 5.0 * 330.0 / 360.0, 2 * std::numbers::pi * 5.0 * 2 * slack / 360.0);
}

TEST(Isolines, LevelsMayComeInAnyOrderAndRepeat) {
  const Tin tin = triangulate(jitteredGrid(0, 100, 0, 150, 5, 0.35, 15, plane), DuplicateRule::Shoalest);
  const auto lines = isolines(tin, {15.0, 5.0, 15.0, 10.0, 5.0});
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].level, 5.0);
  EXPECT_EQ(lines[1].level, 10.0);
  EXPECT_EQ(lines[2].level, 15.0);
  // Levels outside the data give nothing.
  EXPECT_TRUE(isolines(tin, {0.5, 1.0, 100.0}).empty());
  EXPECT_TRUE(isolines(tin, {}).empty());
}

// A TIN of three triangles: depths 0.3 .. 0.7, the deepest vertex in a triangle of its own.
Tin smallTin() {
  return triangulate({{0, 0, 0.3}, {0, 1, 0.4}, {1, 0, 0.5}, {1, 1, 0.6}, {2, 0.5, 0.7}}, DuplicateRule::Shoalest);
}

TEST(ContourLevels, IntervalGivesEveryMultipleAboveTheShoalestAndUpToTheDeepestDepth) {
  const Tin tin = triangulate(jitteredGrid(0, 10, 0, 10, 1, 0.3, 2, [](double n, double) { return 2.0 + 0.6 * n; }),
                              DuplicateRule::Shoalest);  // depths 2 .. 8
  EXPECT_EQ(contourLevels(tin, {}, 2.0), (std::vector<double>{4, 6, 8}));
  EXPECT_EQ(contourLevels(tin, {}, 1.5), (std::vector<double>{3, 4.5, 6, 7.5}));
  EXPECT_EQ(contourLevels(tin, {}, 10.0, false), (std::vector<double>{}));
  EXPECT_EQ(contourLevels(tin, {}, 2.5), (std::vector<double>{2.5, 5, 7.5}));
  // Explicit levels join the multiples, sorted and without repeats.
  EXPECT_EQ(contourLevels(tin, {5.0, 3.0, 5.0, 6.0}, 2.0), (std::vector<double>{3, 4, 5, 6, 8}));
  EXPECT_EQ(contourLevels(tin, {7.25, 2.5}, std::nullopt), (std::vector<double>{2.5, 7.25}));
}

TEST(ContourLevels, DecimalIntervalsGiveTheDecimalLevels) {
  const Tin tin = smallTin();
  // 0.3 is the shoalest depth, so not inside; 0.7 is the deepest, so inside. The levels are
  // the decimal multiples, not 3 * 0.1 = 0.30000000000000004 and the like.
  EXPECT_EQ(contourLevels(tin, {}, 0.1), (std::vector<double>{0.4, 0.5, 0.6, 0.7}));
  EXPECT_EQ(contourLevels(tin, {}, 0.05), (std::vector<double>{0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7}));
  EXPECT_EQ(contourLevels(tin, {0.4}, 0.2), (std::vector<double>{0.4, 0.6}));
}

TEST(ContourLevels, AnIntervalFarBelowTheDepthsEndsOnAFlatTin) {
  // Depth 10 everywhere and an interval of 1e-15: the first multiple is 10^16, past 2^53,
  // where adding one to it gives it again. The levels were once counted so, and never ended.
  const Tin flat =
      triangulate({{0, 0, 10}, {0, 100, 10}, {100, 0, 10}, {100, 100, 10}, {50, 50, 10}}, DuplicateRule::Shoalest);
  EXPECT_EQ(contourLevels(flat, {}, 1e-15, false), (std::vector<double>{}));
  // Where the depths differ, so many levels are refused.
  EXPECT_THROW((void)contourLevels(smallTin(), {}, 1e-15, false), UsageError);
}

TEST(ContourLevels, LevelsOutsideTheDataAreRejectedUnlessAllowed) {
  const Tin tin = smallTin();
  EXPECT_THROW((void)contourLevels(tin, {0.8}, std::nullopt), GeometryError);
  EXPECT_THROW((void)contourLevels(tin, {0.3}, std::nullopt), GeometryError);  // the shoalest depth: no line
  EXPECT_THROW((void)contourLevels(tin, {0.1, 0.5}, std::nullopt), GeometryError);
  EXPECT_NO_THROW((void)contourLevels(tin, {0.7}, std::nullopt));
  EXPECT_EQ(contourLevels(tin, {0.8, 0.1}, std::nullopt, false), (std::vector<double>{0.1, 0.8}));
  try {
    (void)contourLevels(tin, {12.5}, std::nullopt);
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("12.5"), std::string::npos) << e.what();
  }
}

TEST(ContourLevels, BadRequestsAreUsageErrors) {
  const Tin tin = smallTin();
  EXPECT_THROW((void)contourLevels(tin, {}, std::nullopt), UsageError);
  EXPECT_THROW((void)contourLevels(tin, {}, 0.0), UsageError);
  EXPECT_THROW((void)contourLevels(tin, {}, -1.0), UsageError);
  EXPECT_THROW((void)contourLevels(tin, {}, std::nan("")), UsageError);
  EXPECT_THROW((void)contourLevels(tin, {std::nan("")}, std::nullopt), UsageError);
  EXPECT_THROW((void)contourLevels(tin, {std::numeric_limits<double>::infinity()}, std::nullopt), UsageError);
  EXPECT_THROW((void)contourLevels(tin, {}, 1e-7), UsageError);  // more than 100000 levels
  // An interval that has no multiple inside the data: no level lies inside (GeometryError).
  EXPECT_THROW((void)contourLevels(tin, {}, 5.0), GeometryError);
  EXPECT_TRUE(contourLevels(tin, {}, 5.0, false).empty());
}

TEST(ContourLevels, MaskedTrianglesDoNotCountInTheDepthRange) {
  Tin tin = smallTin();
  // Mask the triangles holding the deepest vertex (0.7 m): the range becomes 0.3 .. 0.6.
  std::int32_t deepest = -1;
  for (std::size_t i = 0; i < tin.vertices.size(); ++i) {
    if (tin.vertices[i].depth == 0.7) deepest = static_cast<std::int32_t>(i);
  }
  ASSERT_GE(deepest, 0);
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const auto& tri = tin.triangles[t];
    if (tri[0] == deepest || tri[1] == deepest || tri[2] == deepest) tin.mask[t] = kMaskLongEdge;
  }
  ASSERT_LT(tin.maskedCount(), tin.triangles.size());
  EXPECT_EQ(contourLevels(tin, {}, 0.1), (std::vector<double>{0.4, 0.5, 0.6}));
  EXPECT_THROW((void)contourLevels(tin, {0.65}, std::nullopt), GeometryError);
}

}  // namespace
}  // namespace afm::terrain
