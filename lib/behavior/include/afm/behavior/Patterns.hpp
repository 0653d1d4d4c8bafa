#pragma once
//! Search patterns and the path follower that flies them. A pattern is a path in the
//! local frame (north, east, metres); the follower steers towards a carrot point a
//! look-ahead distance along the path from the vehicle's navigated position.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "afm/behavior/Behavior.hpp"
#include "afm/core/LocalFrame.hpp"
#include "afm/core/Random.hpp"

namespace afm::behavior {

//! A polyline path with arc-length parametrisation. Repeated points (zero-length
//! segments) are allowed; an empty path has length 0 and `at` gives (0, 0).
class Path {
 public:
  Path() = default;
  explicit Path(std::vector<Point2> points);
  [[nodiscard]] const std::vector<Point2>& points() const { return points_; }
  [[nodiscard]] double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  //! The point at arc length s (clamped to [0, length]).
  [[nodiscard]] Point2 at(double s) const;
  //! The arc length of the point of the path nearest to p among s in [from, to] (both
  //! clamped to [0, length]; to < from is taken as to = from). Of equally near points the
  //! one of least arc length wins.
  [[nodiscard]] double project(Point2 p, double from, double to) const;
  //! The index i of the segment (points[i] to points[i + 1]) holding arc length s: a vertex
  //! belongs to the segment it starts, zero-length segments are skipped, s is clamped to
  //! [0, length] and s = length gives the last segment of positive length. 0 for a path
  //! of fewer than two points.
  [[nodiscard]] std::size_t segmentAt(double s) const;

 private:
  std::vector<Point2> points_;
  std::vector<double> cumulative_;
};

// The pattern generators throw afm::SimulationError for parameters that give no path
// (a spacing, interval or step that is not positive, a negative radius, an inverted zone,
// an unknown lane axis, fewer than one spoke).

//! Archimedean spiral r = b·θ about `centre`, lap spacing 2π·b (b = the search interval),
//! out to `maxRadius`. θ is a bearing (north = r·cos θ, east = r·sin θ) and grows, so the
//! spiral turns clockwise seen from above. It starts at the centre; every chord is
//! `stepM` long (to rounding) except the last, which ends at r = maxRadius exactly.
Path spiralPath(Point2 centre, double intervalM, double maxRadiusM, double stepM = 2.0);
//! Lawnmower lanes across `zone`, `spacingM` apart, the first lane spacing/2 inside the
//! zone edge; lanes along the zone's long axis (`axis` 0; north-south for a square zone),
//! north-south (1) or east-west (2). Lane i lies spacing/2 + i·spacing from the starting
//! edge, the last moved in to spacing/2 from the opposite edge if it would lie beyond it
//! (so n = ceil(extent / spacing) lanes; a zone narrower than the spacing gets one lane
//! down its middle). Each lane runs the zone's full length, edge to edge, and the lanes
//! are flown boustrophedon, joined by legs along the zone edge. The path starts on the
//! first lane at the edge of the zone corner nearest `start` (spacing/2 from that corner,
//! not at it): its length is n·laneLength + (distance between the first and last lanes).
Path lawnmowerPath(const Zone& zone, double spacingM, int axis, Point2 start);
//! An expanding box about `centre`: legs of length d, d, 2d, 2d, 3d, 3d, … (d = spacing),
//! the first north, turning clockwise (north, east, south, west, north, …). It stops
//! before the first leg that would take it farther than `maxHalfWidthM` from the centre
//! north-south or east-west (only the centre when maxHalfWidthM < d).
Path expandingBoxPath(Point2 centre, double spacingM, double maxHalfWidthM);
//! The part of the segment from `a` to `b` inside `zone` (edges included), as a path of
//! its two ends in the order a to b; an empty path when no part of it is inside.
Path clipSegmentToZone(Point2 a, Point2 b, const Zone& zone);
//! A wagon wheel: from `centre` out `radiusM` along each of `spokes` evenly spaced
//! bearings (the first due north, then clockwise) and back: centre, tip 0, centre,
//! tip 1, …, centre; length 2·spokes·radius.
Path wagonWheelPath(Point2 centre, double radiusM, int spokes);

//! Steers along a path: the carrot is `lookaheadM` of arc ahead of the nearest point of
//! the path (searched forward only, so the path is flown in order). The look-ahead must
//! be positive (afm::SimulationError otherwise).
class PathFollower {
 public:
  PathFollower(Path path, double lookaheadM);
  //! The heading to fly from (north, east), in [0, 2π); advances along the path: the
  //! progress becomes the nearest point of the path among arc lengths [progress,
  //! progress + 2·look-ahead], and the heading is the bearing to the path point one
  //! look-ahead beyond it (the path's direction there when the vehicle is on the carrot).
  double heading(double north, double east);
  //! True (and it stays true) once the carrot has reached the end of the path and the
  //! vehicle is within the look-ahead of the path's end.
  [[nodiscard]] bool done() const { return done_; }
  [[nodiscard]] double progressM() const { return s_; }
  [[nodiscard]] const Path& path() const { return path_; }

 private:
  Path path_;
  double lookahead_;
  double s_ = 0;
  bool done_ = false;
};

//! A standalone search behavior flying a pattern path, asking for heading only; once the
//! path is flown it reports "pattern_done" and, with `repeat`, starts again from the
//! path's beginning (one "pattern_done" per time flown). Without `repeat` it reports once
//! and then asks for nothing, leaving heading to lower-priority behaviors. State: "leg N"
//! (1-based segment of the path being flown), then "done".
class PatternBehavior final : public Behavior {
 public:
  PatternBehavior(std::string name, int priority, Path path, double lookaheadM, bool repeat);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override;

 private:
  PathFollower follower_;
  Path original_;
  double lookahead_;
  bool repeat_;
  bool reported_ = false;
};

//! The reactive search: a random heading, held until the navigated position leaves the
//! zone; then a new random heading within ±60° of the bearing to the zone centre, held
//! until the vehicle is inside again. Of that ±60° cone only the headings whose rays
//! reach the zone are drawn (uniformly): a bearing 60° off the centre's can miss the zone
//! altogether near a corner or beside a long edge, and the vehicle would never come back.
//! While outside, a held heading whose ray from the current position misses the zone
//! (the vehicle drifted or turned wide) is drawn again. Heading only; a "state" event for
//! each heading drawn. State: "straight" inside, "turning back" outside.
class ReactiveBehavior final : public Behavior {
 public:
  ReactiveBehavior(std::string name, int priority, Zone zone, RandomStream rng);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override { return outside_ ? "turning back" : "straight"; }

 private:
  Zone zone_;
  RandomStream rng_;
  double heading_ = -1;
  bool outside_ = false;
};

}  // namespace afm::behavior
