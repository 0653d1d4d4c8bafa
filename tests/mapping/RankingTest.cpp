#include "afm/mapping/Ranking.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/Units.hpp"

using afm::degToRad;
using afm::mapping::CandidateSet;
using afm::mapping::Cell;
using afm::mapping::CellOffset;
using afm::mapping::chooseCandidate;
using afm::mapping::GridMaps;
using afm::mapping::GridSpec;
using afm::mapping::RankMethod;

namespace {

// Makes `wanted` exactly the candidate set: each wanted cell becomes an (unvisited)
// feature cell, and every other candidate that brings in is excluded.
void makeCandidates(GridMaps& m, CandidateSet& cs, const std::vector<Cell>& wanted) {
  for (const Cell& c : wanted) {
    m.addFeature(c, 7, 0);
    cs.onFeature(c);
  }
  for (const Cell& c : cs.cells()) {
    if (std::find(wanted.begin(), wanted.end(), c) == wanted.end()) cs.exclude(c);
  }
  std::vector<Cell> sorted = wanted;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(cs.cells(), sorted);
}

// The 5×5 rank block of figure 3-18 as printed (top row = north, X = 0).
constexpr int kFigure318[5][5] = {
    {15, 23, 10, 18, 14}, {19, 7, 2, 6, 22}, {12, 4, 0, 3, 11}, {24, 8, 1, 5, 17}, {16, 20, 9, 21, 13},
};

CellOffset offsetOfRank(const int (&fig)[5][5], int rank) {
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (fig[i][j] == rank) return {2 - i, j - 2};
  return {99, 99};
}

// Exact clockwise rotation by 90°: north → east → south → west.
CellOffset rot90(CellOffset o) {
  return {-o.dCol, o.dRow};
}

// For each rank k, the candidates are the table cells of rank ≥ k around the vehicle's
// cell (plus one far decoy), and the choice must be the rank-k cell.
void expectTableOrder(RankMethod method, double headingRad, const std::array<CellOffset, 24>& expected) {
  for (std::size_t k = 0; k < expected.size(); ++k) {
    GridMaps m(GridSpec{0, 0, 10, 11, 11});
    CandidateSet cs(m, 1);
    const Cell here{5, 5};
    m.visit(here, 0);
    cs.onVisit(here);
    std::vector<Cell> wanted{{0, 10}};  // a decoy outside the 5×5 block
    for (std::size_t j = k; j < expected.size(); ++j)
      wanted.push_back({here.row + expected[j].dRow, here.col + expected[j].dCol});
    makeCandidates(m, cs, wanted);
    const auto got = chooseCandidate(cs, m, method, 55.0, 55.0, headingRad, 1, 1);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, (Cell{here.row + expected[k].dRow, here.col + expected[k].dCol}))
        << afm::mapping::rankMethodName(method) << " heading " << afm::radToDeg(headingRad) << "° rank " << k + 1;
  }
}

}  // namespace

TEST(Ranking, ParseNames) {
  EXPECT_EQ(afm::mapping::parseRankMethod("lookup"), RankMethod::Lookup);
  EXPECT_EQ(afm::mapping::parseRankMethod("directional"), RankMethod::Directional);
  EXPECT_EQ(afm::mapping::parseRankMethod("cost"), RankMethod::Cost);
  EXPECT_THROW(afm::mapping::parseRankMethod("LOOKUP"), afm::UsageError);
  for (auto m : {RankMethod::Lookup, RankMethod::Directional, RankMethod::Cost}) {
    EXPECT_EQ(afm::mapping::parseRankMethod(afm::mapping::rankMethodName(m)), m);
  }
}

TEST(Ranking, LookupTableIsFigure318) {
  for (int rank = 1; rank <= 24; ++rank) {
    EXPECT_EQ(afm::mapping::kLookupTable[static_cast<std::size_t>(rank - 1)], offsetOfRank(kFigure318, rank))
        << "rank " << rank;
  }
}

TEST(Ranking, LookupEveryRank) {
  std::array<CellOffset, 24> expected{};
  for (int rank = 1; rank <= 24; ++rank) expected[static_cast<std::size_t>(rank - 1)] = offsetOfRank(kFigure318, rank);
  expectTableOrder(RankMethod::Lookup, 0.0, expected);
  expectTableOrder(RankMethod::Lookup, degToRad(135), expected);  // heading-independent
}

