#include "afm/behavior/Basic.hpp"

#include <cmath>

#include "afm/core/Numbers.hpp"
#include "afm/core/Units.hpp"

namespace afm::behavior {

double bearing(double fromNorth, double fromEast, double toNorth, double toEast) {
  return wrapTwoPi(std::atan2(toEast - fromEast, toNorth - fromNorth));
}

Setpoint::Setpoint(int priority, std::optional<double> headingRad, std::optional<double> depthM,
                   std::optional<double> speedMps, std::optional<double> untilS)
    : Behavior("setpoint", priority), untilS_(untilS) {
  request_.headingRad = headingRad;
  request_.depthM = depthM;
  request_.speedMps = speedMps;
}

Request Setpoint::step(const Perception& p, std::vector<Event>& events) {
  if (untilS_ && p.timeS >= *untilS_) {
    if (!expired_) events.push_back({p.timeS, name(), "state", "setpoint time is up; no longer asking"});
    expired_ = true;
    return {};
  }
  return request_;
}

WaypointBehavior::WaypointBehavior(int priority, std::vector<Point2> points, double captureRadiusM,
                                   std::optional<double> speedMps, std::optional<double> depthM, bool repeat)
    : Behavior("waypoint", priority),
      points_(std::move(points)),
      capture_(captureRadiusM),
      speed_(speedMps),
      depth_(depthM),
      repeat_(repeat) {}

std::string positionText(double north, double east) {
  return "(" + formatFixed(north, 1) + ", " + formatFixed(east, 1) + ")";
}

Request WaypointBehavior::step(const Perception& p, std::vector<Event>& events) {
  if (next_ >= points_.size()) return {};
  const Point2& w = points_[next_];
  if (std::hypot(w.north - p.north, w.east - p.east) <= capture_) {
    events.push_back({p.timeS, name(), "waypoint_reached",
                      "waypoint " + std::to_string(next_ + 1) + " of " + std::to_string(points_.size()) + " at " +
                          positionText(w.north, w.east) + " reached"});
    ++next_;
    if (next_ >= points_.size()) {
      if (!repeat_) {
        events.push_back({p.timeS, name(), "state", "last waypoint reached; no longer asking"});
        return {};
      }
      next_ = 0;
    }
  }
  const Point2& t = points_[next_];
  Request r;
  r.headingRad = bearing(p.north, p.east, t.north, t.east);
  r.speedMps = speed_;
  r.depthM = depth_;
  return r;
}

std::string WaypointBehavior::state() const {
  if (next_ >= points_.size()) return "done";
  return "to waypoint " + std::to_string(next_ + 1);
}

BoundaryBehavior::BoundaryBehavior(int priority, Zone zone, double marginM)
    : Behavior("boundary", priority), zone_(zone), margin_(marginM) {}

Request BoundaryBehavior::step(const Perception& p, std::vector<Event>& events) {
  const bool inside = zone_.contains(p.north, p.east);
  if (!returning_ && !inside) {
    returning_ = true;
    events.push_back({p.timeS, name(), "boundary",
                      "left the zone at " + positionText(p.north, p.east) + "; heading back to its centre"});
  } else if (returning_) {
    Zone inner{zone_.south + margin_, zone_.north - margin_, zone_.west + margin_, zone_.east - margin_};
    if (inner.north < inner.south || inner.east < inner.west)
      inner = Zone{zone_.centre().north, zone_.centre().north, zone_.centre().east, zone_.centre().east};
    if (inner.contains(p.north, p.east) ||
        std::hypot(p.north - zone_.centre().north, p.east - zone_.centre().east) < 1.0) {
      returning_ = false;
      events.push_back({p.timeS, name(), "boundary", "back inside the zone by the margin"});
    }
  }
  if (!returning_) return {};
  Request r;
  const Point2 c = zone_.centre();
  r.headingRad = bearing(p.north, p.east, c.north, c.east);
  return r;
}

}  // namespace afm::behavior
