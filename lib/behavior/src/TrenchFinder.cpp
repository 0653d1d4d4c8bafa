#include "afm/behavior/TrenchFinder.hpp"

#include <algorithm>
#include <cmath>

#include "afm/behavior/Basic.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/mapping/Unmapped.hpp"

namespace afm::behavior {
namespace {

std::string at(double n, double e) {
  return "(" + formatFixed(n, 1) + ", " + formatFixed(e, 1) + ")";
}

//! Drops the vertices outside the zone. The zone is convex, so the chords that join the
//! remaining runs stay inside it: a spiral larger than the zone is flown inside it.
Path clipToZone(const Path& path, const Zone& z) {
  std::vector<Point2> kept;
  for (const auto& pt : path.points()) {
    if (z.contains(pt.north, pt.east)) kept.push_back(pt);
  }
  return Path(std::move(kept));
}

double farthestCorner(const Zone& z, Point2 c) {
  double r = 0;
  for (double n : {z.south, z.north}) {
    for (double e : {z.west, z.east}) r = std::max(r, std::hypot(n - c.north, e - c.east));
  }
  return r;
}

}  // namespace

const char* toString(TfState s) {
  switch (s) {
    case TfState::Initialize:
      return "initialize";
    case TfState::Delay:
      return "delay";
    case TfState::Transit:
      return "transit";
    case TfState::Survey:
      return "survey";
    case TfState::Search:
      return "search";
    case TfState::Follow:
      return "follow";
    case TfState::Waypoint:
      return "waypoint";
    case TfState::Boundary:
      return "boundary";
  }
  return "unknown";
}

Point2 defaultSearchStart(const Zone& z) {
  const double height = z.north - z.south, width = z.east - z.west;
  if (width >= height) return {z.south + height / 2, z.west + height / 2};  // east-west zone
  return {z.south + width / 2, z.west + width / 2};                         // north-south zone
}

TrenchFinder::TrenchFinder(int priority, TrenchFinderParams params, RandomStream rng)
    : Behavior("trench_finder", priority),
      p_(std::move(params)),
      rng_(rng),
      maps_(mapping::GridSpec::forZone(p_.zone.south, p_.zone.north, p_.zone.west, p_.zone.east, p_.cellM)),
      detector_(p_.detect),
      candidates_(maps_, p_.adjacencyRadius) {}

void TrenchFinder::enter(TfState s, double t, const std::string& why, std::vector<Event>& events) {
  if (s != state_)
    events.push_back({t, name(), "state", std::string(toString(state_)) + " -> " + toString(s) + ": " + why});
  state_ = s;
}

void TrenchFinder::updateMaps(const Perception& p, bool& newFeatureCell, bool& featureSample) {
  const auto cell = maps_.spec().cellAt(p.north, p.east);
  if (cell && p_.zone.contains(p.north, p.east)) {
    maps_.visit(*cell, p.timeS);
    candidates_.onVisit(*cell);
  }
  if (!p.rawBottomDepthM || !p.bottomDepthM) return;  // no return this ping: nothing to detect
  if (cell) maps_.addDepth(*cell, *p.bottomDepthM);
  featureSample = detector_.update(p.north, p.east, *p.bottomDepthM);
  if (featureSample && cell && p_.zone.contains(p.north, p.east)) {
    const bool known = maps_.isFeature(*cell);
    maps_.addFeature(*cell, *p.bottomDepthM, p.timeS);
    if (!known) {
      candidates_.onFeature(*cell);
      hits_.push_back({p.timeS, static_cast<double>(maps_.featureCellCount())});
      newFeatureCell = true;
    }
  }
}

void TrenchFinder::startSearch(Point2 centre, double radiusM, double t, std::vector<Event>& events,
                               const std::string& why) {
  pattern_.reset();
  reactive_.reset();
  const std::string& m = p_.searchMode;
  Path path;
  if (m == "spiral") {
    path = spiralPath(centre, p_.searchIntervalM, radiusM);
  } else if (m == "lawnmower") {
    const Zone box{std::max(p_.zone.south, centre.north - radiusM), std::min(p_.zone.north, centre.north + radiusM),
                   std::max(p_.zone.west, centre.east - radiusM), std::min(p_.zone.east, centre.east + radiusM)};
    path = lawnmowerPath(box, p_.searchIntervalM, 0, centre);
  } else if (m == "box") {
    path = expandingBoxPath(centre, p_.searchIntervalM, radiusM);
  } else if (m == "wagon_wheel") {
    path = wagonWheelPath(centre, radiusM, 8);
  }
  if (m == "reactive") {
    reactive_ = std::make_unique<ReactiveBehavior>("reactive", priority(), p_.zone, rng_);
  } else {
    path = clipToZone(path, p_.zone);
    if (path.points().size() < 2) path = Path({centre, centre});
    pattern_ = std::make_unique<PathFollower>(std::move(path), p_.lookaheadM);
  }
  searchRadius_ = radiusM;
  enter(TfState::Search, t,
        why + "; " + m + " search about " + at(centre.north, centre.east) + " out to " + formatFixed(radiusM, 0) + " m",
        events);
}

void TrenchFinder::seekNewFeatures(const Perception& p, std::vector<Event>& events) {
  const auto circle = mapping::largestUnmappedRegion(maps_, searched_);
  if (!circle || circle->radiusM < p_.cellM) {
    // Nothing large is left unvisited: wander the zone until a feature turns up.
    pattern_.reset();
    reactive_ = std::make_unique<ReactiveBehavior>("reactive", priority(), p_.zone, rng_);
    enter(TfState::Search, p.timeS, "no candidate and no unmapped region left; reactive search", events);
    return;
  }
  searched_.push_back(circle->cell);
  transitTarget_ = {circle->north, circle->east};
  searchRadius_ = circle->radiusM;
  target_.reset();
  enter(TfState::Transit, p.timeS,
        "no candidate left; to the largest unmapped region at " + at(circle->north, circle->east) + ", radius " +
            formatFixed(circle->radiusM, 0) + " m",
        events);
}

bool TrenchFinder::chooseWaypoint(const Perception& p, std::vector<Event>& events) {
  const auto next = mapping::chooseCandidate(candidates_, maps_, p_.ranking, p.north, p.east, p.headingRad,
                                             p_.costAlpha, p_.costBeta);
  rankedVersion_ = maps_.version();
  if (!next) return false;
  if (!target_ || !(*next == *target_)) {
    target_ = next;
    const auto c = maps_.spec().centre(*next);
    bestDistance_ = std::hypot(c.north - p.north, c.east - p.east);
    bestTime_ = p.timeS;
    (void)events;
  }
  return true;
}

Request TrenchFinder::step(const Perception& p, std::vector<Event>& events) {
  bool newFeatureCell = false, featureSample = false;
  if (p.newPing) updateMaps(p, newFeatureCell, featureSample);
  const bool inside = p_.zone.contains(p.north, p.east);
  const double t = p.timeS;

  if ((state_ == TfState::Follow || state_ == TfState::Waypoint || state_ == TfState::Search) && !inside) {
    beforeBoundary_ = state_;
    enter(TfState::Boundary, t, "left the zone at " + at(p.north, p.east), events);
  }

  Request r;
  switch (state_) {
    case TfState::Initialize:
      enter(TfState::Delay, t, "mission parameters read", events);
      [[fallthrough]];
    case TfState::Delay: {
      if (t < p_.delayS || !p.bottomDepthM) break;  // wait for the filter to fill
      if (p_.surveyIntervalM) {
        pattern_ = std::make_unique<PathFollower>(lawnmowerPath(p_.zone, *p_.surveyIntervalM, 0, {p.north, p.east}),
                                                  p_.lookaheadM);
        enter(TfState::Survey, t, "coarse survey at " + formatFixed(*p_.surveyIntervalM, 0) + " m lanes", events);
        break;
      }
      transitTarget_ = p_.searchStart.value_or(defaultSearchStart(p_.zone));
      searchRadius_ = farthestCorner(p_.zone, transitTarget_);
      enter(TfState::Transit, t, "to the search start " + at(transitTarget_.north, transitTarget_.east), events);
      break;
    }
    case TfState::Transit: {
      if (featureSample && inside) {
        followHeading_ = p.headingRad;
        followMisses_ = 0;
        enter(TfState::Follow, t, "feature detected in transit at " + at(p.north, p.east), events);
        break;
      }
      if (std::hypot(transitTarget_.north - p.north, transitTarget_.east - p.east) <
          std::max(p_.cellM, p_.lookaheadM)) {
        startSearch(transitTarget_, searchRadius_, t, events, "arrived");
        break;
      }
      r.headingRad = bearing(p.north, p.east, transitTarget_.north, transitTarget_.east);
      break;
    }
    case TfState::Survey: {
      r.headingRad = pattern_->heading(p.north, p.east);
      if (pattern_->done()) {
        pattern_.reset();
        if (!candidates_.empty() && chooseWaypoint(p, events)) {
          enter(TfState::Waypoint, t, "coarse survey done; " + std::to_string(candidates_.size()) + " candidates",
                events);
        } else {
          seekNewFeatures(p, events);
        }
      }
      break;
    }
    case TfState::Search: {
      if (featureSample) {
        followHeading_ = p.headingRad;
        followMisses_ = 0;
        enter(TfState::Follow, t, "feature detected at " + at(p.north, p.east), events);
        break;
      }
      if (!candidates_.empty() && chooseWaypoint(p, events)) {
        enter(TfState::Waypoint, t, "candidate cells available", events);
        break;
      }
      if (reactive_) {
        r = reactive_->step(p, events);
        r.depthM.reset();
        r.speedMps.reset();
        break;
      }
      if (!pattern_ || pattern_->done()) {
        events.push_back({t, name(), "pattern_done", "the search covered its area without a feature"});
        seekNewFeatures(p, events);
        break;
      }
      r.headingRad = pattern_->heading(p.north, p.east);
      break;
    }
    case TfState::Follow: {
      // Hold course until the feature is passed (three pings without a feature sample).
      followMisses_ = featureSample ? 0 : followMisses_ + (p.newPing ? 1 : 0);
      if (followMisses_ >= 3) {
        if (chooseWaypoint(p, events)) {
          enter(TfState::Waypoint, t, "feature passed; " + std::to_string(candidates_.size()) + " candidates", events);
        } else {
          seekNewFeatures(p, events);
        }
        break;
      }
      r.headingRad = followHeading_;
      break;
    }
    case TfState::Waypoint: {
      if (newFeatureCell) {
        followHeading_ = p.headingRad;
        followMisses_ = 0;
        enter(TfState::Follow, t, "new feature cell at " + at(p.north, p.east), events);
        r.headingRad = followHeading_;
        break;
      }
      const bool stale = !target_ || !candidates_.contains(*target_) || maps_.version() != rankedVersion_;
      if (stale && !chooseWaypoint(p, events)) {
        target_.reset();
        seekNewFeatures(p, events);
        break;
      }
      const auto c = maps_.spec().centre(*target_);
      const double d = std::hypot(c.north - p.north, c.east - p.east);
      if (d < bestDistance_ - 1.0) {
        bestDistance_ = d;
        bestTime_ = t;
      } else if (t - bestTime_ > p_.trapTimeS) {
        events.push_back({t, name(), "trapped",
                          "no progress towards cell " + at(c.north, c.east) + " for " + formatFixed(p_.trapTimeS, 0) +
                              " s; waypoint dropped"});
        candidates_.exclude(*target_);
        target_.reset();
        break;
      }
      r.headingRad = bearing(p.north, p.east, c.north, c.east);
      break;
    }
    case TfState::Boundary: {
      const Zone inner{p_.zone.south + p_.cellM, p_.zone.north - p_.cellM, p_.zone.west + p_.cellM,
                       p_.zone.east - p_.cellM};
      if (inner.contains(p.north, p.east)) {
        if (!candidates_.empty() && chooseWaypoint(p, events)) {
          enter(TfState::Waypoint, t, "back inside the zone", events);
        } else if (beforeBoundary_ == TfState::Search && (pattern_ || reactive_)) {
          enter(TfState::Search, t, "back inside the zone", events);
        } else {
          seekNewFeatures(p, events);
        }
        break;
      }
      const Point2 c = p_.zone.centre();
      r.headingRad = bearing(p.north, p.east, c.north, c.east);
      break;
    }
  }
  return r;
}

}  // namespace afm::behavior
