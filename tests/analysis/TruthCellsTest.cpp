#include "afm/analysis/TruthCells.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::analysis {
namespace {

using mapping::Cell;
using mapping::GridSpec;

// --- the cone: depth 60 − 2·r around the origin (deepest in the middle), r ≤ 10 m --------
constexpr double kConeRadius = 10.0;
double coneDepth(double r) {
  return 60.0 - 2.0 * r;
}

//! Rings of radius k·0.25 m (k = 1..40) about one point per 0.2 m, plus the apex: every vertex
//! lies exactly on the cone, so the TIN's isobath is a fine polygon close to the circle.
terrain::Tin coneTin() {
  std::vector<terrain::Vertex> pts;
  pts.push_back({0.0, 0.0, coneDepth(0.0)});
  for (int k = 1; k <= 40; ++k) {
    const double r = 0.25 * k;
    const int count = std::max(6, static_cast<int>(std::lround(2.0 * std::numbers::pi * r / 0.2)));
    const double phase = 0.37 * k;
    for (int i = 0; i < count; ++i) {
      const double a = phase + 2.0 * std::numbers::pi * i / count;
      pts.push_back({r * std::sin(a), r * std::cos(a), coneDepth(r)});
    }
  }
  return terrain::triangulate(pts, terrain::DuplicateRule::First);
}

//! 1 m cells, offset from the cone's centre, reaching past the TIN's hull at the corners.
const GridSpec kConeGrid{-11.3, -11.55, 1.0, 23, 23};
//! Chosen (offline scan) so every cell's nearest and farthest distance from the centre is at
//! least 5 cm from the radius: no cell is touched only tangentially or at a corner.
constexpr double kRadius = 7.385;

struct Distances {
  double min = 0;
  double max = 0;
  double centre = 0;
};
Distances distances(const GridSpec& g, Cell c) {
  const double n0 = g.southM + c.row * g.cellM;
  const double n1 = n0 + g.cellM;
  const double e0 = g.westM + c.col * g.cellM;
  const double e1 = e0 + g.cellM;
  const double dn = std::max({n0, 0.0, -n1});
  const double de = std::max({e0, 0.0, -e1});
  Distances d;
  d.min = std::hypot(dn, de);
  for (double n : {n0, n1}) {
    for (double e : {e0, e1}) d.max = std::max(d.max, std::hypot(n, e));
  }
  const auto p = g.centre(c);
  d.centre = std::hypot(p.north, p.east);
  return d;
}

std::set<std::pair<int, int>> flagged(const GridSpec& g, const std::vector<unsigned char>& flags) {
  std::set<std::pair<int, int>> s;
  for (int i = 0; i < static_cast<int>(flags.size()); ++i) {
    if (flags[static_cast<std::size_t>(i)] != 0) {
      const Cell c = g.cellOf(i);
      s.insert({c.row, c.col});
    }
  }
  return s;
}

class ConeTruth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { tin_ = new terrain::Tin(coneTin()); }
  static void TearDownTestSuite() {
    delete tin_;
    tin_ = nullptr;
  }
  static terrain::Tin* tin_;
  const double level_ = coneDepth(kRadius);
};
terrain::Tin* ConeTruth::tin_ = nullptr;

TEST_F(ConeTruth, BruteForceIsRobustForThisTin) {
  // How far the TIN's isobath strays from the true circle: the vertices of the polylines, and
  // the chords between them (a chord of length s sags at most s²/(8r) inside the circle).
  const auto lines = terrain::isolines(*tin_, {level_});
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_TRUE(lines[0].closed);
  double dev = 0;
  double longest = 0;
  const auto& pts = lines[0].points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    dev = std::max(dev, std::abs(std::hypot(pts[i].north, pts[i].east) - kRadius));
    if (i > 0) longest = std::max(longest, std::hypot(pts[i].north - pts[i - 1].north, pts[i].east - pts[i - 1].east));
  }
  const double bound = dev + longest * longest / (8.0 * (kRadius - dev));
  double margin = 1e9;
  for (int i = 0; i < static_cast<int>(kConeGrid.cellCount()); ++i) {
    const Distances d = distances(kConeGrid, kConeGrid.cellOf(i));
    margin = std::min({margin, std::abs(d.min - kRadius), std::abs(d.max - kRadius)});
    // No cell centre lies between the hull's inscribed (10·cos(π/314) ≈ 9.9995 m) and
    // circumscribed circles, so "has data" is "centre within 10 m".
    EXPECT_TRUE(d.centre < 9.999 || d.centre > kConeRadius) << d.centre;
  }
  EXPECT_LT(bound, 0.01);
  EXPECT_GT(margin, 0.05 - 1e-9);
  EXPECT_GT(margin, 2 * bound);
}

