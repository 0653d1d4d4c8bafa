// contour comparison on analytic pairs whose distances, completeness and sides are known exactly.
#include "afm/analysis/ContourCompare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "afm/core/Error.hpp"

namespace afm::analysis {
namespace {

Polyline circle(double cx, double cy, double r, int n) {
  Polyline p;
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * std::numbers::pi * (i % n) / n;
    p.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return p;
}

Polyline segment(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y1}};
}

TEST(S44, HorizontalUncertaintyByOrder) {
  EXPECT_DOUBLE_EQ(s44HorizontalUncertaintyM(S44Order::Order1a, 7.0), 5.35);
  EXPECT_DOUBLE_EQ(s44HorizontalUncertaintyM(S44Order::Order1b, 20.0), 6.0);
  EXPECT_DOUBLE_EQ(s44HorizontalUncertaintyM(S44Order::Special, 7.0), 2.0);
  EXPECT_DOUBLE_EQ(s44HorizontalUncertaintyM(S44Order::Exclusive, 7.0), 1.0);
  EXPECT_DOUBLE_EQ(s44HorizontalUncertaintyM(S44Order::Order2, 10.0), 21.0);
  EXPECT_EQ(parseS44Order("1a"), S44Order::Order1a);
  EXPECT_EQ(s44OrderName(parseS44Order("special")), "special");
  try {
    (void)parseS44Order("3");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "s44_order '3' is not an IHO S-44 order; give exclusive, special, 1a, 1b or 2");
  }
}

TEST(Densify, PiecesNoLongerThanTheStepWithTheirLengthsAsWeights) {
  const auto s = densify({segment(0, 0, 10, 0), segment(0, 5, 0, 7.5)}, 1.0);
  ASSERT_EQ(s.size(), 13U);
  EXPECT_DOUBLE_EQ(s[0].first.x, 0.5);
  EXPECT_DOUBLE_EQ(s[0].second, 1.0);
  EXPECT_DOUBLE_EQ(s[10].first.y, 5 + 2.5 / 6);
  EXPECT_DOUBLE_EQ(s[10].second, 2.5 / 3);
}

TEST(Densify, RefusesAStepThatMakesTooManyPointsBeforeCuttingAny) {
  // 1001 m at 0.1 mm: 10 010 000 pieces, just over the limit (a step of 1e-6 m would ask for 1e9).
  try {
    (void)densify({segment(0, 0, 1001, 0)}, 1e-4);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "densify_m is 1e-04, which would cut the 1001 m of lines into 10010000 sample points, more than the "
                 "limit of 10000000; give a densify_m of at least 0.00011 m");
  }
  EXPECT_DOUBLE_EQ(densifyCount({segment(0, 0, 1001, 0)}, 1e-4), 10010000);
  EXPECT_LE(densifyCount({segment(0, 0, 1001, 0)}, 0.00011), static_cast<double>(kMaxDensifySamples));
  EXPECT_DOUBLE_EQ(densifyCount({segment(0, 0, 10, 0), segment(0, 5, 0, 7.5)}, 1.0), 13);
  // A step no finite count holds is refused the same way.
  try {
    (void)densify({segment(0, 0, 1000, 0), segment(0, 0, 0, 3000)}, 1e-300);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "densify_m is 1e-300, which would cut the 4000 m of lines into 4e+303 sample points, more than the "
                 "limit of 10000000; give a densify_m of at least 4e-04 m");
  }
}