TEST(Ranking, HeadingOctant) {
  EXPECT_EQ(afm::mapping::headingOctant(0), 0);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(22.4)), 0);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(22.6)), 1);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(90)), 2);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(-10)), 0);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(350)), 0);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(-90)), 6);
  EXPECT_EQ(afm::mapping::headingOctant(degToRad(315 + 360)), 7);
}

TEST(Ranking, DirectionalNorthTableOrder) {
  // Ahead, ahead-right, ahead-left, right, left, behind-right, behind-left, behind.
  const std::array<CellOffset, 8> ring1{{{1, 0}, {1, 1}, {1, -1}, {0, 1}, {0, -1}, {-1, 1}, {-1, -1}, {-1, 0}}};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(afm::mapping::kDirectionalNorthTable[i], ring1[i]);
  EXPECT_EQ(afm::mapping::kDirectionalNorthTable[8], (CellOffset{2, 0}));
  EXPECT_EQ(afm::mapping::kDirectionalNorthTable[23], (CellOffset{-2, 0}));
  // Every cell of the 5×5 block but the centre exactly once.
  std::vector<std::pair<int, int>> seen;
  for (const auto& o : afm::mapping::kDirectionalNorthTable) seen.emplace_back(o.dRow, o.dCol);
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::unique(seen.begin(), seen.end()), seen.end());
  EXPECT_EQ(seen.size(), 24u);
}

TEST(Ranking, DirectionalAtTheCardinalHeadings) {
  std::array<CellOffset, 24> t = afm::mapping::kDirectionalNorthTable;
  expectTableOrder(RankMethod::Directional, 0.0, t);
  // Heading east, written out: ahead (0,1), ahead-right = south-east, ahead-left = north-east, …
  const std::array<CellOffset, 24> east{{
      {0, 1}, {-1, 1}, {1, 1}, {-1, 0}, {1, 0}, {-1, -1}, {1, -1}, {0, -1},  {0, 2},  {-1, 2},  {1, 2},  {-2, 2},
      {2, 2}, {-2, 1}, {2, 1}, {-2, 0}, {2, 0}, {-2, -1}, {2, -1}, {-2, -2}, {2, -2}, {-1, -2}, {1, -2}, {0, -2},
  }};
  for (std::size_t i = 0; i < 24; ++i) EXPECT_EQ(rot90(t[i]), east[i]) << i;
  expectTableOrder(RankMethod::Directional, degToRad(90), east);
  for (auto& o : t) o = rot90(rot90(o));
  expectTableOrder(RankMethod::Directional, degToRad(180), t);
  expectTableOrder(RankMethod::Directional, degToRad(-180), t);
  for (auto& o : t) o = rot90(o);
  expectTableOrder(RankMethod::Directional, degToRad(270), t);
  expectTableOrder(RankMethod::Directional, degToRad(-95), t);  // quantised to 270°
}

TEST(Ranking, DirectionalAt45Degrees) {
  const std::array<CellOffset, 24> ne{{
      {1, 1}, {0, 1},  {1, 0},  {-1, 1}, {1, -1}, {-1, 0}, {0, -1}, {-1, -1}, {2, 2},  {1, 2},   {2, 1},   {0, 2},
      {2, 0}, {-1, 2}, {2, -1}, {-2, 2}, {2, -2}, {-2, 1}, {1, -2}, {-2, 0},  {0, -2}, {-2, -1}, {-1, -2}, {-2, -2},
  }};
  EXPECT_EQ(afm::mapping::directionalTable(degToRad(45)), ne);
  expectTableOrder(RankMethod::Directional, degToRad(45), ne);
  expectTableOrder(RankMethod::Directional, degToRad(50), ne);
}

TEST(Ranking, RotateOffsetWalksTheRing) {
  EXPECT_EQ(afm::mapping::rotateOffset({2, 0}, 1), (CellOffset{2, 2}));
  EXPECT_EQ(afm::mapping::rotateOffset({2, 0}, 2), (CellOffset{0, 2}));
  EXPECT_EQ(afm::mapping::rotateOffset({2, 1}, 1), (CellOffset{1, 2}));
  EXPECT_EQ(afm::mapping::rotateOffset({1, -1}, 1), (CellOffset{1, 0}));
  EXPECT_EQ(afm::mapping::rotateOffset({0, 0}, 3), (CellOffset{0, 0}));
  for (const auto& o : afm::mapping::kDirectionalNorthTable) {
    EXPECT_EQ(afm::mapping::rotateOffset(o, 8), o);
    EXPECT_EQ(afm::mapping::rotateOffset(o, -1), afm::mapping::rotateOffset(o, 7));
    EXPECT_EQ(afm::mapping::rotateOffset(o, 2), rot90(o));
  }
}

