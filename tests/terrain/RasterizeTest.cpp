// The TIN rasteriser on analytic surfaces: the grid's extent, the depth at each cell centre,
// nodata outside the hull and in masked triangles, and its limits.
#include "afm/terrain/Rasterize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "TerrainTestData.hpp"
#include "afm/core/Error.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {
namespace {

// depth = 8 + 0.04·north − 0.03·east over north ∈ [2.5, 52.5], east ∈ [−7.5, 42.5].
double plane(double n, double e) {
  return 8.0 + 0.04 * n - 0.03 * e;
}
Tin planeTin() {
  return triangulate(test::jitteredGrid(2.5, 52.5, -7.5, 42.5, 2.5, 0.3, 17, plane), DuplicateRule::Shoalest);
}

TEST(Rasterize, GridEdgesLieOnMultiplesOfTheCellAndCoverTheTin) {
  const TinTerrain terrain(planeTin());
  const DepthGrid g = rasterizeTin(terrain, 2.0);
  EXPECT_DOUBLE_EQ(g.southM, 2.0);  // floor(2.5 / 2) · 2
  EXPECT_DOUBLE_EQ(g.westM, -8.0);  // floor(−7.5 / 2) · 2
  EXPECT_DOUBLE_EQ(g.cellM, 2.0);
  EXPECT_EQ(g.rows, 26);  // 2 … 54 covers 52.5
  EXPECT_EQ(g.cols, 26);  // −8 … 44 covers 42.5
  ASSERT_EQ(g.depths.size(), 26U * 26U);
}

TEST(Rasterize, EachCellHoldsThePlaneAtItsCentreAndNodataOutsideTheHull) {
  const TinTerrain terrain(planeTin());
  const DepthGrid g = rasterizeTin(terrain, 2.0);
  // Centres of the last row (north 53) and column (east 43) lie beyond the hull; all others inside.
  std::size_t valid = 0;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const double v = g.depths[static_cast<std::size_t>(r * g.cols + c)];
      const double n = 2.0 + (r + 0.5) * 2.0;
      const double e = -8.0 + (c + 0.5) * 2.0;
      if (r == g.rows - 1 || c == g.cols - 1) {
        EXPECT_TRUE(std::isnan(v)) << r << "," << c;
      } else {
        ++valid;
        EXPECT_NEAR(v, plane(n, e), 1e-9) << r << "," << c;
      }
    }
  }
  EXPECT_EQ(valid, 25U * 25U);
  EXPECT_EQ(g.validCells, valid);
  // The south-west cell, by hand: centre (3, −7) → 8 + 0.12 + 0.21.
  EXPECT_NEAR(g.depths[0], 8.33, 1e-9);
}

TEST(Rasterize, MaskedTrianglesGiveNodata) {
  Tin tin = planeTin();
  // Mask the triangle under the centre of cell (10, 10): north 23, east 13.
  const TinTerrain probe(tin);
  TerrainHint hint;
  const std::int32_t t = probe.locate(23.0, 13.0, hint);
  ASSERT_GE(t, 0);
  tin.mask[static_cast<std::size_t>(t)] = kMaskLongEdge;
  const TinTerrain terrain(std::move(tin));
  const DepthGrid full = rasterizeTin(probe, 2.0);
  const DepthGrid g = rasterizeTin(terrain, 2.0);
  EXPECT_TRUE(std::isnan(g.depths[static_cast<std::size_t>(10 * g.cols + 10)]));
  // Every other cell keeps its value, and only the cells whose centre lies in that triangle change.
  std::size_t lost = 0;
  for (std::size_t i = 0; i < g.depths.size(); ++i) {
    if (std::isnan(full.depths[i])) {
      EXPECT_TRUE(std::isnan(g.depths[i]));
      continue;
    }
    if (std::isnan(g.depths[i])) {
      ++lost;
      TerrainHint h;
      const double n = g.southM + (static_cast<double>(i / 26) + 0.5) * 2.0;
      const double e = g.westM + (static_cast<double>(i % 26) + 0.5) * 2.0;
      EXPECT_EQ(probe.locate(n, e, h), t) << i;
    } else {
      EXPECT_EQ(g.depths[i], full.depths[i]) << i;
    }
  }
  EXPECT_GE(lost, 1U);
  EXPECT_EQ(g.validCells, full.validCells - lost);
}

TEST(Rasterize, RejectsANonPositiveCellSize) {
  const TinTerrain terrain(planeTin());
  for (double bad : {0.0, -1.0, std::nan("")}) {
    try {
      (void)rasterizeTin(terrain, bad);
      FAIL() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("but should be a number greater than 0"), std::string::npos) << e.what();
    }
  }
}

TEST(Rasterize, RefusesARasterOverTheLimitAndNamesACellSizeThatFits) {
  const TinTerrain terrain(planeTin());
  try {
    (void)rasterizeTin(terrain, 2.0, 100);
    FAIL();
  } catch (const UsageError& e) {
    const std::string m = e.what();
    const std::string head =
        "at a cell size of 2 m the raster of the TIN would be 26 × 26 cells, more than the limit of 100; use a cell "
        "size of at least ";
    ASSERT_EQ(m.rfind(head, 0), 0U) << m;
    const double fit = std::stod(m.substr(head.size()));
    const DepthGrid g = rasterizeTin(terrain, fit, 100);
    EXPECT_LE(g.cellCount(), 100U);
    EXPECT_THROW((void)rasterizeTin(terrain, fit - 0.01, 100), UsageError) << fit;
  }
}

TEST(Rasterize, AFullyMaskedTinHasNothingToRasterise) {
  Tin tin = planeTin();
  for (auto& m : tin.mask) m = kMaskExcluded;
  const TinTerrain terrain(std::move(tin));
  EXPECT_THROW((void)rasterizeTin(terrain, 1.0), GeometryError);
}

}  // namespace
}  // namespace afm::terrain