TEST(SegmentIndex, AgreesWithBruteForceNearAndFar) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-50, 150);
  std::vector<Polyline> lines;
  for (int i = 0; i < 40; ++i) lines.push_back(segment(u(rng), u(rng), u(rng), u(rng)));
  const SegmentIndex idx(lines);
  std::uniform_real_distribution<double> q(-400, 500);
  for (int i = 0; i < 500; ++i) {
    const double x = q(rng), y = q(rng);
    double best = 1e300;
    for (const auto& l : lines) {
      const double dx = l[1].x - l[0].x, dy = l[1].y - l[0].y;
      const double f = std::clamp(((x - l[0].x) * dx + (y - l[0].y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      best = std::min(best, std::hypot(x - l[0].x - f * dx, y - l[0].y - f * dy));
    }
    EXPECT_NEAR(idx.distance(x, y), best, 1e-9) << x << "," << y;
  }
}

TEST(CompareContours, ConcentricCirclesAreEverywhereTheirRadiusDifferenceApart) {
  // 3600 vertices: the chords stray from the circles by 100·(1 − cos 0.05°) < 0.05 mm.
  const std::vector<Polyline> truth = {circle(500, 800, 100, 3600)};
  const std::vector<Polyline> recon = {circle(500, 800, 103, 3600)};
  CompareOptions o;
  o.levelM = 7;
  o.toleranceM = 3.5;
  const auto r = compareContours(recon, truth, o);
  for (const auto* s : {&r.reconToTruth, &r.truthToRecon}) {
    EXPECT_NEAR(s->meanM, 3.0, 1e-3);
    EXPECT_NEAR(s->medianM, 3.0, 1e-3);
    EXPECT_NEAR(s->p95M, 3.0, 1e-3);
    EXPECT_NEAR(s->maxM, 3.0, 1e-3);
  }
  EXPECT_NEAR(r.hausdorffM, 3.0, 1e-3);
  EXPECT_DOUBLE_EQ(r.truthToRecon.withinShare, 1.0);
  EXPECT_DOUBLE_EQ(r.reconToTruth.withinShare, 1.0);
  EXPECT_NEAR(r.lengthRatio, 1.03, 1e-6);
  EXPECT_FALSE(r.signedAvailable);
  o.toleranceM = 2.5;
  const auto tight = compareContours(recon, truth, o);
  EXPECT_DOUBLE_EQ(tight.truthToRecon.withinShare, 0.0);
  EXPECT_DOUBLE_EQ(tight.reconToTruth.withinShare, 0.0);
}

TEST(CompareContours, ALineAndItsOffsetCopy) {
  CompareOptions o;
  o.toleranceM = 2.5;
  const auto r = compareContours({segment(0, 2, 100, 2)}, {segment(0, 0, 100, 0)}, o);
  EXPECT_DOUBLE_EQ(r.reconToTruth.meanM, 2.0);
  EXPECT_DOUBLE_EQ(r.reconToTruth.p95M, 2.0);
  EXPECT_DOUBLE_EQ(r.truthToRecon.medianM, 2.0);
  EXPECT_DOUBLE_EQ(r.hausdorffM, 2.0);
  EXPECT_EQ(r.reconToTruth.samples, 100U);
  EXPECT_DOUBLE_EQ(r.reconToTruth.lengthM, 100.0);
  EXPECT_DOUBLE_EQ(r.truthToRecon.withinShare, 1.0);
  EXPECT_DOUBLE_EQ(r.lengthRatio, 1.0);
}

TEST(CompareContours, AHalfLengthReconIsHalfCompletePlusTheTolerance) {
  CompareOptions o;
  o.toleranceM = 1.0;
  const auto r = compareContours({segment(0, 0, 50, 0)}, {segment(0, 0, 100, 0)}, o);
  // Truth within 1 m of the recon: x ≤ 51, i.e. 51 m of 100 m.
  EXPECT_DOUBLE_EQ(r.truthToRecon.withinShare, 0.51);
  EXPECT_DOUBLE_EQ(r.reconToTruth.withinShare, 1.0);
  EXPECT_DOUBLE_EQ(r.reconToTruth.maxM, 0.0);
  EXPECT_DOUBLE_EQ(r.truthToRecon.maxM, 50.0);  // the truth's far end
  EXPECT_DOUBLE_EQ(r.hausdorffM, 50.0);
  EXPECT_DOUBLE_EQ(r.lengthRatio, 0.5);
}

TEST(CompareContours, SignedDisplacementFromTheTruthDepth) {
  // The true surface deepens northward: depth = 7 + y, so the 7 m isobath is y = 0 and
  // a recon at y = −2 lies in 5 m of water, on the shoal (unsafe) side.
  CompareOptions o;
  o.levelM = 7;
  o.toleranceM = 1.5;
  o.truthDepth = [](double /*x*/, double y) -> std::optional<double> {
    if (y > 10) return std::nullopt;
    return 7 + y;
  };
  const std::vector<Polyline> recon = {segment(0, -2, 40, -2), segment(0, 3, 60, 3), segment(0, 20, 10, 20)};
  const auto r = compareContours(recon, {segment(0, 0, 100, 0)}, o);
  ASSERT_TRUE(r.signedAvailable);
  EXPECT_EQ(r.shoal.samples, 40U);
  EXPECT_EQ(r.deep.samples, 60U);
  EXPECT_EQ(r.offData, 10U);
  EXPECT_DOUBLE_EQ(r.shoal.meanM, 2.0);
  EXPECT_DOUBLE_EQ(r.deep.p95M, 3.0);
  EXPECT_DOUBLE_EQ(r.shoal.share, 40.0 / 100.0);  // of the recon on the truth's data
  EXPECT_EQ(r.shoalViolations, 40U);
  EXPECT_DOUBLE_EQ(r.shoalViolationLengthM, 40.0);
  o.toleranceM = 2.5;
  EXPECT_EQ(compareContours(recon, {segment(0, 0, 100, 0)}, o).shoalViolations, 0U);
  const auto j = toJson(r);
  EXPECT_EQ(j["signed"]["unsafe_side"], "shoal");
  EXPECT_EQ(j["signed"]["shoal_violations"], 40);
}

TEST(CompareContours, TheReconOffTheTruthsDataIsNotJudged) {
  // The truth has depths only up to y = 10 (a survey's edge); a 10 m piece of the recon at
  // y = 20 lies beyond it, 20 m from the true line that ends there.
  CompareOptions o;
  o.levelM = 7;
  o.toleranceM = 2.5;
  const std::vector<Polyline> recon = {segment(0, -2, 40, -2), segment(0, 3, 60, 3), segment(0, 20, 10, 20)};
  const std::vector<Polyline> truth = {segment(0, 0, 100, 0)};
  // Without the truth's depths every piece is judged: the far one sets the largest distance.
  const auto all = compareContours(recon, truth, o);
  EXPECT_DOUBLE_EQ(all.reconToTruth.lengthM, 110.0);
  EXPECT_DOUBLE_EQ(all.reconToTruth.withinShare, 40.0 / 110.0);
  EXPECT_DOUBLE_EQ(all.reconToTruth.maxM, 20.0);
  EXPECT_EQ(all.offData, 0U);
  EXPECT_TRUE(toJson(all)["recon_off_truth"].is_null());

  o.truthDepth = [](double /*x*/, double y) -> std::optional<double> {
    if (y > 10) return std::nullopt;
    return 7 + y;
  };
  const auto r = compareContours(recon, truth, o);
  EXPECT_DOUBLE_EQ(r.reconToTruth.lengthM, 100.0);
  EXPECT_EQ(r.reconToTruth.samples, 100U);
  EXPECT_DOUBLE_EQ(r.reconToTruth.withinShare, 0.4);  // correctness of the judged 100 m
  EXPECT_DOUBLE_EQ(r.reconToTruth.maxM, 3.0);         // the far piece's ends are not judged either
  EXPECT_DOUBLE_EQ(r.reconToTruth.p95M, 3.0);
  EXPECT_EQ(r.offData, 10U);
  EXPECT_DOUBLE_EQ(r.offTruthLengthM, 10.0);
  EXPECT_DOUBLE_EQ(r.offTruthShare, 10.0 / 110.0);
  // The truth's distances to the recon are the same either way.
  EXPECT_DOUBLE_EQ(r.truthToRecon.p95M, all.truthToRecon.p95M);
  EXPECT_DOUBLE_EQ(r.truthToRecon.withinShare, all.truthToRecon.withinShare);
  const auto j = toJson(r);
  EXPECT_EQ(j["recon_off_truth"]["samples"], 10);
  EXPECT_DOUBLE_EQ(j["recon_off_truth"]["length_m"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["recon_off_truth"]["share"].get<double>(), 0.090909);
  EXPECT_DOUBLE_EQ(j["correctness"].get<double>(), 0.4);
}

TEST(CompareContours, RejectsEmptySetsAndBadSteps) {
  CompareOptions o;
  EXPECT_THROW((void)compareContours({}, {segment(0, 0, 1, 0)}, o), GeometryError);
  EXPECT_THROW((void)compareContours({segment(0, 0, 1, 0)}, {{{0, 0}, {0, 0}}}, o), GeometryError);
  o.densifyM = 0;
  EXPECT_THROW((void)compareContours({segment(0, 0, 1, 0)}, {segment(0, 0, 1, 0)}, o), UsageError);
}

TEST(CompareContours, RefusesAStepThatCutsBothSetsIntoTooManyPoints) {
  // 600 m each at 0.1 mm: 6 million points a set, 12 million together, over the limit of both.
  CompareOptions o;
  o.densifyM = 1e-4;
  try {
    (void)compareContours({segment(0, 0, 600, 0)}, {segment(0, 1, 600, 1)}, o);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "densify_m is 1e-04, which would cut the 1200 m of the recon and the truth into 12000000 sample "
                 "points, more than the limit of 10000000; give a densify_m of at least 0.00012 m");
  }
}

TEST(ClipToRect, CutsSegmentsExactlyAtTheEdges) {
  const Rect r{0, 0, 10, 10};
  // Inside: unchanged, point for point.
  auto c = clipToRect({{{1, 1}, {2, 3}, {4, 4}}}, r);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].size(), 3U);
  EXPECT_DOUBLE_EQ(c[0][1].y, 3.0);
  // One crossing each way.
  c = clipToRect({segment(-5, 5, 15, 5)}, r);
  ASSERT_EQ(c.size(), 1U);
  ASSERT_EQ(c[0].size(), 2U);
  EXPECT_DOUBLE_EQ(c[0][0].x, 0.0);
  EXPECT_DOUBLE_EQ(c[0][1].x, 10.0);
  EXPECT_DOUBLE_EQ(c[0][1].y, 5.0);
  // A diagonal cut at both ends.
  c = clipToRect({segment(-2, -1, 12, 6)}, r);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_DOUBLE_EQ(c[0][0].x, 0.0);
  EXPECT_DOUBLE_EQ(c[0][0].y, 0.0);
  EXPECT_DOUBLE_EQ(c[0][1].x, 10.0);
  EXPECT_DOUBLE_EQ(c[0][1].y, 5.0);
  // A line that leaves and comes back gives one polyline per stay inside.
  c = clipToRect({{{2, 5}, {5, 5}, {5, 15}, {8, 15}, {8, 5}, {9, 5}}}, r);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c[0].size(), 3U);
  EXPECT_DOUBLE_EQ(c[0][2].y, 10.0);
  EXPECT_EQ(c[1].size(), 3U);
  EXPECT_DOUBLE_EQ(c[1][0].x, 8.0);
  EXPECT_DOUBLE_EQ(c[1][0].y, 10.0);
  // Outside, and only touching a corner: nothing.
  EXPECT_TRUE(clipToRect({segment(11, 0, 20, 5)}, r).empty());
  EXPECT_TRUE(clipToRect({segment(12, 0, 20, 0)}, r).empty());  // along an edge's extension
  EXPECT_EQ(clipToRect({segment(2, 0, 8, 0)}, r).size(), 1U);   // on an edge: edges are inside
  EXPECT_TRUE(clipToRect({segment(-5, 5, 5, 15)}, r).empty());  // through the corner (0, 10) only
  EXPECT_THROW((void)clipToRect({segment(0, 0, 1, 1)}, Rect{0, 0, 0, 5}), UsageError);
}

