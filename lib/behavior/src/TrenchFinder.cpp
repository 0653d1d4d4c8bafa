#include "afm/behavior/TrenchFinder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "afm/behavior/Basic.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/mapping/Unmapped.hpp"

namespace afm::behavior {
namespace {

//! Drops the vertices outside the zone. The zone is convex, so the chords that join the
//! remaining runs stay inside it: a spiral larger than the zone is flown inside it.
Path clipToZone(const Path& path, const Zone& z) {
  std::vector<Point2> kept;
  for (const auto& pt : path.points()) {
    if (z.contains(pt.north, pt.east)) kept.push_back(pt);
  }
  return Path(std::move(kept));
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

std::vector<double> sweepLaneOffsets(double acrossM, double spacing0M, int level, double minSpacingM) {
  std::vector<double> out;
  if (!(acrossM > 0) || !(spacing0M > 0) || level < 0) return out;
  const double n0 = std::max(1.0, std::round(acrossM / spacing0M));
  const double s0 = acrossM / n0;
  if (level == 0) {
    for (int i = 0; i < static_cast<int>(n0); ++i) out.push_back((i + 0.5) * s0);
    return out;
  }
  const double sk = s0 / std::pow(2.0, level);
  if (sk < minSpacingM) return out;
  // s0/2 + m·sk for odd m: the positions halfway between those of the earlier sets.
  const auto mMin = static_cast<long long>(std::floor(-0.5 * s0 / sk)) - 1;
  const auto mMax = static_cast<long long>(std::ceil((acrossM - 0.5 * s0) / sk)) + 1;
  for (long long m = mMin; m <= mMax; ++m) {
    if (m % 2 == 0) continue;
    const double x = 0.5 * s0 + static_cast<double>(m) * sk;
    if (x > sk / 4 && x < acrossM - sk / 4) out.push_back(x);
  }
  return out;
}

double sweepFirstSpacing(const Zone& zone, double share, double missionTimeS, double speedMps) {
  const double height = zone.north - zone.south, width = zone.east - zone.west;
  const double across = std::min(height, width);
  const double path = share * missionTimeS * speedMps;
  if (!(path > 0) || !(across > 0)) return std::max(across, 1.0);
  return std::min(height * width / path, across);
}

double seekSpacing(double seekSpacingM, double radiusM) {
  return std::max(seekSpacingM, radiusM / 2);
}

std::optional<mapping::FeatureSide> featureSide(const mapping::DetectParams& detect) {
  using mapping::DetectType;
  if (detect.type == DetectType::Slope || detect.type == DetectType::DepthRange) return std::nullopt;
  return mapping::FeatureSide{detect.threshM, detect.follow != mapping::FollowMode::RegionOutside};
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
      maps_(mapping::GridSpec::forZone(p_.zone.south, p_.zone.north, p_.zone.west, p_.zone.east, p_.cellM,
                                       mapping::behaviorGridNames())),
      detector_(p_.detect),
      candidates_(maps_, p_.adjacencyRadius),
      tracker_({p_.detect.threshM, p_.hysteresisM, p_.cellM, p_.trackAngleRad, p_.maxChordM, p_.chordBufferM,
                p_.turnRadiusM}),
      sweepSpacing0_(sweepFirstSpacing(p_.zone, p_.sweepShare, p_.missionTimeS, p_.cruiseSpeedMps)) {}

bool TrenchFinder::nextSweepLevel() {
  const Zone& z = p_.zone;
  const double height = z.north - z.south, width = z.east - z.west;
  const bool northSouth = height >= width;  // lanes along the zone's long axis
  const double across = northSouth ? width : height;
  const std::vector<double> offsets = sweepLaneOffsets(across, sweepSpacing0_, sweepLevel_ + 1, 2 * p_.cellM);
  if (offsets.empty()) return false;
  ++sweepLevel_;
  const double inset = std::min(std::max(p_.cellM, p_.lookaheadM), (northSouth ? height : width) / 4);
  lanes_.clear();
  for (const double x : offsets) {
    Lane l;
    if (northSouth) {
      l.a = {z.south + inset, z.west + x};
      l.b = {z.north - inset, z.west + x};
    } else {
      l.a = {z.south + x, z.west + inset};
      l.b = {z.south + x, z.east - inset};
    }
    lanes_.push_back(l);
  }
  return true;
}

std::optional<std::array<Point2, 2>> TrenchFinder::unvisitedSpan(std::size_t lane, double n, double e) const {
  const Lane& l = lanes_[lane];
  const double len = std::hypot(l.b.north - l.a.north, l.b.east - l.a.east);
  const double step = p_.cellM / 2;
  const int count = std::max(1, static_cast<int>(std::ceil(len / step)));
  int first = -1, last = -1, unvisited = 0;
  for (int k = 0; k <= count; ++k) {
    const double f = static_cast<double>(k) / count;
    const auto c = maps_.spec().cellAt(l.a.north + f * (l.b.north - l.a.north), l.a.east + f * (l.b.east - l.a.east));
    if (!c || maps_.visited(*c)) continue;
    if (first < 0) first = k;
    last = k;
    ++unvisited;
  }
  // Less than a few cells' worth left unvisited: the lane is flown.
  if (first < 0 || unvisited * step < 3 * p_.cellM) return std::nullopt;
  const auto at = [&](int k) {
    const double f = static_cast<double>(k) / count;
    return Point2{l.a.north + f * (l.b.north - l.a.north), l.a.east + f * (l.b.east - l.a.east)};
  };
  Point2 s = at(first), t = at(last);
  if (std::hypot(t.north - n, t.east - e) < std::hypot(s.north - n, s.east - e)) std::swap(s, t);
  return std::array<Point2, 2>{s, t};
}

bool TrenchFinder::resumeSweep(const Perception& p, std::vector<Event>& events, const std::string& why) {
  while (!sweepOver_) {
    std::optional<std::size_t> best;
    std::array<Point2, 2> bestSpan{};
    double bestD = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
      Lane& l = lanes_[i];
      if (l.done) continue;
      const auto span = l.tries >= 3 ? std::nullopt : unvisitedSpan(i, p.north, p.east);
      if (!span) {
        l.done = true;
        continue;
      }
      const double d = std::hypot((*span)[0].north - p.north, (*span)[0].east - p.east);
      if (d < bestD) {
        bestD = d;
        best = i;
        bestSpan = *span;
      }
    }
    if (best) {
      ++lanes_[*best].tries;
      lane_ = best;
      laneSpan_ = bestSpan;
      seeking_ = false;
      holeSeek_ = false;
      pattern_.reset();
      reactive_.reset();
      target_.reset();
      transitTarget_ = bestSpan[0];
      const double height = p_.zone.north - p_.zone.south, width = p_.zone.east - p_.zone.west;
      const double across = std::min(height, width);
      const double spacing = across / std::max(1.0, std::round(across / sweepSpacing0_)) / std::pow(2.0, sweepLevel_);
      enter(TfState::Transit, p.timeS,
            why + "; zone sweep, lanes " + formatFixed(spacing, 0) + " m apart: to the unvisited lane from " +
                positionText(bestSpan[0].north, bestSpan[0].east) + " to " +
                positionText(bestSpan[1].north, bestSpan[1].east),
            events);
      return true;
    }
    if (!nextSweepLevel()) sweepOver_ = true;
  }
  lane_.reset();
  laneSpan_.reset();
  return false;
}

void TrenchFinder::enter(TfState s, double t, const std::string& why, std::vector<Event>& events) {
  if (s != TfState::Search) interrupted_.reset();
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
  if (!p.rawBottomDepthM || !p.bottomDepthM) {  // no return this ping: nothing to detect
    // The detector would put a crossing in the gap at the first return after it; the
    // tracker's bridge places it between the returns on either side instead.
    if (tracker_.noReturn(p.north, p.east)) detector_.reset();
    return;
  }
  if (cell) maps_.addDepth(*cell, *p.bottomDepthM);
  const double thr = p_.detect.threshM;
  const auto ping = tracker_.ping(p.north, p.east, p.timeS, p.headingRad, *p.rawBottomDepthM, *p.bottomDepthM);
  if (ping == ContourTracker::Ping::GapCrossing) {
    const Edgel& e = *tracker_.edgel();
    featureSample = true;
    const auto ec = maps_.spec().cellAt(e.north, e.east);
    if (ec && p_.zone.contains(e.north, e.east) && !maps_.isFeature(*ec) && markFeature(*ec, thr, p.timeS))
      newFeatureCell = true;
    return;
  }
  if (ping == ContourTracker::Ping::Settling) return;
  featureSample = detector_.update(p.north, p.east, *p.bottomDepthM);
  if (featureSample && cell && p_.zone.contains(p.north, p.east) && markFeature(*cell, *p.bottomDepthM, p.timeS))
    newFeatureCell = true;
}

bool TrenchFinder::markFeature(mapping::Cell c, double depthM, double t) {
  const bool known = maps_.isFeature(c);
  maps_.addFeature(c, depthM, t);
  if (known) return false;
  // While tracking, the crossings themselves lead along the contour: the cells around
  // them become candidates only where a run ends without closing on mapped cells.
  if (!(state_ == TfState::Follow && tracks())) candidates_.onFeature(c);
  hits_.push_back({t, static_cast<double>(maps_.featureCellCount())});
  return true;
}

void TrenchFinder::startSearch(Point2 centre, double radiusM, double t, std::vector<Event>& events,
                               const std::string& why) {
  pattern_.reset();
  reactive_.reset();
  lane_.reset();
  laneSpan_.reset();
  interrupted_.reset();
  const std::string& m = p_.searchMode;
  // The first search uses the mission's interval; the searches of unmapped regions for new
  // features use the (coarser) seek spacing, or half their radius, as lane or lap spacing.
  double interval = p_.searchIntervalM;
  if (seeking_) {
    const double lap = seekSpacing(p_.seekSpacingM, radiusM);
    interval = m == "spiral" ? lap / (2 * kPi) : lap;
  }
  Path path;
  if (holeSeek_) {
    path = holePass_;
  } else if (m == "spiral") {
    path = spiralPath(centre, interval, radiusM);
  } else if (m == "lawnmower") {
    const Zone box{std::max(p_.zone.south, centre.north - radiusM), std::min(p_.zone.north, centre.north + radiusM),
                   std::max(p_.zone.west, centre.east - radiusM), std::min(p_.zone.east, centre.east + radiusM)};
    path = lawnmowerPath(box, interval, 0, centre);
  } else if (m == "box") {
    path = expandingBoxPath(centre, interval, radiusM);
  } else if (m == "wagon_wheel") {
    path = wagonWheelPath(centre, radiusM, 8);
  }
  if (m == "reactive" && !holeSeek_) {
    reactive_ = std::make_unique<ReactiveBehavior>("reactive", priority(), p_.zone, rng_);
  } else {
    path = clipToZone(path, p_.zone);
    if (path.points().size() < 2) path = Path({centre, centre});
    pattern_ = std::make_unique<PathFollower>(std::move(path), p_.lookaheadM);
  }
  searchRadius_ = radiusM;
  if (holeSeek_) {
    const Point2 end = holePass_.points().back();
    enter(
        TfState::Search, t,
        why + "; across the hole, " + formatFixed(holePass_.length(), 0) + " m to " + positionText(end.north, end.east),
        events);
    return;
  }
  enter(TfState::Search, t,
        why + "; " + m + " search at " + formatFixed(m == "spiral" ? 2 * kPi * interval : interval, 1) +
            " m spacing about " + positionText(centre.north, centre.east) + " out to " + formatFixed(radiusM, 0) + " m",
        events);
}

void TrenchFinder::seekNewFeatures(const Perception& p, std::vector<Event>& events) {
  // The zone sweep goes on until the first feature is found; then the largest unmapped
  // regions are sought.
  if (p_.zoneSweep && maps_.featureCellCount() == 0 && resumeSweep(p, events, "no candidate left")) return;
  auto circle = mapping::largestUnmappedRegion(maps_, searched_);
  // Once no circle in the zone is two seek laps in radius, the regions seeking new
  // features are small and the rest of the feature found is sought first: unvisited water
  // bordered by water on the feature's side, along the zone's edge too, where no circle
  // inside the zone is large (a strip between a line followed and the edge).
  bool beside = false;
  if (p_.seekBeside && circle && circle->radiusM < 2 * p_.seekSpacingM && maps_.featureCellCount() > 0) {
    if (const auto side = featureSide(p_.detect)) {
      if (auto b = mapping::largestUnmappedRegionBesideFeature(maps_, *side, searched_)) {
        circle = b;
        beside = true;
      }
    }
  }
  // The rest of a contour tracked before, its holes, when one is nearer than that region.
  const double regionM = circle && circle->radiusM >= p_.cellM
                             ? std::hypot(circle->north - p.north, circle->east - p.east)
                             : std::numeric_limits<double>::infinity();
  if (tracks() && seekHole(p, events, regionM)) return;
  if (!circle || circle->radiusM < p_.cellM) {
    // Nothing large is left unvisited: wander the zone until a feature turns up.
    pattern_.reset();
    reactive_ = std::make_unique<ReactiveBehavior>("reactive", priority(), p_.zone, rng_);
    enter(TfState::Search, p.timeS, "no candidate and no unmapped region left; reactive search", events);
    return;
  }
  searched_.push_back(circle->cell);
  transitToSeek(p, events, {circle->north, circle->east}, circle->radiusM, false,
                std::string("no candidate left; to the largest unmapped region ") +
                    (beside ? "beside the feature " : "") + "at " + positionText(circle->north, circle->east) +
                    ", radius " + formatFixed(circle->radiusM, 0) + " m");
}

void TrenchFinder::transitToSeek(const Perception& p, std::vector<Event>& events, Point2 at, double radiusM, bool hole,
                                 const std::string& why) {
  lane_.reset();  // no sweep lane is flown on arrival: the seek's own search is
  laneSpan_.reset();
  target_.reset();
  seeking_ = true;
  holeSeek_ = hole;
  transitTarget_ = at;
  searchRadius_ = radiusM;
  enter(TfState::Transit, p.timeS, why, events);
}

bool TrenchFinder::seekHole(const Perception& p, std::vector<Event>& events, double withinM) {
  const std::vector<ContourHole>& holes = tracker_.holes();
  const auto middle = [](const ContourHole& h) {
    return Point2{(h.a.north + h.b.north) / 2, (h.a.east + h.b.east) / 2};
  };
  holeSought_.resize(holes.size(), 0);
  std::optional<std::size_t> best;
  double bestD = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < holes.size(); ++i) {
    if (holeSought_[i] != 0) continue;
    const ContourHole& h = holes[i];
    const Point2 mid = middle(h);
    // Closed since (a later run marked the cells between its ends), or outside the zone.
    const auto ca = maps_.spec().cellAt(h.a.north, h.a.east), cb = maps_.spec().cellAt(h.b.north, h.b.east);
    bool closed = !p_.zone.contains(mid.north, mid.east);
    for (const double f : {0.35, 0.5, 0.65}) {
      const auto c = maps_.spec().cellAt(h.a.north + f * (h.b.north - h.a.north), h.a.east + f * (h.b.east - h.a.east));
      if (c && !(ca && *c == *ca) && !(cb && *c == *cb) && maps_.isFeature(*c)) closed = true;
    }
    if (closed) {
      holeSought_[i] = 1;
      continue;
    }
    const double d = std::hypot(mid.north - p.north, mid.east - p.east);
    if (d < bestD && d < withinM) {
      bestD = d;
      best = i;
    }
  }
  if (!best) return false;
  holeSought_[*best] = 1;
  const ContourHole& h = holes[*best];
  const double len = std::hypot(h.b.north - h.a.north, h.b.east - h.a.east);  // > max_chord
  pattern_.reset();
  reactive_.reset();
  // One pass straight across the hole's chord through its middle, from the side the vehicle
  // comes from: the contour that joins the hole's ends crosses it. It reaches half the hole's
  // length to either side, and at least the overdue distance, past a steep wall's blind band
  // and the depth filter's lag (a spiral out to half the hole's length, at the seek's laps,
  // was a short arc beside the middle that seldom crossed the contour).
  const Point2 mid = middle(h);
  const double reach = std::max(len / 2, tracker_.overdueM());
  Point2 across{-(h.b.east - h.a.east) / len, (h.b.north - h.a.north) / len};
  if (across.north * (p.north - mid.north) + across.east * (p.east - mid.east) < 0) {
    across = {-across.north, -across.east};
  }
  passHole_ = h;
  holePass_ = clipSegmentToZone({mid.north + reach * across.north, mid.east + reach * across.east},
                                {mid.north - reach * across.north, mid.east - reach * across.east}, p_.zone);
  transitToSeek(p, events, holePass_.points().front(), reach, true,
                "no candidate left; to the hole of " + formatFixed(len, 0) + " m in the contour tracked between " +
                    positionText(h.a.north, h.a.east) + " and " + positionText(h.b.north, h.b.east) +
                    ", to cross it through its middle");
  return true;
}

bool TrenchFinder::nearMiss(const Perception& p, std::vector<Event>& events) {
  const bool searching =
      (state_ == TfState::Search && pattern_ && !interrupted_) || (state_ == TfState::Transit && !tracker_.reverseTo());
  if (!tracks() || !searching || !p.bottomDepthM || !p_.zone.contains(p.north, p.east)) {
    cue_.have = false;
    return false;
  }
  const double a = std::abs(*p.bottomDepthM - p_.detect.threshM);
  const double ds = cue_.have ? std::hypot(p.north - cue_.lastN, p.east - cue_.lastE) : 0;
  cue_.lastN = p.north;
  cue_.lastE = p.east;
  const auto restart = [&] {
    cue_.minM = a;
    cue_.minAt = {p.north, p.east};
    cue_.sinceMinM = 0;
    cue_.base0M = cue_.baseM;
    cue_.dev0M = cue_.devM;
    cue_.runM = 0;
    cue_.profile.assign(1, {0.0, a});
  };
  if (!cue_.have) {
    // A fresh start on every search or transit: the means settle over the first half of
    // their length before a near miss is judged.
    cue_.have = true;
    cue_.baseM = a;
    cue_.devM = 0;
    cue_.sinceEntryM = 0;
    restart();
    return false;
  }
  constexpr double kBaseM = 200;     // the running means' length of track
  constexpr double kFraction = 0.3;  // a near miss came at least this share of the way
  constexpr double kLeastM = 0.5;    // ... and at least this far (m)
  constexpr double kStandsOut = 10;  // ... and this many times the terrain's usual deviation
  cue_.runM += ds;
  cue_.sinceEntryM += ds;
  cue_.profile.push_back({cue_.runM, a});
  const double w = std::min(1.0, ds / kBaseM);
  cue_.devM += (std::abs(a - cue_.baseM) - cue_.devM) * w;
  cue_.baseM += (a - cue_.baseM) * w;
  if (a < cue_.minM) {
    cue_.minM = a;
    cue_.minAt = {p.north, p.east};
    cue_.sinceMinM = 0;
    return false;
  }
  cue_.sinceMinM += ds;
  if (cue_.sinceMinM < 2 * p_.cellM) return false;
  // Past the closest approach by two cells.
  const Point2 at = cue_.minAt;
  const double minM = cue_.minM, base = cue_.base0M, dev = cue_.dev0M;
  // The anomaly's width along the track, at half its depth: a near miss of a feature
  // narrower than a few searches' laps; a broad one is the lanes' and seeks' to find.
  const double half = base - (base - minM) / 2;
  double from = cue_.runM, to = 0;
  for (const auto& [runM, aM] : cue_.profile) {
    if (aM <= half) {
      from = std::min(from, runM);
      to = std::max(to, runM);
    }
  }
  const double widthM = to - from;
  const bool settled = cue_.sinceEntryM - (cue_.runM - from) >= kBaseM / 2;  // before the stretch's dip
  restart();
  if (!settled) return false;
  if (!(base - minM >= std::max(kLeastM, kStandsOut * dev) && minM <= (1 - kFraction) * base)) return false;
  const double radius = 4 * p_.cellM;
  if (widthM > 2 * radius) return false;
  for (const Point2& q : cuesSearched_) {
    if (std::hypot(q.north - at.north, q.east - at.east) < radius) return false;
  }
  // Not beside a feature already mapped.
  for (int dr = -3; dr <= 3; ++dr) {
    for (int dc = -3; dc <= 3; ++dc) {
      const auto c = maps_.spec().cellAt(at.north + dr * p_.cellM, at.east + dc * p_.cellM);
      if (c && maps_.isFeature(*c)) return false;
    }
  }
  cuesSearched_.push_back(at);
  // What it interrupts goes on after it, unless it finds a feature.
  interrupted_ =
      Interrupted{state_, transitTarget_, searchRadius_, seeking_, holeSeek_, lane_, laneSpan_, std::move(pattern_)};
  lane_.reset();
  laneSpan_.reset();
  target_.reset();
  reactive_.reset();
  seeking_ = false;
  holeSeek_ = false;
  pattern_ = std::make_unique<PathFollower>(clipToZone(spiralPath(at, 2 * p_.cellM / (2 * kPi), radius), p_.zone),
                                            p_.lookaheadM);
  searchRadius_ = radius;
  const std::string why = "the depth came to within " + formatFixed(minM, 1) + " m of the level at " +
                          positionText(at.north, at.east) + " (" + formatFixed(base, 1) +
                          " m along the track before); spiral search at " + formatFixed(2 * p_.cellM, 0) +
                          " m spacing out to " + formatFixed(radius, 0) + " m";
  events.push_back({p.timeS, name(), "near_miss", why});
  enter(TfState::Search, p.timeS, "near miss: " + why, events);
  return true;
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

bool TrenchFinder::tracks() const {
  const auto type = p_.detect.type;
  return p_.contourTracking && p_.detect.follow == mapping::FollowMode::Contour &&
         (type == mapping::DetectType::Contour || type == mapping::DetectType::ContourOrSlope);
}

std::optional<mapping::Cell> TrenchFinder::markContourCell(double n, double e, double t) {
  const auto c = maps_.spec().cellAt(n, e);
  if (!c || !p_.zone.contains(n, e) || maps_.isFeature(*c)) return std::nullopt;
  markFeature(*c, p_.detect.threshM, t);  // tracking: no candidates
  return c;
}

bool TrenchFinder::mappedBefore(double n, double e, double t) const {
  const auto c = maps_.spec().cellAt(n, e);
  return c && maps_.isFeature(*c) && maps_.firstFeatureS(*c) < t;
}

double TrenchFinder::startCost(double n, double e) const {
  const auto c = maps_.spec().cellAt(n, e);
  if (!c || !p_.zone.contains(n, e)) return 3;
  if (maps_.isFeature(*c)) return 2;
  if (maps_.visited(*c)) return 1;
  return 0;
}

void TrenchFinder::startTrack(const Perception& p, std::vector<Event>& events, const std::string& why, bool reversed) {
  events.push_back(
      {p.timeS, name(), "track", tracker_.start(*this, p.north, p.east, p.timeS, p.headingRad, why, reversed)});
}

void TrenchFinder::joinSoughtHole(double t) {
  // A run begun on the way to a hole or on the pass across it: its first crossing joins
  // the hole's ends it lies within the chord of. The seek is over either way.
  if (!holeSeek_) return;
  tracker_.joinHole(*this, passHole_, t);
  holeSeek_ = false;
}

bool TrenchFinder::onPass() const {
  return state_ == TfState::Transit && passTarget_ && passTarget_->north == transitTarget_.north &&
         passTarget_->east == transitTarget_.east;
}

bool TrenchFinder::passAcross(const Perception& p, std::vector<Event>& events, const std::vector<Edgel>& line) {
  const auto side = featureSide(p_.detect);
  if (!side || line.size() < 3) return false;
  // A line long enough that its chord gives its direction: longer than a hole may be.
  const Edgel& a = line.front();
  const Edgel& b = line.back();
  const double span = std::hypot(b.north - a.north, b.east - a.east);
  if (span < tracker_.holeMaxM()) return false;
  // The line's middle, halfway along its crossings.
  std::vector<double> along(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i)
    along[i] = along[i - 1] + std::hypot(line[i].north - line[i - 1].north, line[i].east - line[i - 1].east);
  const auto k =
      static_cast<std::size_t>(std::lower_bound(along.begin(), along.end(), along.back() / 2) - along.begin());
  const Point2 mid{line[k].north, line[k].east};
  for (const Point2& q : passedFrom_) {
    if (std::hypot(q.north - mid.north, q.east - mid.east) < tracker_.holeMaxM()) return false;
  }
  // Across the chord, towards the feature's side: each crossing's heading went into the deep
  // side or out of it.
  Point2 n{-(b.east - a.east) / span, (b.north - a.north) / span};
  double deepward = 0;
  for (const Edgel& e : line) {
    const double across = std::cos(e.headingRad) * n.north + std::sin(e.headingRad) * n.east;
    deepward += e.toDeep ? across : -across;
  }
  if ((deepward < 0) == side->deeper) n = {-n.north, -n.east};
  // To the zone's edge, unless a feature cell lies on the way (the far side is mapped) or
  // the vehicle has been over most of it.
  int cells = 0, unvisited = 0;
  std::optional<mapping::Cell> last;
  Point2 end = mid;
  for (double s = 2 * p_.cellM;; s += p_.cellM / 2) {
    const Point2 q{mid.north + s * n.north, mid.east + s * n.east};
    const auto c = maps_.spec().cellAt(q.north, q.east);
    if (!c || !p_.zone.contains(q.north, q.east)) break;
    if (maps_.isFeature(*c)) return false;
    if (!last || !(*c == *last)) {
      ++cells;
      unvisited += maps_.visited(*c) ? 0 : 1;
      last = c;
    }
    end = q;
  }
  if (cells < 3 || 2 * unvisited < cells) return false;
  passedFrom_.push_back(mid);
  passTarget_ = end;
  passLine_ = line;
  lane_.reset();
  laneSpan_.reset();
  target_.reset();
  seeking_ = false;
  holeSeek_ = false;
  pattern_.reset();
  reactive_.reset();
  transitTarget_ = end;
  enter(TfState::Transit, p.timeS,
        "across the feature's side from the middle of the line followed out of the zone, " +
            positionText(mid.north, mid.east) + ", to " + positionText(end.north, end.east),
        events);
  return true;
}

void TrenchFinder::endTrack(const Perception& p, std::vector<Event>& events, const std::string& why, bool closed) {
  const ContourTracker::Ended ended = tracker_.end(closed, why);
  for (const mapping::Cell& c : ended.around) candidates_.onFeature(c);
  events.push_back({p.timeS, name(), "track_end", ended.text});
  // (A run that reaches the zone's edge does not end here: step() sends it back to where
  // it began.)
  if (passDue_) {
    passDue_ = false;
    if (passAcross(p, events, leftLine_)) return;
  }
  if (!candidates_.empty() && chooseWaypoint(p, events)) {
    enter(TfState::Waypoint, p.timeS, why + "; " + std::to_string(candidates_.size()) + " candidates", events);
  } else {
    seekNewFeatures(p, events);
  }
}

Request TrenchFinder::trackStep(const Perception& p, std::vector<Event>& events, bool newFeatureCell) {
  if (newFeatureCell) tracker_.newCell(maps_.spec().cellAt(p.north, p.east));
  const ContourTracker::Step s = tracker_.step(*this, p.timeS, p.headingRad, p.bottomDepthM);
  if (s.end == ContourTracker::End::Closed) {
    endTrack(p, events, "the contour ahead is mapped already", true);
  } else if (s.end == ContourTracker::End::Lost) {
    endTrack(p, events, "lost the contour (no crossing for " + formatFixed(tracker_.sinceEdgelM(), 0) + " m)", false);
  }
  Request r;
  r.headingRad = s.headingRad;
  return r;
}

Request TrenchFinder::inDelay(const Perception& p, std::vector<Event>& events) {
  Request r;
  const double t = p.timeS;
  if (t < p_.delayS || !p.bottomDepthM) return r;  // wait for the filter to fill
  if (p_.surveyIntervalM) {
    pattern_ = std::make_unique<PathFollower>(lawnmowerPath(p_.zone, *p_.surveyIntervalM, 0, {p.north, p.east}),
                                              p_.lookaheadM);
    enter(TfState::Survey, t, "coarse survey at " + formatFixed(*p_.surveyIntervalM, 0) + " m lanes", events);
    return r;
  }
  if (p_.zoneSweep && resumeSweep(p, events, "mission parameters read")) return r;
  transitTarget_ = p_.searchStart.value_or(defaultSearchStart(p_.zone));
  searchRadius_ = p_.zone.farthestCornerFrom(transitTarget_);
  enter(TfState::Transit, t, "to the search start " + positionText(transitTarget_.north, transitTarget_.east), events);
  return r;
}

Request TrenchFinder::inTransit(const Perception& p, std::vector<Event>& events, Sensed s) {
  Request r;
  const double t = p.timeS;
  const bool inside = p_.zone.contains(p.north, p.east);
  // On the pass across, a crossing of the line it started from is that line, not a new one
  // (looked up only when a feature turns up, not at every step of the transit).
  const auto ownLine = [&] {
    return onPass() && std::any_of(passLine_.begin(), passLine_.end(), [&](const Edgel& e) {
             return std::hypot(e.north - p.north, e.east - p.east) < tracker_.lostM();
           });
  };
  if ((tracks() ? (s.newFeatureCell && inside) : (s.featureSample && inside)) && !ownLine()) {
    followHeading_ = p.headingRad;
    followMisses_ = 0;
    passTarget_.reset();
    enter(TfState::Follow, t, "feature detected in transit at " + positionText(p.north, p.east), events);
    if (tracks()) {
      tracker_.clearReverse();
      startTrack(p, events, "feature detected in transit");
      joinSoughtHole(t);
      r = trackStep(p, events, s.newFeatureCell);
    }
    return r;
  }
  if (std::hypot(transitTarget_.north - p.north, transitTarget_.east - p.east) < std::max(p_.cellM, p_.lookaheadM)) {
    if (onPass()) {
      passTarget_.reset();
      if (!candidates_.empty() && chooseWaypoint(p, events)) {
        enter(TfState::Waypoint, t, "across the feature's side without a crossing", events);
      } else {
        seekNewFeatures(p, events);
      }
      return r;
    }
    if (tracker_.reverseTo()) {
      // Back where the last run began: track from here the other way.
      tracker_.clearReverse();
      enter(TfState::Follow, t, "back at the start of the last run", events);
      startTrack(p, events, "back at the start of the last run", true);
      r = trackStep(p, events, s.newFeatureCell);
      return r;
    }
    if (lane_ && laneSpan_) {
      pattern_ = std::make_unique<PathFollower>(Path({(*laneSpan_)[0], (*laneSpan_)[1]}), p_.lookaheadM);
      enter(TfState::Search, t, "on the sweep lane", events);
      r.headingRad = pattern_->heading(p.north, p.east);
      return r;
    }
    const double radius = seeking_ && !holeSeek_ ? searchRadius_ * p_.seekRadiusFraction : searchRadius_;
    startSearch(transitTarget_, radius, t, events, "arrived");
    return r;
  }
  r.headingRad = bearing(p.north, p.east, transitTarget_.north, transitTarget_.east);
  return r;
}

Request TrenchFinder::inSurvey(const Perception& p, std::vector<Event>& events) {
  Request r;
  const double t = p.timeS;
  r.headingRad = pattern_->heading(p.north, p.east);
  if (pattern_->done()) {
    pattern_.reset();
    if (!candidates_.empty() && chooseWaypoint(p, events)) {
      enter(TfState::Waypoint, t, "coarse survey done; " + std::to_string(candidates_.size()) + " candidates", events);
    } else {
      seekNewFeatures(p, events);
    }
  }
  return r;
}

Request TrenchFinder::inSearch(const Perception& p, std::vector<Event>& events, Sensed s) {
  Request r;
  const double t = p.timeS;
  if (tracks() ? s.newFeatureCell : s.featureSample) {
    followHeading_ = p.headingRad;
    followMisses_ = 0;
    enter(TfState::Follow, t, "feature detected at " + positionText(p.north, p.east), events);
    if (tracks()) {
      startTrack(p, events, "feature detected in the search");
      joinSoughtHole(t);
      r = trackStep(p, events, s.newFeatureCell);
    }
    return r;
  }
  if (!candidates_.empty() && chooseWaypoint(p, events)) {
    enter(TfState::Waypoint, t, "candidate cells available", events);
    return r;
  }
  if (reactive_) {
    r = reactive_->step(p, events);
    r.depthM.reset();
    r.speedMps.reset();
    return r;
  }
  if (interrupted_ && (!pattern_ || pattern_->done())) {
    Interrupted back = std::move(*interrupted_);
    interrupted_.reset();
    transitTarget_ = back.transitTarget;
    searchRadius_ = back.searchRadius;
    seeking_ = back.seeking;
    holeSeek_ = back.holeSeek;
    lane_ = back.lane;
    laneSpan_ = back.laneSpan;
    pattern_ = std::move(back.pattern);
    events.push_back({t, name(), "near_miss_done", "no feature about the near miss; back to what it interrupted"});
    enter(back.state, t, "no feature about the near miss; back to what it interrupted", events);
    return r;
  }
  if (!pattern_ || pattern_->done()) {
    if (lane_) {
      lanes_[*lane_].done = true;
      lane_.reset();
      laneSpan_.reset();
    }
    events.push_back({t, name(), "pattern_done", "the search covered its area without a feature"});
    seekNewFeatures(p, events);
    return r;
  }
  r.headingRad = pattern_->heading(p.north, p.east);
  return r;
}

Request TrenchFinder::inFollow(const Perception& p, std::vector<Event>& events, Sensed s) {
  Request r;
  const double t = p.timeS;
  if (tracks()) {
    r = trackStep(p, events, s.newFeatureCell);
    return r;
  }
  // Hold course until the feature is passed (three pings without a feature sample).
  followMisses_ = s.featureSample ? 0 : followMisses_ + (p.newPing ? 1 : 0);
  if (followMisses_ >= 3) {
    if (chooseWaypoint(p, events)) {
      enter(TfState::Waypoint, t, "feature passed; " + std::to_string(candidates_.size()) + " candidates", events);
    } else {
      seekNewFeatures(p, events);
    }
    return r;
  }
  r.headingRad = followHeading_;
  return r;
}

Request TrenchFinder::inWaypoint(const Perception& p, std::vector<Event>& events, Sensed s) {
  Request r;
  const double t = p.timeS;
  if (s.newFeatureCell) {
    followHeading_ = p.headingRad;
    followMisses_ = 0;
    enter(TfState::Follow, t, "new feature cell at " + positionText(p.north, p.east), events);
    r.headingRad = followHeading_;
    if (tracks()) {
      startTrack(p, events, "new feature cell");
      r = trackStep(p, events, s.newFeatureCell);
    }
    return r;
  }
  const bool stale = !target_ || !candidates_.contains(*target_) || maps_.version() != rankedVersion_;
  if (stale && !chooseWaypoint(p, events)) {
    target_.reset();
    seekNewFeatures(p, events);
    return r;
  }
  const auto c = maps_.spec().centre(*target_);
  const double d = std::hypot(c.north - p.north, c.east - p.east);
  if (d < bestDistance_ - 1.0) {
    bestDistance_ = d;
    bestTime_ = t;
  } else if (t - bestTime_ > p_.trapTimeS) {
    events.push_back({t, name(), "trapped",
                      "no progress towards cell " + positionText(c.north, c.east) + " for " +
                          formatFixed(p_.trapTimeS, 0) + " s; waypoint dropped"});
    candidates_.exclude(*target_);
    target_.reset();
    return r;
  }
  r.headingRad = bearing(p.north, p.east, c.north, c.east);
  return r;
}

Request TrenchFinder::inBoundary(const Perception& p, std::vector<Event>& events) {
  Request r;
  const double t = p.timeS;
  const Zone inner{p_.zone.south + p_.cellM, p_.zone.north - p_.cellM, p_.zone.west + p_.cellM,
                   p_.zone.east - p_.cellM};
  if (inner.contains(p.north, p.east)) {
    if (const auto& back = tracker_.reverseTo()) {
      transitTarget_ = *back;
      enter(TfState::Transit, t,
            "back inside the zone; to " + positionText(back->north, back->east) +
                ", where the last run began, to follow the contour the other way",
            events);
      return r;
    }
    if (passDue_) {
      passDue_ = false;
      if (passAcross(p, events, leftLine_)) return r;
    }
    if (!candidates_.empty() && chooseWaypoint(p, events)) {
      enter(TfState::Waypoint, t, "back inside the zone", events);
    } else if (beforeBoundary_ == TfState::Search && (pattern_ || reactive_)) {
      enter(TfState::Search, t, "back inside the zone", events);
    } else {
      seekNewFeatures(p, events);
    }
    return r;
  }
  const Point2 c = p_.zone.centre();
  r.headingRad = bearing(p.north, p.east, c.north, c.east);
  return r;
}

Request TrenchFinder::step(const Perception& p, std::vector<Event>& events) {
  Sensed s;
  tracker_.beginStep();
  if (p.newPing) updateMaps(p, s.newFeatureCell, s.featureSample);
  tracker_.moved(p.north, p.east);
  const bool inside = p_.zone.contains(p.north, p.east);
  const double t = p.timeS;
  if (p.newPing && !s.featureSample && !s.newFeatureCell && nearMiss(p, events)) return {};

  if (state_ == TfState::Follow && tracks() && !inside) {
    // Out of the zone while the contour runs on inside it (along the edge, and the turn
    // carried the vehicle out): back towards the contour a little ahead, and the run goes on.
    const Point2 ahead = tracker_.ahead(tracker_.overdueM());
    if (p_.zone.contains(ahead.north, ahead.east)) {
      Request r = trackStep(p, events, s.newFeatureCell);
      if (state_ == TfState::Follow) {
        r.headingRad = bearing(p.north, p.east, ahead.north, ahead.east);
        return r;
      }
    }
  }
  if ((state_ == TfState::Follow || state_ == TfState::Waypoint || state_ == TfState::Search) && !inside) {
    if (state_ == TfState::Follow && tracks()) {
      if (p_.acrossPass && tracker_.run().size() >= 3) {
        leftLine_ = tracker_.run();
        passDue_ = true;
      }
      tracker_.leftZone(p.north, p.east);
    }
    beforeBoundary_ = state_;
    enter(TfState::Boundary, t, "left the zone at " + positionText(p.north, p.east), events);
  }

  // The states of figure 3-20.
  switch (state_) {
    case TfState::Initialize:
      enter(TfState::Delay, t, "mission parameters read", events);
      [[fallthrough]];
    case TfState::Delay:
      return inDelay(p, events);
    case TfState::Transit:
      return inTransit(p, events, s);
    case TfState::Survey:
      return inSurvey(p, events);
    case TfState::Search:
      return inSearch(p, events, s);
    case TfState::Follow:
      return inFollow(p, events, s);
    case TfState::Waypoint:
      return inWaypoint(p, events, s);
    case TfState::Boundary:
      return inBoundary(p, events);
  }
  return {};
}

}  // namespace afm::behavior
