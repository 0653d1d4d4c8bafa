#include "afm/behavior/ContourTracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "afm/core/Numbers.hpp"
#include "afm/core/Units.hpp"

namespace afm::behavior {

bool ContourTracker::noReturn(double n, double e) {
  // A short gap (a steep wall's specular band, a few dropouts) is bridged: the crossing
  // lies between the last return before it and the first after it. A longer one ends
  // the chain (mapping::LevelCrossings).
  return crossings_.noReturn(n, e);
}

ContourTracker::Ping ContourTracker::ping(double n, double e, double t, double headingRad, double rawM,
                                          double filteredM) {
  const std::optional<double> before = crossings_.previousDepth();
  const auto r = crossings_.sample({t, n, e, rawM, filteredM, headingRad});
  if (r == mapping::LevelCrossings::Result::Settling) return Ping::Settling;
  if (before) trend_ = (r == mapping::LevelCrossings::Result::GapCrossing ? rawM : filteredM) - *before;
  if (const auto& c = crossings_.crossing()) newEdgel_ = Edgel{c->north, c->east, c->sampleT, c->toDeep, c->headingRad};
  return r == mapping::LevelCrossings::Result::GapCrossing ? Ping::GapCrossing : Ping::Depth;
}

void ContourTracker::moved(double n, double e) {
  sinceEdgelM_ += std::hypot(n - lastN_, e - lastE_);
  lastN_ = n;
  lastE_ = e;
}

std::string ContourTracker::describe(const std::string& why, Point2 from) const {
  return why + "; tracking the contour from " + positionText(from.north, from.east) + " towards bearing " +
         formatFixed(radToDeg(wrapTwoPi(std::atan2(tangent_.east, tangent_.north))), 0) + "°, the deep side on the " +
         (orient_ > 0 ? "right" : "left");
}

void ContourTracker::rememberReverse() {
  // The way the run left its start: from its first crossing to the first one overdueM_
  // on (the first few crossings may loop while the vehicle turns onto the contour).
  if (run_.empty()) return;
  const Edgel& e0 = run_.front();
  const Edgel* far = &run_.back();
  for (const Edgel& e : run_) {
    if (std::hypot(e.north - e0.north, e.east - e0.east) >= overdueM_) {
      far = &e;
      break;
    }
  }
  const double dn = far->north - e0.north, de = far->east - e0.east, len = std::hypot(dn, de);
  const Point2 t = len > 0 ? Point2{dn / len, de / len} : tangent_;
  reverseTangent_ = Point2{-t.north, -t.east};
  reverseOrient_ = -orient_;
  // The cells about the start: mapped from the ping that began the run (a few seconds
  // before the run, when a search or a transit found the feature) to the crossing overdueM_ on.
  reverseStart_ = Span{runStartT_ - 5.0, far->t + 1.0};
}

std::string ContourTracker::start(ContourMap& map, double n, double e, double t, double headingRad,
                                  const std::string& why, bool reversed) {
  run_.clear();
  runCells_.clear();
  knownStreak_ = 0;
  runNewCells_ = 0;
  sinceEdgelM_ = 0;
  haveTangent_ = false;
  runReversed_ = reversed;
  runStartT_ = t;
  anchor_ = {n, e};
  if (reversed) {
    // Resume along the known contour, the other way: no crossing yet, the sense known.
    tangent_ = reverseTangent_;
    orient_ = reverseOrient_;
    haveTangent_ = true;
    return describe(why, {n, e});
  }
  // Without a crossing at this ping (a depth inside the dead band), the depth's trend
  // tells which side lies ahead.
  const Edgel e0 = newEdgel_.value_or(Edgel{n, e, t, trend_ > 0, headingRad});
  run_.push_back(e0);
  // The contour runs across the track. Of its two directions, take the one whose next
  // cells are not mapped yet (the deep side to the right when both are new).
  const double deepDir = e0.toDeep ? headingRad : headingRad + kPi;
  double best = std::numeric_limits<double>::infinity();
  for (int o : {1, -1}) {
    const double dir = deepDir - o * kPi / 2;
    const Point2 tn{std::cos(dir), std::sin(dir)};
    double score = 0;
    for (int k = 1; k <= 3; ++k)
      score += map.startCost(e0.north + k * p_.cellM * tn.north, e0.east + k * p_.cellM * tn.east);
    if (score < best) {
      best = score;
      orient_ = o;
      tangent_ = tn;
    }
  }
  haveTangent_ = true;  // assumed across the track until the next crossing measures it
  return describe(why, {e0.north, e0.east});
}

void ContourTracker::newCell(std::optional<mapping::Cell> c) {
  ++runNewCells_;
  if (c) runCells_.push_back(*c);
}

void ContourTracker::joinHole(ContourMap& map, const ContourHole& hole, double t) {
  if (run_.empty()) return;
  const Edgel x = run_.front();
  for (const Point2& end : {hole.a, hole.b}) {
    if (std::hypot(end.north - x.north, end.east - x.east) <= p_.maxChordM) {
      markBetween(map, Edgel{end.north, end.east, hole.t, x.toDeep, x.headingRad}, x, t);
    }
  }
}

void ContourTracker::markBetween(ContourMap& map, const Edgel& a, const Edgel& b, double t) {
  // Between two successive crossings the vehicle stayed on one side, so the contour joins
  // them: the cells along the chord are feature cells too (at the contour's depth), and
  // so are the cells the chord passes within chordBufferM of (the contour bends off the
  // chord). Only for crossings close together, where the chord stays near the contour.
  const double len = std::hypot(b.north - a.north, b.east - a.east);
  if (len > p_.maxChordM) {
    if (len <= holeMaxM()) holes_.push_back({{a.north, a.east}, {b.north, b.east}, t});
    return;
  }
  const double buf = p_.chordBufferM;
  const int steps = std::max(1, static_cast<int>(std::ceil(4 * len / p_.cellM)));
  auto mark = [&](double n, double e) {
    const auto c = map.markContourCell(n, e, t);
    if (!c) return;
    ++runNewCells_;
    runCells_.push_back(*c);
  };
  const double un = len > 0 ? (b.north - a.north) / len : 0, ue = len > 0 ? (b.east - a.east) / len : 0;
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const double n = a.north + f * (b.north - a.north), e = a.east + f * (b.east - a.east);
    mark(n, e);
    if (buf > 0) {
      mark(n + buf * ue, e - buf * un);
      mark(n - buf * ue, e + buf * un);
    }
  }
}

