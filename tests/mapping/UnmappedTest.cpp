#include "afm/mapping/Unmapped.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using afm::mapping::Cell;
using afm::mapping::Circle;
using afm::mapping::FeatureSide;
using afm::mapping::GridMaps;
using afm::mapping::GridSpec;
using afm::mapping::largestUnmappedRegion;
using afm::mapping::largestUnmappedRegionBesideFeature;

namespace {

// O(n²) reference: the same definition, by brute force.
std::optional<Circle> bruteForce(const GridMaps& m, const std::vector<Cell>& excluded) {
  const GridSpec& s = m.spec();
  const auto blocked = [&](Cell c) {
    return m.visited(c) || std::find(excluded.begin(), excluded.end(), c) != excluded.end();
  };
  std::optional<Circle> best;
  double bestR = -1;
  for (int r = 0; r < s.rows; ++r) {
    for (int c = 0; c < s.cols; ++c) {
      if (blocked({r, c})) continue;
      double radius = std::min({r + 0.5, s.rows - r - 0.5, c + 0.5, s.cols - c - 0.5});
      for (int r2 = 0; r2 < s.rows; ++r2)
        for (int c2 = 0; c2 < s.cols; ++c2)
          if (blocked({r2, c2})) {
            const long long dr = r - r2, dc = c - c2;
            radius = std::min(radius, std::sqrt(static_cast<double>(dr * dr + dc * dc)));
          }
      if (radius > bestR) {
        bestR = radius;
        best = Circle{s.centre({r, c}).north, s.centre({r, c}).east, radius * s.cellM, Cell{r, c}};
      }
    }
  }
  return best;
}

void expectSame(const std::optional<Circle>& got, const std::optional<Circle>& want) {
  ASSERT_EQ(got.has_value(), want.has_value());
  if (!got) return;
  EXPECT_EQ(got->cell, want->cell);
  EXPECT_DOUBLE_EQ(got->north, want->north);
  EXPECT_DOUBLE_EQ(got->east, want->east);
  EXPECT_DOUBLE_EQ(got->radiusM, want->radiusM);
}

}  // namespace

TEST(Unmapped, EmptyMapGivesTheCentreBoundedByTheEdges) {
  GridMaps m(GridSpec{100, 200, 10, 5, 7});
  const auto c = largestUnmappedRegion(m);
  ASSERT_TRUE(c.has_value());
  // Rows allow 2.5 cells at row 2; columns 2..4 allow ≥ 2.5: the first row-major is (2,2).
  EXPECT_EQ(c->cell, (Cell{2, 2}));
  EXPECT_DOUBLE_EQ(c->north, 125);
  EXPECT_DOUBLE_EQ(c->east, 225);
  EXPECT_DOUBLE_EQ(c->radiusM, 25);
}

TEST(Unmapped, HandMadeMap) {
  // 6×10 grid of 1 m cells, the west half (cols 0..4) visited: the largest circle sits
  // against the east edge, centre col 7 or 8 → min(3 cells away from col 4 (√9), edges).
  GridMaps m(GridSpec{0, 0, 1, 6, 10});
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 5; ++c) m.visit({r, c}, 0);
  const auto got = largestUnmappedRegion(m);
  ASSERT_TRUE(got.has_value());
  // Row edge distance ≤ 2.5 (rows 2, 3), col 7: min(3, 2.5, 2.5) = 2.5; first row-major (2,7).
  EXPECT_EQ(got->cell, (Cell{2, 7}));
  EXPECT_DOUBLE_EQ(got->radiusM, 2.5);
  expectSame(got, bruteForce(m, {}));
  // Excluding (2,7) and (3,7) as well: compare with the reference.
  const std::vector<Cell> ex{{2, 7}, {3, 7}};
  expectSame(largestUnmappedRegion(m, ex), bruteForce(m, ex));
}

TEST(Unmapped, SingleVisitedCellInTheMiddle) {
  GridMaps m(GridSpec{0, 0, 2, 9, 9});
  m.visit({4, 4}, 0);
  const auto got = largestUnmappedRegion(m);
  ASSERT_TRUE(got.has_value());
  // Corner-ish cells are near the edge; the best radius: (2,2) → min(√8, 2.5) = 2.5 cells = 5 m.
  EXPECT_DOUBLE_EQ(got->radiusM, 5);
  EXPECT_EQ(got->cell, (Cell{2, 2}));
  expectSame(got, bruteForce(m, {}));
}

TEST(Unmapped, NothingLeft) {
  GridMaps m(GridSpec{0, 0, 1, 3, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != 1 || c != 1) m.visit({r, c}, 0);
  const auto last = largestUnmappedRegion(m);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->cell, (Cell{1, 1}));
  EXPECT_DOUBLE_EQ(last->radiusM, 1.0);
  EXPECT_FALSE(largestUnmappedRegion(m, {{1, 1}}).has_value());
  EXPECT_TRUE(largestUnmappedRegion(m, {{7, 7}}).has_value());  // outside: ignored
  m.visit({1, 1}, 1);
  EXPECT_FALSE(largestUnmappedRegion(m).has_value());
}

