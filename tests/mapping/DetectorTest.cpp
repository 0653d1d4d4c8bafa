#include "afm/mapping/Detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "afm/core/Error.hpp"

using afm::mapping::DetectParams;
using afm::mapping::DetectType;
using afm::mapping::FeatureDetector;
using afm::mapping::FollowMode;

namespace {

// Feeds depths at 1 m spacing northward and returns the indices of the feature samples.
std::vector<int> fired(FeatureDetector& det, const std::vector<double>& depths) {
  std::vector<int> out;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    if (det.update(static_cast<double>(i), 0.0, depths[i])) out.push_back(static_cast<int>(i));
  }
  return out;
}

DetectParams params(DetectType type, double thresh, FollowMode follow = FollowMode::Contour) {
  DetectParams p;
  p.type = type;
  p.threshM = thresh;
  p.follow = follow;
  return p;
}

const std::vector<double> kContourSeq{6.0, 6.5, 6.75, 7.5, 8.0, 6.0, 7.25, 7.5, 6.5, 6.5};

}  // namespace

TEST(Detector, ParseNames) {
  EXPECT_EQ(afm::mapping::parseDetectType("depth"), DetectType::Depth);
  EXPECT_EQ(afm::mapping::parseDetectType("slope"), DetectType::Slope);
  EXPECT_EQ(afm::mapping::parseDetectType("contour"), DetectType::Contour);
  EXPECT_EQ(afm::mapping::parseDetectType("depth_range"), DetectType::DepthRange);
  EXPECT_EQ(afm::mapping::parseDetectType("contour_or_slope"), DetectType::ContourOrSlope);
  EXPECT_EQ(afm::mapping::parseDetectType("depth_and_slope"), DetectType::DepthAndSlope);
  EXPECT_THROW(afm::mapping::parseDetectType("Depth"), afm::UsageError);
  EXPECT_THROW(afm::mapping::parseDetectType(""), afm::UsageError);
  EXPECT_EQ(afm::mapping::parseFollowMode("contour"), FollowMode::Contour);
  EXPECT_EQ(afm::mapping::parseFollowMode("region"), FollowMode::Region);
  EXPECT_EQ(afm::mapping::parseFollowMode("region_outside"), FollowMode::RegionOutside);
  EXPECT_THROW(afm::mapping::parseFollowMode("inside"), afm::UsageError);
  for (auto t : {DetectType::Depth, DetectType::Slope, DetectType::Contour, DetectType::DepthRange,
                 DetectType::ContourOrSlope, DetectType::DepthAndSlope}) {
    EXPECT_EQ(afm::mapping::parseDetectType(afm::mapping::detectTypeName(t)), t);
  }
  for (auto m : {FollowMode::Contour, FollowMode::Region, FollowMode::RegionOutside}) {
    EXPECT_EQ(afm::mapping::parseFollowMode(afm::mapping::followModeName(m)), m);
  }
}

TEST(Detector, RejectsBadParams) {
  auto p = params(DetectType::DepthRange, 5);
  EXPECT_THROW(FeatureDetector{p}, afm::UsageError);  // thresh2 NaN
  p.thresh2M = 4;
  EXPECT_THROW(FeatureDetector{p}, afm::UsageError);  // thresh2 < thresh
  p.thresh2M = 5;
  EXPECT_NO_THROW(FeatureDetector{p});
  auto q = params(DetectType::Contour, 7);
  q.deadBandM = -0.1;
  EXPECT_THROW(FeatureDetector{q}, afm::UsageError);
  q.deadBandM = 0.02;
  q.slopeBaselineM = 0;
  EXPECT_THROW(FeatureDetector{q}, afm::UsageError);
  q.slopeBaselineM = 5;
  q.slopeThreshRad = 0;
  EXPECT_THROW(FeatureDetector{q}, afm::UsageError);
  q.slopeThreshRad = afm::kPi / 2;
  EXPECT_THROW(FeatureDetector{q}, afm::UsageError);
  q.slopeThreshRad = 0.1;
  q.threshM = NAN;
  EXPECT_THROW(FeatureDetector{q}, afm::UsageError);
}