ContourTracker::Step ContourTracker::step(ContourMap& map, double t, double headingRad,
                                          std::optional<double> filteredM) {
  Step r;
  if (newEdgel_ && !(run_.size() == 1 && run_.back().t == newEdgel_->t)) {
    const Edgel e = *newEdgel_;
    if (!run_.empty()) markBetween(map, run_.back(), e, t);
    run_.push_back(e);
    anchor_ = {e.north, e.east};
    sinceEdgelM_ = 0;
    // A reversed run starts where the run it reverses began, whose first crossings (and the
    // loop the vehicle may have made turning onto the contour) mapped the cells on both
    // sides of that start: meeting them is no sign that the contour ahead is mapped.
    // (leftZone never remembers a reversed run, so reverseStart_ is still its own start's.)
    const bool ownStart = runReversed_ && map.mappedBefore(e.north, e.east, reverseStart_.to) &&
                          !map.mappedBefore(e.north, e.east, reverseStart_.from);
    const bool old = map.mappedBefore(e.north, e.east, t - 120.0) && !ownStart;
    knownStreak_ = old ? knownStreak_ + 1 : 0;
    // The tangent: from the latest earlier edgel at least kTangentBaseM away to this one.
    haveTangent_ = false;
    for (auto it = run_.rbegin() + 1; it != run_.rend(); ++it) {
      const double dn = e.north - it->north, de = e.east - it->east;
      const double len = std::hypot(dn, de);
      if (len >= kTangentBaseM) {
        tangent_ = {dn / len, de / len};
        // The tangent's sense is the way the crossings progress; the crossing's heading
        // tells on which side of it the deep water lies (this crossing went into it, or
        // out of it). Both measured, so the steering agrees with the vehicle's motion.
        // A crossing made nearly along the tangent (the vehicle still turning onto the
        // tracking angle, or the contour bending) says nothing of the side: the deep side
        // only changes when a crossing well across the tangent says so.
        const double right = std::atan2(tangent_.east, tangent_.north) + kPi / 2;
        const double across = std::cos(e.headingRad - right) * (e.toDeep ? 1 : -1);
        if (std::abs(across) >= kOrientMinAcross) orient_ = across > 0 ? 1 : -1;
        haveTangent_ = true;
        break;
      }
    }
  }
  if (knownStreak_ >= 4) {
    r.end = End::Closed;
    return r;
  }
  // Inside a gap the bridge may still find the crossing (a steep wall's blind band is
  // crossed at the tracking angle, which makes it long): there the contour is lost only
  // once the gap ends on the same side, grows too long to bridge, or the last crossing
  // lies overdueM_ beyond lostM_.
  const bool bridging = crossings_.bridging() && sinceEdgelM_ <= lostM_ + overdueM_;
  if (sinceEdgelM_ > lostM_ && !bridging) {
    r.end = End::Lost;
    return r;
  }
  // Cross back towards the side the vehicle is not on. With a tangent from the last
  // crossings: at the tracking angle off it. Without one (the first crossing, or a
  // crossing overdue): turn steadily towards the other side, which meets the contour
  // again within a turning circle.
  const bool deep = filteredM && mapping::deepOf(*filteredM, p_.threshM);
  const double toward = orient_ * (deep ? -1.0 : 1.0);  // +1: turn right (clockwise)
  if (haveTangent_ && sinceEdgelM_ <= overdueM_) {
    const double angle = crossings_.bridging() ? std::max(p_.trackAngleRad, kGapAngleRad) : p_.trackAngleRad;
    r.headingRad = wrapTwoPi(std::atan2(tangent_.east, tangent_.north) + toward * angle);
    return r;
  }
  // Inside a gap in the returns (a wall too steep to echo) the side is not known: hold the
  // heading, which carries the vehicle across the gap, instead of circling back out of it.
  r.headingRad = crossings_.inGap() ? headingRad : wrapTwoPi(headingRad + toward * degToRad(40.0));
  return r;
}