TEST(ClipToRect, ACircleHalfOutsideTheZoneKeepsItsInnerHalf) {
  const auto c = clipToRect({circle(0, 0, 100, 720)}, Rect{0, -200, 300, 200});
  double len = 0;
  for (const auto& l : c) {
    for (std::size_t i = 1; i < l.size(); ++i) len += std::hypot(l[i].x - l[i - 1].x, l[i].y - l[i - 1].y);
    for (const auto& p : l) EXPECT_GE(p.x, 0.0);
  }
  EXPECT_NEAR(len, std::numbers::pi * 100, 0.01);
}

TEST(CompareContours, ACircleHalfOutsideTheZoneIsJudgedOnItsInsideHalf) {
  // The true isobath is a circle of 100 m about the origin; the zone holds its eastern half
  // (x >= 0), and the vehicle mapped exactly that half, 2 m outside the truth.
  const Polyline truth = circle(0, 0, 100, 720);
  Polyline recon;
  for (int i = -180; i <= 180; ++i) {
    const double a = std::numbers::pi / 2 * i / 180.0;
    recon.push_back({102 * std::cos(a), 102 * std::sin(a)});
  }
  CompareOptions o;
  o.toleranceM = 5;
  // Against the whole circle, only the mapped half (and the tolerance past its ends) counts.
  const auto whole = compareContours({recon}, {truth}, o);
  EXPECT_NEAR(whole.truthToRecon.withinShare, 0.5, 0.02);
  // Inside the zone the half is all there is: complete, every distance 2 m.
  const Rect zone{0, -300, 300, 300};
  const auto in = compareContours(clipToRect({recon}, zone), clipToRect({truth}, zone), o);
  EXPECT_DOUBLE_EQ(in.truthToRecon.withinShare, 1.0);
  EXPECT_NEAR(in.truthToRecon.lengthM, std::numbers::pi * 100, 0.01);
  EXPECT_NEAR(in.truthToRecon.p95M, 2.0, 0.01);
  EXPECT_NEAR(in.reconToTruth.p95M, 2.0, 0.01);
}

