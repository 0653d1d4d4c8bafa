#include "afm/mapping/Candidates.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "afm/core/Error.hpp"

using afm::mapping::CandidateSet;
using afm::mapping::Cell;
using afm::mapping::GridMaps;
using afm::mapping::GridSpec;

namespace {

GridMaps grid(int rows, int cols) {
  return GridMaps(GridSpec{0, 0, 10, rows, cols});
}

std::vector<Cell> block(int r0, int r1, int c0, int c1) {
  std::vector<Cell> out;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) out.push_back({r, c});
  return out;
}

std::vector<Cell> bruteForce(const GridMaps& m, int radius, const std::set<Cell>& excluded) {
  std::vector<Cell> out;
  const GridSpec& s = m.spec();
  for (int r = 0; r < s.rows; ++r) {
    for (int c = 0; c < s.cols; ++c) {
      if (m.visited({r, c}) || excluded.count({r, c}) != 0) continue;
      bool near = false;
      for (int dr = -radius; dr <= radius && !near; ++dr)
        for (int dc = -radius; dc <= radius && !near; ++dc) near = m.isFeature({r + dr, c + dc});
      if (near) out.push_back({r, c});
    }
  }
  return out;
}

}  // namespace

TEST(Candidates, RadiusMustBeOneOrTwo) {
  const GridMaps m = grid(3, 3);
  EXPECT_THROW(CandidateSet(m, 0), afm::UsageError);
  EXPECT_THROW(CandidateSet(m, 3), afm::UsageError);
  EXPECT_NO_THROW(CandidateSet(m, 1));
  EXPECT_NO_THROW(CandidateSet(m, 2));
}

TEST(Candidates, RadiusOneIsTheThreeByThreeBlock) {
  GridMaps m = grid(6, 6);
  CandidateSet cs(m, 1);
  EXPECT_TRUE(cs.empty());
  m.visit({2, 2}, 0);
  m.visit({2, 3}, 1);
  m.addFeature({2, 2}, 7, 0);
  cs.onVisit({2, 2});
  cs.onVisit({2, 3});
  cs.onFeature({2, 2});
  // 3×3 around (2,2) minus the visited (2,2) and (2,3).
  EXPECT_EQ(cs.cells(), (std::vector<Cell>{{1, 1}, {1, 2}, {1, 3}, {2, 1}, {3, 1}, {3, 2}, {3, 3}}));
  EXPECT_EQ(cs.size(), 7u);
  EXPECT_TRUE(cs.contains({1, 3}));
  EXPECT_FALSE(cs.contains({2, 3}));
  EXPECT_FALSE(cs.contains({0, 0}));
  EXPECT_FALSE(cs.contains({-1, 0}));
  m.visit({1, 2}, 2);
  cs.onVisit({1, 2});
  EXPECT_FALSE(cs.contains({1, 2}));
  EXPECT_EQ(cs.size(), 6u);
}

TEST(Candidates, RadiusTwoIsClippedAtTheGridEdge) {
  GridMaps m = grid(4, 5);
  CandidateSet cs(m, 2);
  m.visit({0, 0}, 0);
  m.addFeature({0, 0}, 7, 0);
  cs.onVisit({0, 0});
  cs.onFeature({0, 0});
  auto expected = block(0, 2, 0, 2);
  expected.erase(expected.begin());  // (0,0) is visited
  EXPECT_EQ(cs.cells(), expected);
  // An unvisited feature cell is a candidate itself.
  m.addFeature({3, 4}, 7, 1);
  cs.onFeature({3, 4});
  EXPECT_TRUE(cs.contains({3, 4}));
  EXPECT_TRUE(cs.contains({1, 2}));
  // Rows 1..3 × cols 2..4 join rows 0..2 × cols 0..2 (sharing (1,2) and (2,2)).
  EXPECT_EQ(cs.cells(), (std::vector<Cell>{{0, 1},
                                           {0, 2},
                                           {1, 0},
                                           {1, 1},
                                           {1, 2},
                                           {1, 3},
                                           {1, 4},
                                           {2, 0},
                                           {2, 1},
                                           {2, 2},
                                           {2, 3},
                                           {2, 4},
                                           {3, 2},
                                           {3, 3},
                                           {3, 4}}));
}

TEST(Candidates, ExcludedCellsNeverComeBack) {
  GridMaps m = grid(5, 5);
  CandidateSet cs(m, 1);
  m.addFeature({2, 2}, 7, 0);
  cs.onFeature({2, 2});
  EXPECT_EQ(cs.size(), 9u);
  cs.exclude({1, 1});
  cs.exclude({9, 9});  // outside: ignored
  EXPECT_FALSE(cs.contains({1, 1}));
  EXPECT_TRUE(cs.excluded({1, 1}));
  EXPECT_EQ(cs.size(), 8u);
  m.addFeature({1, 2}, 7, 1);
  cs.onFeature({1, 2});
  cs.onFeature({2, 2});
  EXPECT_FALSE(cs.contains({1, 1}));
  cs.rebuild();
  EXPECT_FALSE(cs.contains({1, 1}));
  EXPECT_EQ(cs.cells(), bruteForce(m, 1, {{1, 1}}));
}

TEST(Candidates, IncrementalEqualsBruteForce) {
  for (int radius : {1, 2}) {
    GridMaps m = grid(12, 9);
    CandidateSet cs(m, radius);
    std::set<Cell> excluded;
    std::mt19937 rng(20240601u + static_cast<unsigned>(radius));
    for (int op = 0; op < 1000; ++op) {
      // Cells a little beyond the grid too, to exercise the clipping.
      const Cell c{static_cast<int>(rng() % 14) - 1, static_cast<int>(rng() % 11) - 1};
      const bool inside = m.spec().contains(c);
      const auto kind = rng() % 10;
      if (kind < 5) {
        if (inside) m.visit(c, op);
        cs.onVisit(c);
      } else if (kind < 9) {
        if (!inside) continue;
        m.addFeature(c, 7, op);
        cs.onFeature(c);
      } else {
        cs.exclude(c);
        if (inside) excluded.insert(c);
      }
      ASSERT_EQ(cs.cells(), bruteForce(m, radius, excluded)) << "radius " << radius << " op " << op;
      ASSERT_EQ(cs.empty(), cs.size() == 0);
    }
    const auto before = cs.cells();
    cs.rebuild();
    EXPECT_EQ(cs.cells(), before);
  }
}

TEST(Candidates, VersionChangesWithTheSet) {
  GridMaps m = grid(3, 3);
  CandidateSet cs(m, 1);
  const auto v0 = cs.version();
  m.addFeature({1, 1}, 7, 0);
  cs.onFeature({1, 1});
  const auto v1 = cs.version();
  EXPECT_GT(v1, v0);
  cs.onFeature({1, 1});  // nothing new
  EXPECT_EQ(cs.version(), v1);
  cs.onVisit({0, 0});
  EXPECT_GT(cs.version(), v1);
}