Point2 ContourTracker::ahead(double distanceM) const {
  return Point2{anchor_.north + distanceM * tangent_.north, anchor_.east + distanceM * tangent_.east};
}

ContourTracker::Ended ContourTracker::end(bool closed, const std::string& why) {
  Ended r;
  if (!closed) {
    for (std::size_t k = runCells_.size() > 2 ? runCells_.size() - 2 : 0; k < runCells_.size(); ++k)
      r.around.push_back(runCells_[k]);
    if (runCells_.empty() && reverseCell_) r.around.push_back(*reverseCell_);
    reverseCell_.reset();
    if (!runCells_.empty()) reverseCell_ = runCells_.front();
  }
  r.text = why + " after " + std::to_string(run_.size()) + " crossings and " + std::to_string(runNewCells_) +
           " new feature cells";
  run_.clear();
  return r;
}

void ContourTracker::leftZone(double n, double e) {
  if (run_.empty() || runReversed_) return;
  // The contour runs out of the zone: follow it the other way from where this run began.
  const Edgel& first = run_.front();
  if (std::hypot(first.north - n, first.east - e) > overdueM_) {
    reverseTo_ = Point2{first.north, first.east};
    rememberReverse();
  }
  if (!runCells_.empty()) reverseCell_ = runCells_.front();
  run_.clear();
}

}  // namespace afm::behavior