TEST(Detector, Depth) {
  FeatureDetector det(params(DetectType::Depth, 7));
  EXPECT_EQ(fired(det, {6, 6.9, 7.0, 7.01, 8, 6.5}), (std::vector<int>{3, 4}));
  FeatureDetector region(params(DetectType::Depth, 7, FollowMode::Region));
  EXPECT_EQ(fired(region, {6, 6.9, 7.0, 7.01, 8, 6.5}), (std::vector<int>{3, 4}));
  FeatureDetector outside(params(DetectType::Depth, 7, FollowMode::RegionOutside));
  EXPECT_EQ(fired(outside, {6, 6.9, 7.0, 7.01, 8, 6.5}), (std::vector<int>{0, 1, 5}));
}

TEST(Detector, DepthRange) {
  auto p = params(DetectType::DepthRange, 5);
  p.thresh2M = 7;
  FeatureDetector det(p);
  EXPECT_EQ(fired(det, {4.9, 5, 6, 7, 7.1, 3, 6.5}), (std::vector<int>{1, 2, 3, 6}));
}

TEST(Detector, ContourBandAndCrossings) {
  auto p = params(DetectType::Contour, 7);
  p.deadBandM = 0.25;
  FeatureDetector det(p);
  // 6.75 and 7.25 lie on the band's edges; 6.75→7.5, 8→6 and 7.5→6.5 cross the isobath.
  EXPECT_EQ(fired(det, kContourSeq), (std::vector<int>{2, 3, 5, 6, 8}));
}

TEST(Detector, ContourDefaultDeadBand) {
  FeatureDetector det(params(DetectType::Contour, 7));
  EXPECT_DOUBLE_EQ(det.params().deadBandM, 0.02);
  // 7.01 is inside ±2 cm, 7.03 and 6.97 are not; 7.03 → 6.97 crosses (reported at 6.97);
  // landing exactly on 7 fires by the band, leaving it (7 → 8) is no crossing.
  EXPECT_EQ(fired(det, {7.5, 7.01, 7.03, 6.97, 6.9, 7.0, 8.0}), (std::vector<int>{1, 3, 5}));
}

TEST(Detector, ContourRegionModes) {
  auto p = params(DetectType::Contour, 7, FollowMode::Region);
  p.deadBandM = 0.25;
  FeatureDetector region(p);
  EXPECT_EQ(fired(region, kContourSeq), (std::vector<int>{2, 3, 4, 6, 7}));
  p.follow = FollowMode::RegionOutside;
  FeatureDetector outside(p);
  EXPECT_EQ(fired(outside, kContourSeq), (std::vector<int>{0, 1, 2, 5, 6, 8, 9}));
}

TEST(Detector, ResetAndGapsForgetThePreviousSample) {
  auto p = params(DetectType::Contour, 7);
  FeatureDetector det(p);
  EXPECT_FALSE(det.update(0, 0, 6.0));
  det.reset();
  EXPECT_FALSE(det.update(1, 0, 8.0));  // no crossing against the forgotten 6.0
  EXPECT_TRUE(det.update(2, 0, 6.0));   // but a crossing against 8.0
  EXPECT_FALSE(det.update(3, 0, NAN));  // a gap
  EXPECT_FALSE(det.update(4, 0, 8.0));
  EXPECT_FALSE(det.update(5, 0, 8.0));
  EXPECT_FALSE(det.update(NAN, 0, 6.0));
  EXPECT_FALSE(det.update(6, 0, 6.0));
}

TEST(Detector, SlopeOverTheBaseline) {
  auto p = params(DetectType::Slope, 0);  // threshold unused
  FeatureDetector det(p);                 // 10°, 5 m
  // Slope at sample i: atan(|d_i − d_{i−5}| / 5): 0, 0.1 (5.7°), 0.2 (11.3°), 0.3, 0.3, 0.3, 0.2, 0.1, 0.
  const std::vector<double> d{5, 5, 5, 5, 5, 5, 5.5, 6, 6.5, 6.5, 6.5, 6.5, 6.5, 6.5};
  EXPECT_EQ(fired(det, d), (std::vector<int>{7, 8, 9, 10, 11}));
  ASSERT_TRUE(det.lastSlopeRad().has_value());
  EXPECT_DOUBLE_EQ(*det.lastSlopeRad(), 0.0);
}

TEST(Detector, NoSlopeUntilTheBaselineIsCovered) {
  FeatureDetector det(params(DetectType::Slope, 0));
  EXPECT_EQ(fired(det, {5, 10, 15, 20, 25}), (std::vector<int>{}));
  EXPECT_FALSE(det.lastSlopeRad().has_value());
  EXPECT_TRUE(det.update(5, 0, 30));
  EXPECT_DOUBLE_EQ(*det.lastSlopeRad(), std::atan(25.0 / 5.0));
  det.reset();
  EXPECT_FALSE(det.lastSlopeRad().has_value());
  EXPECT_FALSE(det.update(6, 0, 0));  // history forgotten
  EXPECT_FALSE(det.lastSlopeRad().has_value());
}

