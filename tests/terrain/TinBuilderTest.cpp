#include "afm/terrain/TinBuilder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "TerrainTestData.hpp"
#include "afm/core/Error.hpp"

namespace afm::terrain {
namespace {

using test::jitteredGrid;
using test::orient2;

const Vertex* findVertex(const Tin& tin, double north, double east) {
  for (const auto& v : tin.vertices) {
    if (v.north == north && v.east == east) return &v;
  }
  return nullptr;
}

// Four corners of a unit square, three of them given more than once.
std::vector<Vertex> pointsWithDuplicates() {
  return {
      {0, 0, 5.0}, {1, 0, 2.0}, {0, 0, 3.0}, {0, 1, 7.0}, {1, 1, 1.0}, {0, 0, 4.0}, {1, 0, 2.0}, {0, 1, 9.5},
  };
}

TEST(TinBuilder, MergesDuplicatesKeepingTheShoalestDepth) {
  BuildStats stats;
  const Tin tin = triangulate(pointsWithDuplicates(), DuplicateRule::Shoalest, &stats);
  EXPECT_EQ(stats.inputPoints, 8U);
  EXPECT_EQ(stats.mergedDuplicates, 4U);
  ASSERT_EQ(tin.vertices.size(), 4U);
  EXPECT_EQ(findVertex(tin, 0, 0)->depth, 3.0);
  EXPECT_EQ(findVertex(tin, 1, 0)->depth, 2.0);
  EXPECT_EQ(findVertex(tin, 0, 1)->depth, 7.0);
  EXPECT_EQ(findVertex(tin, 1, 1)->depth, 1.0);
  EXPECT_EQ(tin.triangles.size(), 2U);
}

TEST(TinBuilder, MergesDuplicatesByTheMeanDepth) {
  BuildStats stats;
  const Tin tin = triangulate(pointsWithDuplicates(), DuplicateRule::Mean, &stats);
  EXPECT_EQ(stats.inputPoints, 8U);
  EXPECT_EQ(stats.mergedDuplicates, 4U);
  ASSERT_EQ(tin.vertices.size(), 4U);
  EXPECT_DOUBLE_EQ(findVertex(tin, 0, 0)->depth, 4.0);
  EXPECT_DOUBLE_EQ(findVertex(tin, 1, 0)->depth, 2.0);
  EXPECT_DOUBLE_EQ(findVertex(tin, 0, 1)->depth, 8.25);
  EXPECT_DOUBLE_EQ(findVertex(tin, 1, 1)->depth, 1.0);
}

TEST(TinBuilder, MergesDuplicatesKeepingTheFirstGiven) {
  BuildStats stats;
  const Tin tin = triangulate(pointsWithDuplicates(), DuplicateRule::First, &stats);
  EXPECT_EQ(stats.mergedDuplicates, 4U);
  ASSERT_EQ(tin.vertices.size(), 4U);
  EXPECT_EQ(findVertex(tin, 0, 0)->depth, 5.0);
  EXPECT_EQ(findVertex(tin, 1, 0)->depth, 2.0);
  EXPECT_EQ(findVertex(tin, 0, 1)->depth, 7.0);
  EXPECT_EQ(findVertex(tin, 1, 1)->depth, 1.0);
}

TEST(TinBuilder, CountsNoDuplicatesWhenThereAreNone) {
  BuildStats stats;
  const auto pts = jitteredGrid(0, 50, 0, 50, 5, 0.3, 3, [](double n, double e) { return n + e; });
  const Tin tin = triangulate(pts, DuplicateRule::Shoalest, &stats);
  EXPECT_EQ(stats.inputPoints, pts.size());
  EXPECT_EQ(stats.mergedDuplicates, 0U);
  EXPECT_EQ(tin.vertices.size(), pts.size());
  // Stats are optional.
  EXPECT_NO_THROW((void)triangulate(pts, DuplicateRule::Mean));
}

TEST(TinBuilder, FewerThanThreeDistinctPointsThrowGeometryError) {
  EXPECT_THROW((void)triangulate({}, DuplicateRule::Shoalest), GeometryError);
  EXPECT_THROW((void)triangulate({{0, 0, 1}}, DuplicateRule::Shoalest), GeometryError);
  EXPECT_THROW((void)triangulate({{0, 0, 1}, {1, 2, 3}}, DuplicateRule::Mean), GeometryError);
  // Five soundings, but only two distinct positions.
  EXPECT_THROW((void)triangulate({{0, 0, 1}, {1, 2, 3}, {0, 0, 2}, {1, 2, 3}, {0, 0, 9}}, DuplicateRule::First),
               GeometryError);
}

TEST(TinBuilder, CollinearPointsThrowGeometryError) {
  std::vector<Vertex> line;
  for (int i = 0; i < 20; ++i) line.push_back({2.0 * i + 1.0, 1.0 * i, 3.0 + 0.1 * i});
  EXPECT_THROW((void)triangulate(line, DuplicateRule::Shoalest), GeometryError);
  line.push_back({1.0, 0.0, 7.0});  // a duplicate changes nothing
  EXPECT_THROW((void)triangulate(line, DuplicateRule::Shoalest), GeometryError);
  line.push_back({0.0, 5.0, 7.0});  // one point off the line makes a TIN
  const Tin tin = triangulate(line, DuplicateRule::Shoalest);
  EXPECT_EQ(tin.vertices.size(), 21U);
  EXPECT_EQ(tin.triangles.size(), 19U);
}

TEST(TinBuilder, GivesACounterClockwiseDelaunayTinWithConsistentNeighbours) {
  const auto pts = jitteredGrid(0, 60, 0, 80, 4, 0.35, 17, [](double n, double e) { return 10 + 0.1 * n - 0.05 * e; });
  const Tin tin = triangulate(pts, DuplicateRule::Shoalest);
  EXPECT_NO_THROW(tin.validate("the built TIN"));
  ASSERT_EQ(tin.neighbors.size(), tin.triangles.size());
  ASSERT_EQ(tin.mask.size(), tin.triangles.size());
  EXPECT_EQ(tin.maskedCount(), 0U);

  // Euler: a triangulation of n points with h on the hull has 2n - 2 - h triangles. The hull is
  // the rectangle, so h is the number of points on its border.
  std::size_t hull = 0;
  for (const auto& v : tin.vertices) {
    if (v.north == 0 || v.north == 60 || v.east == 0 || v.east == 80) ++hull;
  }
  EXPECT_EQ(tin.triangles.size(), 2 * tin.vertices.size() - 2 - hull);

  // Every input point is a vertex, with its own depth.
  std::set<std::pair<double, double>> given;
  for (const auto& p : pts) given.insert({p.north, p.east});
  std::set<std::pair<double, double>> made;
  for (const auto& v : tin.vertices) made.insert({v.north, v.east});
  EXPECT_EQ(given, made);

  std::size_t boundaryEdges = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    const auto& tri = tin.triangles[t];
    const Vertex& a = tin.vertices[static_cast<std::size_t>(tri[0])];
    const Vertex& b = tin.vertices[static_cast<std::size_t>(tri[1])];
    const Vertex& c = tin.vertices[static_cast<std::size_t>(tri[2])];
    ASSERT_GT(orient2(a.north, a.east, b.north, b.east, c.north, c.east), 0) << "triangle " << t << " is not CCW";
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t n = tin.neighbors[t][i];
      const std::int32_t u = tri[(i + 1) % 3];
      const std::int32_t w = tri[(i + 2) % 3];
      if (n == kNoNeighbor) {
        ++boundaryEdges;
        continue;
      }
      // The neighbour opposite vertex i shares the edge (u, w), walked the other way.
      const auto& other = tin.triangles[static_cast<std::size_t>(n)];
      bool shares = false;
      for (std::size_t j = 0; j < 3; ++j) {
        if (other[(j + 1) % 3] == w && other[(j + 2) % 3] == u) {
          shares = true;
          EXPECT_EQ(tin.neighbors[static_cast<std::size_t>(n)][j], static_cast<std::int32_t>(t));
        }
      }
      ASSERT_TRUE(shares) << "triangles " << t << " and " << n;
    }
    // Delaunay: no vertex strictly inside the circumcircle (checked against nearby vertices).
    const double an = a.north, ae = a.east;
    const double d = 2 * (ae * (b.north - c.north) + b.east * (c.north - an) + c.east * (an - b.north));
    const double a2 = ae * ae + an * an, b2 = b.east * b.east + b.north * b.north,
                 c2 = c.east * c.east + c.north * c.north;
    const double ce = (a2 * (b.north - c.north) + b2 * (c.north - an) + c2 * (an - b.north)) / d;
    const double cn = (a2 * (c.east - b.east) + b2 * (ae - c.east) + c2 * (b.east - ae)) / d;
    const double r = std::hypot(ae - ce, an - cn);
    for (const auto& v : tin.vertices) {
      if (std::abs(v.north - cn) > r || std::abs(v.east - ce) > r) continue;
      ASSERT_GE(std::hypot(v.east - ce, v.north - cn), r * (1 - 1e-9)) << "triangle " << t << " is not Delaunay";
    }
  }
  EXPECT_EQ(boundaryEdges, hull);
}

TEST(TinBuilder, ParsesAndNamesTheDuplicateRules) {
  for (auto rule : {DuplicateRule::Shoalest, DuplicateRule::Mean, DuplicateRule::First}) {
    EXPECT_EQ(parseDuplicateRule(toString(rule)), rule);
  }
  EXPECT_EQ(toString(DuplicateRule::Shoalest), "shoalest");
  EXPECT_EQ(toString(DuplicateRule::Mean), "mean");
  EXPECT_EQ(toString(DuplicateRule::First), "first");
  try {
    (void)parseDuplicateRule("deepest");
    FAIL() << "no UsageError";
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("deepest"), std::string::npos) << m;
    EXPECT_NE(m.find("shoalest"), std::string::npos) << m;
    EXPECT_NE(m.find("mean"), std::string::npos) << m;
    EXPECT_NE(m.find("first"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace afm::terrain
