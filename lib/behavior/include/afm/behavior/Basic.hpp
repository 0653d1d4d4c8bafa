#pragma once
//! The plain behaviors of a mission script: mission_timer, setpoint, waypoint and
//! boundary. Each asks only for the channels its arguments name.

#include <optional>
#include <string>
#include <vector>

#include "afm/behavior/Behavior.hpp"
#include "afm/behavior/Patterns.hpp"

namespace afm::behavior {

//! Ends the mission `timeS` after launch; asks for nothing.
class MissionTimer final : public Behavior {
 public:
  MissionTimer(int priority, double timeS) : Behavior("mission_timer", priority), timeS_(timeS) {}
  Request step(const Perception&, std::vector<Event>&) override { return {}; }
  [[nodiscard]] bool endsMission(const Perception& p) const override { return p.timeS >= timeS_; }
  [[nodiscard]] double timeS() const { return timeS_; }

 private:
  double timeS_;
};

//! Holds a heading, depth and/or speed, until `untilS` (or for the whole mission).
class Setpoint final : public Behavior {
 public:
  Setpoint(int priority, std::optional<double> headingRad, std::optional<double> depthM, std::optional<double> speedMps,
           std::optional<double> untilS);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override { return expired_ ? "done" : "holding"; }

 private:
  Request request_;
  std::optional<double> untilS_;
  bool expired_ = false;
};

//! Goes to each point in turn (heading towards it), reached within `captureRadiusM`;
//! optionally asks for a speed and depth; stops asking after the last (or starts again).
class WaypointBehavior final : public Behavior {
 public:
  WaypointBehavior(int priority, std::vector<Point2> points, double captureRadiusM, std::optional<double> speedMps,
                   std::optional<double> depthM, bool repeat);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override;

 private:
  std::vector<Point2> points_;
  double capture_;
  std::optional<double> speed_;
  std::optional<double> depth_;
  bool repeat_;
  std::size_t next_ = 0;
};

//! Inactive inside the zone; outside it, heads for the zone centre until `marginM` inside.
class BoundaryBehavior final : public Behavior {
 public:
  BoundaryBehavior(int priority, Zone zone, double marginM);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override { return returning_ ? "returning" : "inside"; }

 private:
  Zone zone_;
  double margin_;
  bool returning_ = false;
};

//! The bearing (clockwise from north, [0, 2π)) from one point to another.
double bearing(double fromNorth, double fromEast, double toNorth, double toEast);

}  // namespace afm::behavior