TEST_F(ConeTruth, ContourCellsAreTheCellsTheCircleCrosses) {
  const auto flags = trueFeatureCells(*tin_, kConeGrid, level_, TruthMode::Contour);
  ASSERT_EQ(flags.size(), kConeGrid.cellCount());
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i < static_cast<int>(kConeGrid.cellCount()); ++i) {
    const Cell c = kConeGrid.cellOf(i);
    const Distances d = distances(kConeGrid, c);
    if (d.min < kRadius && kRadius < d.max) expected.insert({c.row, c.col});
  }
  EXPECT_GT(expected.size(), 40u);
  EXPECT_EQ(flagged(kConeGrid, flags), expected);
}

TEST_F(ConeTruth, RegionAddsTheDeeperInterior) {
  const auto flags = trueFeatureCells(*tin_, kConeGrid, level_, TruthMode::Region);
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i < static_cast<int>(kConeGrid.cellCount()); ++i) {
    const Cell c = kConeGrid.cellOf(i);
    const Distances d = distances(kConeGrid, c);
    if ((d.min < kRadius && kRadius < d.max) || d.centre < kRadius) expected.insert({c.row, c.col});
  }
  EXPECT_EQ(flagged(kConeGrid, flags), expected);
  // The disc of radius 7.385 holds about π·R² ≈ 171 cell centres.
  EXPECT_GT(expected.size(), 171u);
}

TEST_F(ConeTruth, RegionOutsideAddsTheShallowerRingButNotCellsWithoutData) {
  const terrain::TinTerrain terrain(*tin_);
  const auto flags = trueFeatureCells(terrain, kConeGrid, level_, TruthMode::RegionOutside);
  std::set<std::pair<int, int>> expected;
  std::size_t noData = 0;
  for (int i = 0; i < static_cast<int>(kConeGrid.cellCount()); ++i) {
    const Cell c = kConeGrid.cellOf(i);
    const Distances d = distances(kConeGrid, c);
    if (d.centre > kConeRadius) ++noData;
    if ((d.min < kRadius && kRadius < d.max) || (d.centre > kRadius && d.centre < kConeRadius)) {
      expected.insert({c.row, c.col});
    }
  }
  EXPECT_GT(noData, 50u);  // the grid's corners lie outside the TIN
  EXPECT_EQ(flagged(kConeGrid, flags), expected);
  // The Tin overload gives the same.
  EXPECT_EQ(trueFeatureCells(*tin_, kConeGrid, level_, TruthMode::RegionOutside), flags);
}

TEST_F(ConeTruth, ALevelOutsideTheDataMarksNothingOrEverything) {
  const auto none = trueFeatureCells(*tin_, kConeGrid, 100.0, TruthMode::Contour);
  EXPECT_TRUE(flagged(kConeGrid, none).empty());
  // Every vertex is shallower than 100 m: RegionOutside is every cell with data.
  const auto all = trueFeatureCells(*tin_, kConeGrid, 100.0, TruthMode::RegionOutside);
  const auto inside = flagged(kConeGrid, all);
  for (int i = 0; i < static_cast<int>(kConeGrid.cellCount()); ++i) {
    const Cell c = kConeGrid.cellOf(i);
    EXPECT_EQ(inside.count({c.row, c.col}) == 1, distances(kConeGrid, c).centre < kConeRadius);
  }
}

TEST_F(ConeTruth, AGridOfTooManyCellsIsRefusedBeforeItsFlagsAreAllocated) {
  // A spec made by hand, not by forZone: 2^30 rows and columns, a byte each would be an exabyte.
  const GridSpec huge{-10, -10, 1e-8, 1 << 30, 1 << 30};
  for (const auto mode : {TruthMode::Contour, TruthMode::Region}) {
    EXPECT_EQ(test::messageOf([&] { (void)trueFeatureCells(*tin_, huge, level_, mode); }),
              "the map grid would have too many cells: 1073741824 rows by 1073741824 columns, 1152921504606846976 "
              "cells, more than the limit of 10000000");
  }
  EXPECT_THROW((void)trueFeatureCells(*tin_, huge, level_, TruthMode::Contour), UsageError);
}

