#include "afm/mapping/Unmapped.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using afm::mapping::Cell;
using afm::mapping::Circle;
using afm::mapping::GridMaps;
using afm::mapping::GridSpec;
using afm::mapping::largestUnmappedRegion;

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
