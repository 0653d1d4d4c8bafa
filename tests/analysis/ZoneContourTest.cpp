// Pings turned into a contour the two ways a run's isobath is judged in its zone: chained
// crossings and a TIN of the soundings, on a plane whose isobath is a known straight line.
#include "afm/analysis/ZoneContour.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "afm/core/Error.hpp"

namespace afm::analysis {
namespace {

//! Lanes running east over the plane depth = east / 10 (the 5 m isobath is the line east = 50),
//! `lanes` of them 10 m apart from north 0, a ping every metre.
std::vector<PingSample> lanesOverAPlane(int lanes) {
  std::vector<PingSample> out;
  double t = 0;
  for (int k = 0; k < lanes; ++k) {
    for (int i = 0; i <= 100; ++i) {
      const double east = k % 2 == 0 ? i : 100 - i;
      out.push_back({t, 10.0 * k, east, east / 10.0});
      t += 1;
    }
  }
  return out;
}

double length(const std::vector<Polyline>& lines) {
  double len = 0;
  for (const auto& l : lines) {
    for (std::size_t i = 1; i < l.size(); ++i) len += std::hypot(l[i].x - l[i - 1].x, l[i].y - l[i - 1].y);
  }
  return len;
}

TEST(PingContour, ATinOfLanesOverAPlaneGivesItsStraightIsobath) {
  const auto lines = pingContour(lanesOverAPlane(6), 5.0, ContourFrom::Tin, 30.0);
  ASSERT_FALSE(lines.empty());
  for (const auto& l : lines) {
    for (const auto& p : l) EXPECT_NEAR(p.x, 50.0, 1e-9);  // x = east
  }
  EXPECT_NEAR(length(lines), 50.0, 1e-9);  // from the first lane (north 0) to the last (north 50)
}

TEST(PingContour, EdgelsOfLanesOverAPlaneChainAlongTheIsobath) {
  const auto lines = pingContour(lanesOverAPlane(6), 5.0, ContourFrom::Edgels, 30.0);
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0].size(), 6U);
  for (const auto& p : lines[0]) EXPECT_NEAR(p.x, 50.0, 1e-9);
  // A gap shorter than the lane spacing joins nothing.
  EXPECT_TRUE(pingContour(lanesOverAPlane(6), 5.0, ContourFrom::Edgels, 5.0).empty());
}

TEST(PingContour, NoLineWithoutBothSidesOfTheLevel) {
  EXPECT_TRUE(pingContour(lanesOverAPlane(3), 20.0, ContourFrom::Tin, 30.0).empty());
  EXPECT_TRUE(pingContour(lanesOverAPlane(1), 5.0, ContourFrom::Tin, 30.0).empty());  // one lane: a line, no surface
  EXPECT_TRUE(pingContour({}, 5.0, ContourFrom::Edgels, 30.0).empty());
}

TEST(PingContour, NamesOfTheMethods) {
  EXPECT_EQ(parseContourFrom("tin"), ContourFrom::Tin);
  EXPECT_EQ(contourFromName(parseContourFrom("edgels")), "edgels");
  try {
    (void)parseContourFrom("grid");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "contour_from 'grid' is not a way to contour pings; give edgels or tin");
  }
}

TEST(CompareInZone, TheReconIsJudgedWhereTheTruthHasData) {
  // Six lanes map the 5 m isobath east = 50 from north 0 to 50; the survey behind the truth
  // ends at north 30, where its isobath ends too. The recon's 20 m beyond lie 0 to 20 m from
  // that end: judged against nothing, they are counted apart once the truth's depths are known.
  const Rect zone{0, -10, 100, 60};
  const std::vector<Polyline> truth = {{{50, -10}, {50, 30}}};
  ZoneContourOptions o;
  const auto all = compareInZone(lanesOverAPlane(6), truth, zone, 5.0, 30.0, o);
  EXPECT_NEAR(all.reconLengthM, 50.0, 1e-9);
  EXPECT_GT(all.result.reconToTruth.p95M, 15.0);
  EXPECT_EQ(all.result.offData, 0U);

  o.truthDepth = [](double x, double y) -> std::optional<double> {
    if (y > 30) return std::nullopt;
    return x / 10.0;
  };
  const auto judged = compareInZone(lanesOverAPlane(6), truth, zone, 5.0, 30.0, o);
  EXPECT_NEAR(judged.result.reconToTruth.lengthM, 30.0, 1e-9);
  EXPECT_NEAR(judged.result.reconToTruth.p95M, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(judged.result.reconToTruth.withinShare, 1.0);
  EXPECT_NEAR(judged.result.offTruthShare, 0.4, 1e-9);
  // Completeness is the truth's and does not change.
  EXPECT_DOUBLE_EQ(judged.result.truthToRecon.withinShare, all.result.truthToRecon.withinShare);
}

}  // namespace
}  // namespace afm::analysis