TEST(Ranking, NearestCandidateFallback) {
  GridMaps m(GridSpec{0, 0, 10, 12, 12});
  CandidateSet cs(m, 1);
  // Vehicle in cell (2,2); candidates (2,7) and (7,2) are both 5 cells away: row-major wins.
  makeCandidates(m, cs, {{7, 2}, {2, 7}, {9, 9}});
  for (auto method : {RankMethod::Lookup, RankMethod::Directional}) {
    EXPECT_EQ(chooseCandidate(cs, m, method, 25, 25, 0, 1, 1), (Cell{2, 7}));
  }
  makeCandidates(m, cs, {{7, 2}, {2, 7}, {9, 9}, {5, 5}});  // √18 < 5
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Lookup, 25, 25, 0, 1, 1), (Cell{5, 5}));
  EXPECT_EQ(afm::mapping::nearestCandidate(cs, m, {2, 2}), (Cell{5, 5}));
  // From outside the grid (cell (−3, 2)), by cell centres: (2,7) is √50 away, (5,5) √73.
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Directional, -25, 25, 0, 1, 1), (Cell{2, 7}));
  // A table cell beats a nearer-by-nothing far one: put one at rank 24 of the lookup table.
  makeCandidates(m, cs, {{7, 2}, {2, 7}, {9, 9}, {5, 5}, {1, 0}});
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Lookup, 25, 25, 0, 1, 1), (Cell{1, 0}));
}

TEST(Ranking, EmptySetGivesNothing) {
  GridMaps m(GridSpec{0, 0, 10, 5, 5});
  CandidateSet cs(m, 2);
  for (auto method : {RankMethod::Lookup, RankMethod::Directional, RankMethod::Cost}) {
    EXPECT_FALSE(chooseCandidate(cs, m, method, 25, 25, 0, 1, 1).has_value());
  }
  EXPECT_FALSE(afm::mapping::nearestCandidate(cs, m, {2, 2}).has_value());
}

TEST(Ranking, CostWeightsDistanceAgainstTurning) {
  GridMaps m(GridSpec{0, 0, 1, 10, 10});  // 1 m cells
  CandidateSet cs(m, 1);
  // Vehicle at the centre of (4,4) heading north. A: 3 ahead (d² 9, Δψ 0); B: 1 behind
  // (d² 1, Δψ π); C: ahead-right diagonal (d² 2, Δψ π/4).
  const Cell a{7, 4}, b{3, 4}, c{5, 5};
  makeCandidates(m, cs, {a, b, c});
  const double n = 4.5, e = 4.5;
  // 1:1  → A 9, B 4.14, C 2.79: C.
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, n, e, 0, 1, 1), c);
  // 50:1 → A 450, B 53.1, C 100.8: B.
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, n, e, 0, 50, 1), b);
  // 1:50 → A 9, B 158, C 41.3: A.
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, n, e, 0, 1, 50), a);
  // The heading matters: heading south makes B free of turning.
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, n, e, afm::kPi, 1, 50), b);
}

TEST(Ranking, CostWrapsTheTurnAndBreaksTiesRowMajor) {
  GridMaps m(GridSpec{0, 0, 1, 10, 10});
  CandidateSet cs(m, 1);
  const Cell left{5, 3}, right{5, 5};  // bearings 315° and 45° from (4.5, 4.5)
  makeCandidates(m, cs, {left, right});
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, 4.5, 4.5, 0, 1, 1), left);                // exact tie
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, 4.5, 4.5, degToRad(350), 0, 1), left);    // 35° vs 55°
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, 4.5, 4.5, degToRad(10), 0, 1), right);    // 55° vs 35°
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, 4.5, 4.5, degToRad(-190), 0, 1), right);  // = 170°: 125° vs 145°
  // Distance from the position itself, not the cell centre: nearer the right-hand cell.
  EXPECT_EQ(chooseCandidate(cs, m, RankMethod::Cost, 4.5, 4.9, 0, 1, 0), right);
}