// --- a tilted plane: straight isobaths ---------------------------------------------------
terrain::Tin planeTin(double a, double b) {  // depth = 20 + a·east + b·north on [-10, 10]²
  std::vector<terrain::Vertex> pts;
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) pts.push_back({double(i), double(j), 20.0 + a * j + b * i});
  }
  return terrain::triangulate(pts, terrain::DuplicateRule::First);
}

const GridSpec kPlaneGrid{-8.5, -9.25, 1.5, 10, 12};  // north [-8.5, 6.5], east [-9.25, 8.75]

TEST(PlaneTruth, NorthSouthIsobathMarksOneColumn) {
  const terrain::Tin tin = planeTin(0.5, 0.0);
  // depth 22.25 at east = 4.5, which lies in column floor((4.5 + 9.25) / 1.5) = 9.
  const auto contour = trueFeatureCells(tin, kPlaneGrid, 22.25, TruthMode::Contour);
  std::set<std::pair<int, int>> expected;
  for (int r = 0; r < kPlaneGrid.rows; ++r) expected.insert({r, 9});
  EXPECT_EQ(flagged(kPlaneGrid, contour), expected);

  // Deeper lies east: Region is columns 9–11, RegionOutside columns 0–9.
  std::set<std::pair<int, int>> east;
  std::set<std::pair<int, int>> west;
  for (int r = 0; r < kPlaneGrid.rows; ++r) {
    for (int c = 0; c < kPlaneGrid.cols; ++c) (c >= 9 ? east : west).insert({r, c});
    west.insert({r, 9});
  }
  EXPECT_EQ(flagged(kPlaneGrid, trueFeatureCells(tin, kPlaneGrid, 22.25, TruthMode::Region)), east);
  EXPECT_EQ(flagged(kPlaneGrid, trueFeatureCells(tin, kPlaneGrid, 22.25, TruthMode::RegionOutside)), west);
}

