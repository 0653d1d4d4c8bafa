// afm synth's terrain kinds: the depth at points where it is known in closed form, and the
// shape of the 7 m isobath of the TIN of their soundings.
#include "afm/terrain/Synth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "afm/core/Error.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {
namespace {

const double kTan30 = std::tan(std::numbers::pi / 6);

//! The point `across` metres off the diagonal north = east, through (1000, 1000).
double offDiagonal(const SynthTerrain& t, double across) {
  return t.depth(1000 + across / std::sqrt(2.0), 1000 - across / std::sqrt(2.0));
}

std::vector<Isoline> isobaths(SynthKind kind, double level, double trackSpacingM = 10) {
  SynthOptions o;
  o.kind = kind;
  o.roughnessM = 0;
  o.trackSpacingM = trackSpacingM;
  return isolines(triangulate(synthSoundings(o), DuplicateRule::Shoalest), {level});
}

TEST(Synth, KindsByName) {
  for (const char* k : {"basin", "trench", "ridge", "features", "steep", "rings", "pit"}) {
    EXPECT_EQ(synthKindName(parseSynthKind(k)), k);
  }
  try {
    (void)parseSynthKind("canyon");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "kind 'canyon' is not a synthetic terrain; give basin, trench, ridge, features, steep, rings or pit");
  }
  EXPECT_THROW(SynthTerrain(SynthKind::Pit, 1, -0.1), UsageError);
}

TEST(Synth, TrenchAndRidgeDepthsAcrossTheirAxis) {
  const SynthTerrain trench(SynthKind::Trench, 1, 0);
  EXPECT_DOUBLE_EQ(trench.depth(300, 300), 12.0);
  EXPECT_NEAR(offDiagonal(trench, 45 * std::sqrt(2 * std::log(8.0 / 3.0))), 7.0, 1e-9);
  EXPECT_NEAR(offDiagonal(trench, -600), 4.0, 1e-9);
  const SynthTerrain ridge(SynthKind::Ridge, 1, 0);
  EXPECT_DOUBLE_EQ(ridge.depth(1700, 1700), 3.0);
  EXPECT_NEAR(offDiagonal(ridge, 60 * std::sqrt(2 * std::log(1.8))), 7.0, 1e-9);
  EXPECT_NEAR(offDiagonal(ridge, 700), 12.0, 1e-9);
  EXPECT_EQ(trench.northExtentM(), 2000.0);
  EXPECT_EQ(SynthTerrain(SynthKind::Basin, 1, 0).eastExtentM(), SynthBasin::kEastExtentM);
}

TEST(Synth, SteepWallsAreThirtyDegrees) {
  const SynthTerrain t(SynthKind::Steep, 1, 0);
  EXPECT_DOUBLE_EQ(t.depth(1000, 1000), 14.0);
  EXPECT_DOUBLE_EQ(t.depth(1000, 1149), 14.0);
  EXPECT_NEAR(t.depth(1000 + 150 + 7 / kTan30, 1000), 7.0, 1e-9);
  const double slope = std::atan((t.depth(1000, 1155) - t.depth(1000, 1165)) / 10.0);
  EXPECT_NEAR(slope, std::numbers::pi / 6, 1e-9);
  EXPECT_DOUBLE_EQ(t.depth(1000, 1300), 4.0);
  // The TIN of 5 m survey lines keeps the wall: its 7 m isobath is the circle.
  const auto iso = isobaths(SynthKind::Steep, 7, 5);
  ASSERT_EQ(iso.size(), 1U);
  EXPECT_TRUE(iso[0].closed);
  for (const auto& p : iso[0].points) EXPECT_NEAR(std::hypot(p.north - 1000, p.east - 1000), 150 + 7 / kTan30, 1.5);
}

TEST(Synth, APitsIsobathIsACircle) {
  const SynthTerrain t(SynthKind::Pit, 1, 0);
  const double r7 = 200 * std::sqrt(std::log(8.0 / 3.0));
  EXPECT_DOUBLE_EQ(t.depth(1500, 1500), 12.0);
  EXPECT_NEAR(t.depth(1500 - r7, 1500), 7.0, 1e-9);
  const auto iso = isobaths(SynthKind::Pit, 7);
  ASSERT_EQ(iso.size(), 1U);
  EXPECT_TRUE(iso[0].closed);
  EXPECT_NEAR(iso[0].lengthM, 2 * std::numbers::pi * r7, 5.0);
  for (const auto& p : iso[0].points) EXPECT_NEAR(std::hypot(p.north - 1500, p.east - 1500), r7, 0.5);
}

TEST(Synth, SeparateFeaturesAndManySmallRings) {
  const auto features = isobaths(SynthKind::Features, 7);
  ASSERT_EQ(features.size(), 4U);
  for (const auto& l : features) EXPECT_TRUE(l.closed);
  const auto rings = isobaths(SynthKind::Rings, 7);
  EXPECT_EQ(rings.size(), 16U);
  for (const auto& l : rings) {
    EXPECT_TRUE(l.closed);
    EXPECT_LT(l.lengthM, 300.0);  // small: σ ≤ 30 m, at most 10 m deep
  }
  // The rings move with the seed, the features do not.
  const SynthTerrain a(SynthKind::Rings, 1, 0), b(SynthKind::Rings, 2, 0);
  double differ = 0;
  for (double n = 200; n < 1800; n += 25) {
    for (double e = 200; e < 1800; e += 25) differ = std::max(differ, std::abs(a.depth(n, e) - b.depth(n, e)));
  }
  EXPECT_GT(differ, 1.0);
}

TEST(Synth, RoughnessIsBoundedByItsAmplitude) {
  const SynthTerrain smooth(SynthKind::Trench, 3, 0), rough(SynthKind::Trench, 3, 0.2);
  double largest = 0;
  for (double n = 0; n <= 2000; n += 37) {
    for (double e = 0; e <= 2000; e += 41)
      largest = std::max(largest, std::abs(rough.depth(n, e) - smooth.depth(n, e)));
  }
  EXPECT_GT(largest, 0.02);
  EXPECT_LE(largest, 0.2 * 0.875 + 1e-12);  // octaves of 1/2, 1/4, 1/8 of the amplitude
}

}  // namespace
}  // namespace afm::terrain