TEST(Unmapped, DistanceTransformMatchesBruteForce) {
  std::mt19937 rng(7u);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 17), cols = 1 + static_cast<int>(rng() % 23);
    const auto density = rng() % 5;  // 0: no sites at all
    std::vector<unsigned char> site(static_cast<std::size_t>(rows * cols));
    for (auto& s : site) s = density != 0 && rng() % (4 * density + 1) == 0 ? 1 : 0;
    const auto d = afm::mapping::squaredDistanceTransform(site, rows, cols);
    bool any = std::find(site.begin(), site.end(), 1) != site.end();
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        long long best = -1;
        for (int r2 = 0; r2 < rows; ++r2)
          for (int c2 = 0; c2 < cols; ++c2)
            if (site[static_cast<std::size_t>(r2 * cols + c2)] != 0) {
              const long long v = static_cast<long long>(r - r2) * (r - r2) + static_cast<long long>(c - c2) * (c - c2);
              if (best < 0 || v < best) best = v;
            }
        ASSERT_EQ(d[static_cast<std::size_t>(r * cols + c)], best) << trial << " " << r << "," << c << " any " << any;
      }
    }
  }
}

TEST(Unmapped, RandomMapsMatchBruteForce) {
  std::mt19937 rng(42u);
  for (int trial = 0; trial < 40; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 20), cols = 1 + static_cast<int>(rng() % 25);
    GridMaps m(GridSpec{-50, 30, 2.5, rows, cols});
    const auto density = 1 + rng() % 6;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        if (rng() % (density * 3) == 0) m.visit({r, c}, 0);
    // A visited lawnmower track now and then.
    if (trial % 3 == 0)
      for (int c = 0; c < cols; ++c) m.visit({rows / 2, c}, 1);
    std::vector<Cell> ex;
    if (trial % 2 == 1)
      for (int i = 0; i < 3; ++i) ex.push_back({static_cast<int>(rng() % rows), static_cast<int>(rng() % cols)});
    expectSame(largestUnmappedRegion(m, ex), bruteForce(m, ex));
  }
}

TEST(Unmapped, LargeGridHasTheExpectedRegion) {
  // (Its cost is measured in tests/bench, not asserted here.)
  GridMaps m(GridSpec{0, 0, 10, 200, 200});
  for (int c = 0; c < 200; ++c) m.visit({100, c}, 0);
  for (int r = 0; r < 200; r += 7) m.visit({r, 37}, 0);
  const auto got = largestUnmappedRegion(m);
  ASSERT_TRUE(got.has_value());
  // Below the track (row 100), row 50 is 50.5 cells from the south edge and 50 from the
  // track; the first column 50 cells clear of the column-37 sites is 87.
  EXPECT_EQ(got->cell, (Cell{50, 87}));
  EXPECT_DOUBLE_EQ(got->radiusM, 500);
}

namespace {

// A 10×10 grid of 10 m cells: columns 0..5 visited, 3 m deep in columns 0..2 and 9 m deep
// in columns 3..5, and rows 0..3 of columns 6..9 visited, 3 m deep; free: the 6×4 block of
// rows 4..9, columns 6..9, along the north and east edges.
GridMaps besideMap() {
  GridMaps m(GridSpec{0, 0, 10, 10, 10});
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) {
      if (c >= 6 && r >= 4) continue;
      m.visit({r, c}, 0);
      m.addDepth({r, c}, c >= 3 && c <= 5 ? 9.0 : 3.0);
    }
  }
  return m;
}

}  // namespace

TEST(UnmappedBesideFeature, TheEdgeDoesNotBoundTheCircleAndItsBorderIsOnTheFeaturesSide) {
  const GridMaps m = besideMap();
  // Inside the grid the largest circle is 2 cells: (6, 7), 2 from column 5, 2.5 from the edge.
  ASSERT_TRUE(largestUnmappedRegion(m).has_value());
  EXPECT_DOUBLE_EQ(largestUnmappedRegion(m)->radiusM, 20);
  // Beside a feature deeper than 7 m, bounded by the visited cells alone: (7, 9), (8, 9) and
  // (9, 9) lie 4 cells from column 5 and at least 4 from row 3; the first row-major is
  // (7, 9). Its border (within 5.5 cells) holds more 9 m water (columns 4 and 5) than 3 m
  // water (rows 2 and 3 of columns 6..9).
  const auto deep = largestUnmappedRegionBesideFeature(m, FeatureSide{7, true});
  ASSERT_TRUE(deep.has_value());
  EXPECT_EQ(deep->cell, (Cell{7, 9}));
  EXPECT_DOUBLE_EQ(deep->radiusM, 40);
  EXPECT_DOUBLE_EQ(deep->north, 75);
  EXPECT_DOUBLE_EQ(deep->east, 95);
}

TEST(UnmappedBesideFeature, NoCircleBordersTheOtherSideOrUnknownDepths) {
  const GridMaps m = besideMap();
  // Shallower than 1 m: no visited water is, so no circle qualifies.
  EXPECT_FALSE(largestUnmappedRegionBesideFeature(m, FeatureSide{1, false}).has_value());
  // Deeper than 10 m: none either.
  EXPECT_FALSE(largestUnmappedRegionBesideFeature(m, FeatureSide{10, true}).has_value());
  // Visited but no depth (no return): nothing to judge the border by.
  GridMaps blind(GridSpec{0, 0, 10, 6, 6});
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 6; ++r) blind.visit({r, c}, 0);
  EXPECT_FALSE(largestUnmappedRegionBesideFeature(blind, FeatureSide{7, true}).has_value());
  // An excluded centre is not tried again.
  const auto first = largestUnmappedRegionBesideFeature(m, FeatureSide{7, true});
  ASSERT_TRUE(first.has_value());
  const auto next = largestUnmappedRegionBesideFeature(m, FeatureSide{7, true}, {first->cell});
  ASSERT_TRUE(next.has_value());
  EXPECT_NE(next->cell, first->cell);
  EXPECT_LT(next->radiusM, first->radiusM);
}