TEST(Detector, SlopeUsesDistanceRunAndTheLatestBaseSample) {
  FeatureDetector det(params(DetectType::Slope, 0));
  const double north[] = {0, 2, 4.5, 5.5, 7};
  const double depth[] = {10, 11, 12, 13, 14};
  for (int i = 0; i < 3; ++i) det.update(north[i], 0, depth[i]);
  EXPECT_FALSE(det.lastSlopeRad().has_value());
  det.update(north[3], 0, depth[3]);
  EXPECT_DOUBLE_EQ(*det.lastSlopeRad(), std::atan(3.0 / 5.5));  // base: s = 0
  det.update(north[4], 0, depth[4]);
  EXPECT_DOUBLE_EQ(*det.lastSlopeRad(), std::atan(3.0 / 5.0));  // base: s = 2
  // Distance is run along the track: a diagonal 3-4-5 step, then back (the track doubles back).
  FeatureDetector diag(params(DetectType::Slope, 0));
  diag.update(0, 0, 1);
  diag.update(3, 4, 2);
  EXPECT_DOUBLE_EQ(*diag.lastSlopeRad(), std::atan(1.0 / 5.0));
  diag.update(0, 0, 5);
  EXPECT_DOUBLE_EQ(*diag.lastSlopeRad(), std::atan(3.0 / 5.0));  // base: the (3, 4) sample, 5 m back
}

TEST(Detector, Combinations) {
  // 1 m spacing, 2 m baseline: the slope at i is atan(|d_i − d_{i−2}| / 2) > 10° when the
  // difference exceeds 0.353 m. Slope fires at 3, 4, 5, 7, 8; the contour (7 ± 0.25) at 4, 5, 6.
  const std::vector<double> d{5, 5, 5, 6, 6.75, 6.8, 6.8, 6, 6, 6, 6};
  auto p = params(DetectType::Slope, 7);
  p.deadBandM = 0.25;
  p.slopeBaselineM = 2;
  FeatureDetector slope(p);
  EXPECT_EQ(fired(slope, d), (std::vector<int>{3, 4, 5, 7, 8}));
  p.type = DetectType::Contour;
  FeatureDetector contour(p);
  EXPECT_EQ(fired(contour, d), (std::vector<int>{4, 5, 6}));
  p.type = DetectType::ContourOrSlope;
  FeatureDetector either(p);
  EXPECT_EQ(fired(either, d), (std::vector<int>{3, 4, 5, 6, 7, 8}));
  p.type = DetectType::DepthAndSlope;
  p.threshM = 6.5;  // deeper than 6.5 at 4, 5, 6
  FeatureDetector both(p);
  EXPECT_EQ(fired(both, d), (std::vector<int>{4, 5}));
  p.follow = FollowMode::RegionOutside;  // shallower than 6.5 and sloping: 3, 7, 8
  FeatureDetector bothOutside(p);
  EXPECT_EQ(fired(bothOutside, d), (std::vector<int>{3, 7, 8}));
}

TEST(Detector, HistoryStaysBounded) {
  FeatureDetector still(params(DetectType::Slope, 0));
  for (int i = 0; i < 10000; ++i) still.update(3, 4, 5.0 + (i % 7));
  EXPECT_EQ(still.historySize(), 1u);
  EXPECT_FALSE(still.lastSlopeRad().has_value());
  FeatureDetector dense(params(DetectType::Slope, 0));  // 0.125 m spacing, 5 m baseline
  for (int i = 0; i < 2000; ++i) {
    dense.update(0.125 * i, 0, 5.0);
    ASSERT_LE(dense.historySize(), 41u);
  }
  EXPECT_EQ(dense.historySize(), 41u);  // 40 within the baseline and the base
  // Standing still keeps the latest sample of the spot as the base.
  FeatureDetector det(params(DetectType::Slope, 0));
  det.update(0, 0, 1);
  det.update(0, 0, 2);
  det.update(4, 3, 4);
  EXPECT_DOUBLE_EQ(*det.lastSlopeRad(), std::atan(2.0 / 5.0));
}