TEST(PlaneTruth, ObliqueIsobathMarksAStraightConnectedRun) {
  // depth = 20 + 0.3·east + 0.4·north; the 21.05 m isobath is 0.3·east + 0.4·north = 1.05.
  const terrain::Tin tin = planeTin(0.3, 0.4);
  const auto flags = trueFeatureCells(tin, kPlaneGrid, 21.05, TruthMode::Contour);
  const auto f = [](double n, double e) { return 0.3 * e + 0.4 * n - 1.05; };
  std::set<std::pair<int, int>> expected;
  for (int r = 0; r < kPlaneGrid.rows; ++r) {
    for (int c = 0; c < kPlaneGrid.cols; ++c) {
      double lo = 1e9;
      double hi = -1e9;
      for (int dr = 0; dr <= 1; ++dr) {
        for (int dc = 0; dc <= 1; ++dc) {
          const double v = f(kPlaneGrid.southM + (r + dr) * 1.5, kPlaneGrid.westM + (c + dc) * 1.5);
          ASSERT_GT(std::abs(v), 1e-3);  // no corner on the line
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
      if (lo < 0 && hi > 0) expected.insert({r, c});
    }
  }
  const auto got = flagged(kPlaneGrid, flags);
  EXPECT_EQ(got, expected);
  EXPECT_GE(got.size(), static_cast<std::size_t>(kPlaneGrid.rows));
  // A straight run: sorted by row, each cell is a 4-neighbour of the next.
  std::vector<std::pair<int, int>> run(got.begin(), got.end());
  std::sort(run.begin(), run.end(),
            [](auto a, auto b) { return a.first != b.first ? a.first < b.first : a.second > b.second; });
  for (std::size_t i = 1; i < run.size(); ++i) {
    EXPECT_EQ(std::abs(run[i].first - run[i - 1].first) + std::abs(run[i].second - run[i - 1].second), 1);
  }
}

// --- the traversal itself ------------------------------------------------------------------
TEST(SegmentCells, WalksEveryCellInOrder) {
  const GridSpec g{0, 0, 1, 5, 5};
  // From (north 0.5, east 0.5) to (north 2.5, east 4.5): slope 0.5 crosses x = 1, y = 1, x = 2,
  // x = 3, y = 2, x = 4.
  const std::vector<Cell> expected = {{0, 0}, {0, 1}, {1, 1}, {1, 2}, {1, 3}, {2, 3}, {2, 4}};
  EXPECT_EQ(segmentCells(g, 0.5, 0.5, 2.5, 4.5), expected);
  std::vector<Cell> reversed(expected.rbegin(), expected.rend());
  EXPECT_EQ(segmentCells(g, 2.5, 4.5, 0.5, 0.5), reversed);
}

TEST(SegmentCells, ClipsToTheGridAndHandlesDegenerateSegments) {
  const GridSpec g{10, 20, 2, 3, 3};  // north [10, 16], east [20, 26]
  // A long east-west segment through row 1 far beyond both sides.
  const std::vector<Cell> row1 = {{1, 0}, {1, 1}, {1, 2}};
  EXPECT_EQ(segmentCells(g, 13, -1e6, 13, 1e6), row1);
  EXPECT_TRUE(segmentCells(g, 0, 0, 5, 5).empty());
  EXPECT_EQ(segmentCells(g, 11, 21, 11, 21), (std::vector<Cell>{{0, 0}}));
  // A vertical segment exactly on the boundary east = 22 belongs to the column east of it.
  EXPECT_EQ(segmentCells(g, 10.5, 22, 15.5, 22), (std::vector<Cell>{{0, 1}, {1, 1}, {2, 1}}));
  // Through a corner: the cell across the east-west step comes first.
  EXPECT_EQ(segmentCells(g, 11, 21, 13, 23), (std::vector<Cell>{{0, 0}, {0, 1}, {1, 1}}));
  EXPECT_THROW((void)segmentCells(GridSpec{0, 0, 1, 0, 0}, 0, 0, 1, 1), Error);
}

TEST(SegmentCells, AgreesWithFineSamplingOnRandomSegments) {
  const GridSpec g{-3.3, 7.1, 0.7, 17, 13};
  unsigned state = 12345;
  const auto rnd = [&](double lo, double hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (state >> 8) / 16777216.0;
  };
  for (int k = 0; k < 200; ++k) {
    const double n0 = rnd(-5, 10), e0 = rnd(5, 18), n1 = rnd(-5, 10), e1 = rnd(5, 18);
    const auto cells = segmentCells(g, n0, e0, n1, e1);
    std::set<Cell> got(cells.begin(), cells.end());
    EXPECT_EQ(got.size(), cells.size());  // each once
    // Every sampled point's cell is listed (sampling can miss corner-clipped cells, not add).
    for (int s = 0; s <= 2000; ++s) {
      const double t = s / 2000.0;
      if (auto c = g.cellAt(n0 + t * (n1 - n0), e0 + t * (e1 - e0))) {
        EXPECT_TRUE(got.count(*c) == 1) << "segment " << k << " t " << t;
      }
    }
    // Every listed cell's square (closed, 1e-9 m tolerance) really meets the segment.
    for (const Cell& c : cells) {
      double t0 = 0;
      double t1 = 1;
      const auto clip = [&](double p, double d, double lo, double hi) {
        if (d == 0) return p >= lo && p <= hi;
        double ta = (lo - p) / d;
        double tb = (hi - p) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        return t0 <= t1;
      };
      const double s0 = g.southM + c.row * g.cellM - 1e-9;
      const double w0 = g.westM + c.col * g.cellM - 1e-9;
      EXPECT_TRUE(clip(n0, n1 - n0, s0, s0 + g.cellM + 2e-9) && clip(e0, e1 - e0, w0, w0 + g.cellM + 2e-9))
          << "segment " << k << " cell " << c.row << "," << c.col;
    }
    // A straight segment meets the grid in one piece: consecutive cells are 4-neighbours.
    for (std::size_t i = 1; i < cells.size(); ++i) {
      EXPECT_LE(std::abs(cells[i].row - cells[i - 1].row) + std::abs(cells[i].col - cells[i - 1].col), 1);
    }
  }
}

}  // namespace
}  // namespace afm::analysis
