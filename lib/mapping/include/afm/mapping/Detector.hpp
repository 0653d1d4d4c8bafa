#pragma once
//! The trench_finder feature detector (thesis §3.8, appendix A: detect_type,
//! detect_thresh, dead band, follow_mode): it looks at the filtered bottom depth along
//! the vehicle's track, one sample at a time, and says whether the sample is a feature
//! sample. Depths are metres below the surface (positive down, so "deeper" = larger);
//! positions are the local frame (north, east, metres).

#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <string_view>

#include "afm/core/Units.hpp"

namespace afm::mapping {

//! What makes a sample a feature sample (mission key detect_type).
enum class DetectType {
  Depth,           //!< "depth": a depth threshold (a region deeper than threshM)
  Slope,           //!< "slope": the along-track bottom slope exceeds slopeThreshRad
  Contour,         //!< "contour": the threshM isobath (within the dead band, or crossed)
  DepthRange,      //!< "depth_range": threshM ≤ depth ≤ thresh2M
  ContourOrSlope,  //!< "contour_or_slope": Contour or Slope
  DepthAndSlope,   //!< "depth_and_slope": Depth and Slope
};

//! Parses "depth", "slope", "contour", "depth_range", "contour_or_slope",
//! "depth_and_slope" (exact, lower case); throws afm::UsageError otherwise.
DetectType parseDetectType(std::string_view name);
//! The name parseDetectType accepts for t.
const char* detectTypeName(DetectType t);

//! Contour vs. region search (mission key follow_mode).
enum class FollowMode {
  Contour,        //!< "contour": follow the isobath itself
  Region,         //!< "region": map the whole region deeper than the threshold
  RegionOutside,  //!< "region_outside": map the whole region shallower than the threshold
};

//! Parses "contour", "region", "region_outside"; throws afm::UsageError otherwise.
FollowMode parseFollowMode(std::string_view name);
//! The name parseFollowMode accepts for m.
const char* followModeName(FollowMode m);

//! Detector settings.
struct DetectParams {
  DetectType type = DetectType::Depth;
  double threshM = 0;                                          //!< depth threshold / contour depth (m)
  double thresh2M = std::numeric_limits<double>::quiet_NaN();  //!< upper bound of DepthRange (m); NaN otherwise
  double deadBandM = 0.02;                                     //!< contour dead band δ (m), ≥ 0 (thesis: ±2 cm)
  double slopeThreshRad = degToRad(10.0);                      //!< slope threshold (rad), in (0, π/2)
  double slopeBaselineM = 5.0;  //!< along-track distance the slope is measured over (m), > 0
  FollowMode follow = FollowMode::Contour;
};

//! The detector. Each test, with d the filtered depth of this sample and T = threshM,
//! δ = deadBandM:
//!  - Depth: d > T; with FollowMode::RegionOutside the feature is the shallow side, d < T
//!    (Contour and Region give d > T).
//!  - DepthRange: T ≤ d ≤ thresh2M (the follow mode is ignored).
//!  - Contour, FollowMode::Contour: |d − T| ≤ δ, or the isobath was crossed between the
//!    previous sample d′ and this one ((d′ − T)·(d − T) < 0); at a crossing this sample is
//!    the one reported.
//!    FollowMode::Region: d ≥ T − δ (the region deeper than the isobath, its edge
//!    included). FollowMode::RegionOutside: d ≤ T + δ (the shallower region).
//!  - Slope: the along-track slope atan(|d − d_b| / (s − s_b)) > slopeThreshRad, where s
//!    is the distance run along the track (the sum of the horizontal distances between
//!    successive samples) and b is the latest earlier sample with s − s_b ≥
//!    slopeBaselineM. Until the track since the last reset covers the baseline there is
//!    no slope and the test is false. Cost per sample: O(log h) for h = historySize().
//!  - ContourOrSlope: Contour (with the follow mode) or Slope.
//!  - DepthAndSlope: Depth (with the follow mode) and Slope.
//! A non-finite depth or position counts as a gap: the sample is not a feature and the
//! history is reset.
class FeatureDetector {
 public:
  //! Throws afm::UsageError for inconsistent parameters: a non-finite threshM,
  //! deadBandM < 0, slopeBaselineM ≤ 0, slopeThreshRad outside (0, π/2), or for
  //! DepthRange a thresh2M that is NaN or below threshM.
  explicit FeatureDetector(DetectParams params);
  [[nodiscard]] const DetectParams& params() const { return params_; }

  //! Feeds one sample (position north, east in m; filtered bottom depth in m) and returns
  //! true when it is a feature sample.
  bool update(double north, double east, double filteredDepthM);
  //! Forgets the history (previous sample, slope track), e.g. after a gap in the data.
  void reset();

  //! The along-track slope (rad) computed at the latest update, if the baseline was
  //! covered (computed whatever the type, for logging).
  [[nodiscard]] std::optional<double> lastSlopeRad() const { return lastSlope_; }
  //! The number of samples kept for the slope: those less than a baseline behind the
  //! newest, plus one, with a run of samples at one spot (zero distance run) kept as its
  //! latest only. Bounded by the baseline over the sample spacing, also when standing still.
  [[nodiscard]] std::size_t historySize() const { return history_.size(); }

 private:
  struct Sample {
    double north, east, depthM, alongM;
  };
  [[nodiscard]] bool depthTest(double d) const;
  [[nodiscard]] bool contourTest(double d) const;

  DetectParams params_;
  std::deque<Sample> history_;  // oldest first; at most one sample older than the baseline
  std::optional<double> lastSlope_;
};

}  // namespace afm::mapping
