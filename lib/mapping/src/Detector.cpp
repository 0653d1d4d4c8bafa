#include "afm/mapping/Detector.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::mapping {

DetectType parseDetectType(std::string_view name) {
  if (name == "depth") return DetectType::Depth;
  if (name == "slope") return DetectType::Slope;
  if (name == "contour") return DetectType::Contour;
  if (name == "depth_range") return DetectType::DepthRange;
  if (name == "contour_or_slope") return DetectType::ContourOrSlope;
  if (name == "depth_and_slope") return DetectType::DepthAndSlope;
  throw UsageError("unknown detect type '" + std::string(name) +
                   "' (expected depth, slope, contour, depth_range, contour_or_slope or depth_and_slope)");
}

const char* detectTypeName(DetectType t) {
  switch (t) {
    case DetectType::Depth:
      return "depth";
    case DetectType::Slope:
      return "slope";
    case DetectType::Contour:
      return "contour";
    case DetectType::DepthRange:
      return "depth_range";
    case DetectType::ContourOrSlope:
      return "contour_or_slope";
    case DetectType::DepthAndSlope:
      return "depth_and_slope";
  }
  return "?";
}

FollowMode parseFollowMode(std::string_view name) {
  if (name == "contour") return FollowMode::Contour;
  if (name == "region") return FollowMode::Region;
  if (name == "region_outside") return FollowMode::RegionOutside;
  throw UsageError("unknown follow mode '" + std::string(name) + "' (expected contour, region or region_outside)");
}

const char* followModeName(FollowMode m) {
  switch (m) {
    case FollowMode::Contour:
      return "contour";
    case FollowMode::Region:
      return "region";
    case FollowMode::RegionOutside:
      return "region_outside";
  }
  return "?";
}

FeatureDetector::FeatureDetector(DetectParams params) : params_(params) {
  const DetectParams& p = params_;
  if (!std::isfinite(p.threshM)) throw UsageError("the detection threshold must be a finite depth");
  if (!(p.deadBandM >= 0) || !std::isfinite(p.deadBandM)) {
    throw UsageError("the dead band must be a finite length ≥ 0, not " + formatDouble(p.deadBandM) + " m");
  }
  if (!(p.slopeBaselineM > 0) || !std::isfinite(p.slopeBaselineM)) {
    throw UsageError("the slope baseline must be a positive length, not " + formatDouble(p.slopeBaselineM) + " m");
  }
  if (!(p.slopeThreshRad > 0 && p.slopeThreshRad < kPi / 2)) {
    throw UsageError("the slope threshold must lie strictly between 0 and 90°, not " +
                     formatDouble(radToDeg(p.slopeThreshRad)) + "°");
  }
  if (p.type == DetectType::DepthRange) {
    if (!std::isfinite(p.thresh2M)) throw UsageError("a depth_range detector needs a finite second threshold");
    if (p.thresh2M < p.threshM) {
      throw UsageError("the depth range's upper threshold (" + formatDouble(p.thresh2M) +
                       " m) is less than its lower threshold (" + formatDouble(p.threshM) + " m)");
    }
  }
}

void FeatureDetector::reset() {
  history_.clear();
  lastSlope_.reset();
}

bool FeatureDetector::depthTest(double d) const {
  if (params_.follow == FollowMode::RegionOutside) return d < params_.threshM;
  return d > params_.threshM;
}

bool FeatureDetector::contourTest(double d) const {
  const double t = params_.threshM;
  const double band = params_.deadBandM;
  switch (params_.follow) {
    case FollowMode::Region:
      return d >= t - band;
    case FollowMode::RegionOutside:
      return d <= t + band;
    case FollowMode::Contour:
      break;
  }
  if (std::abs(d - t) <= band) return true;
  if (history_.empty()) return false;
  const double prev = history_.back().depthM;
  return (prev - t) * (d - t) < 0;
}

bool FeatureDetector::update(double north, double east, double filteredDepthM) {
  if (!std::isfinite(north) || !std::isfinite(east) || !std::isfinite(filteredDepthM)) {
    reset();
    return false;
  }
  const double d = filteredDepthM;

  // Along-track slope over the baseline (uses the history before this sample is added).
  const double along = history_.empty() ? 0.0
                                        : history_.back().alongM +
                                              std::hypot(north - history_.back().north, east - history_.back().east);
  lastSlope_.reset();
  // The base of the slope: the latest earlier sample at least a baseline behind. The
  // history is sorted by distance run, so "at least a baseline behind" holds for a prefix.
  const double baseline = params_.slopeBaselineM;
  const auto behind = [&](const Sample& x) { return along - x.alongM >= baseline; };
  const auto firstNear = std::partition_point(history_.begin(), history_.end(), behind);
  if (firstNear != history_.begin()) {
    const Sample& base = *std::prev(firstNear);
    lastSlope_ = std::atan(std::abs(d - base.depthM) / (along - base.alongM));
  }
  const bool slope = lastSlope_ && *lastSlope_ > params_.slopeThreshRad;

  bool feature = false;
  switch (params_.type) {
    case DetectType::Depth:
      feature = depthTest(d);
      break;
    case DetectType::DepthRange:
      feature = d >= params_.threshM && d <= params_.thresh2M;
      break;
    case DetectType::Contour:
      feature = contourTest(d);
      break;
    case DetectType::Slope:
      feature = slope;
      break;
    case DetectType::ContourOrSlope:
      feature = contourTest(d) || slope;
      break;
    case DetectType::DepthAndSlope:
      feature = depthTest(d) && slope;
      break;
  }

  // A sample at the same distance run as a later one can never be the latest base: drop
  // it (this bounds the history while the vehicle stands still).
  if (!history_.empty() && history_.back().alongM == along) history_.pop_back();
  history_.push_back({north, east, d, along});
  // Keep only one sample at least a baseline behind the newest (the latest such).
  while (history_.size() >= 2 && behind(history_[1])) history_.pop_front();
  return feature;
}

}  // namespace afm::mapping