TEST(CompareContours, AnEmptyReconInTheZoneIsNotComplete) {
  CompareOptions o;
  o.allowEmptyRecon = true;
  const auto r = compareContours({}, {segment(0, 0, 10, 0)}, o);
  EXPECT_DOUBLE_EQ(r.truthToRecon.withinShare, 0.0);
  EXPECT_EQ(r.reconToTruth.samples, 0U);
  EXPECT_TRUE(std::isinf(r.truthToRecon.p95M));
  const auto j = toJson(r);
  EXPECT_DOUBLE_EQ(j["completeness"].get<double>(), 0.0);
  EXPECT_TRUE(nlohmann::json::parse(j.dump())["truth_to_recon"]["p95_m"].is_null());
  EXPECT_EQ(j["recon_to_truth"]["samples"], 0);
  EXPECT_TRUE(j["recon_to_truth"]["p95_m"].is_null());
  EXPECT_TRUE(j["correctness"].is_null());
}

TEST(CompareContours, AReconWhollyOffTheTruthsDataHasNoDistancesToIt) {
  CompareOptions o;
  o.truthDepth = [](double /*x*/, double y) -> std::optional<double> {
    if (y > 10) return std::nullopt;
    return 7 + y;
  };
  const auto r = compareContours({segment(0, 20, 10, 20)}, {segment(0, 0, 100, 0)}, o);
  EXPECT_EQ(r.reconToTruth.samples, 0U);
  EXPECT_DOUBLE_EQ(r.offTruthShare, 1.0);
  EXPECT_DOUBLE_EQ(r.hausdorffM, r.truthToRecon.maxM);
  const auto j = toJson(r);
  EXPECT_TRUE(j["recon_to_truth"]["p95_m"].is_null());
  EXPECT_TRUE(j["correctness"].is_null());
  EXPECT_DOUBLE_EQ(j["recon_off_truth"]["share"].get<double>(), 1.0);
  EXPECT_EQ(j["signed"]["shoal"]["samples"], 0);
  EXPECT_TRUE(j["signed"]["shoal"]["p95_m"].is_null());
  EXPECT_TRUE(j["signed"]["deep"]["mean_m"].is_null());
  // The truth's distances are judged as ever: all of it lies 20 m or more from the recon.
  EXPECT_DOUBLE_EQ(j["completeness"].get<double>(), 0.0);
  EXPECT_NEAR(j["truth_to_recon"]["p95_m"].get<double>(), r.truthToRecon.p95M, 1e-3);
  EXPECT_GE(r.truthToRecon.p95M, 20.0);
}

TEST(ZoneSpec, FourNumbersOrARunDirectory) {
  const auto z = parseZoneSpec("1600, 200,2000,200");
  EXPECT_TRUE(z.runDir.empty());
  EXPECT_DOUBLE_EQ(z.zone.north, 1600);
  EXPECT_DOUBLE_EQ(z.zone.south, 200);
  EXPECT_DOUBLE_EQ(z.zone.east, 2000);
  EXPECT_DOUBLE_EQ(z.zone.west, 200);
  EXPECT_EQ(parseZoneSpec(".").runDir, ".");
  auto message = [](const std::string& text) {
    try {
      (void)parseZoneSpec(text);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("200,1600,2000,200"),
            "zone '200,1600,2000,200' is not a zone: give N,S,E,W with north > south and east > west (m)");
  EXPECT_EQ(message("1600,200,x,200"),
            "zone '1600,200,x,200': 'x' is not a number; give N,S,E,W (the zone's limits in the local frame, m) or "
            "a run directory");
  EXPECT_EQ(message("no_such_run"),
            "zone 'no_such_run' is neither N,S,E,W (four numbers, the zone's limits in the local frame, m) nor a run "
            "directory");
}

}  // namespace
}  // namespace afm::analysis
