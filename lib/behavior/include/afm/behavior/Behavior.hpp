#pragma once
//! Layered control (thesis ch. 3): behaviors each propose any of heading, depth and
//! speed; the arbiter gives each channel to the highest-priority behavior asking for it.
//! A behavior sees only what the vehicle knows — the navigator's estimate and its own
//! sensors — never the truth. Local frame, metres, radians (heading clockwise from north).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afm/mapping/Detector.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::behavior {

//! What the vehicle knows at one control step.
struct Perception {
  double timeS = 0;
  double north = 0;  //!< navigated position
  double east = 0;
  double depthM = 0;                      //!< depth sensor
  double headingRad = 0;                  //!< compass
  double speedMps = 0;                    //!< speed log (through the water)
  bool newPing = false;                   //!< an altimeter ping arrived at this step
  std::optional<double> altitudeM;        //!< the last ping's vertical range, if it had a return
  std::optional<double> bottomDepthM;     //!< filtered bottom depth (moving window), if any
  std::optional<double> rawBottomDepthM;  //!< this ping's bottom depth, if it had a return
};

//! What one behavior asks for at one step; unset channels are left to others.
struct Request {
  std::optional<double> headingRad;
  std::optional<double> depthM;
  std::optional<double> speedMps;
};

//! An event a behavior reports (a state change, a dropped waypoint), for events.jsonl.
struct Event {
  double timeS = 0;
  std::string behavior;
  std::string kind;    //!< e.g. "state", "waypoint_reached", "pattern_done"
  std::string detail;  //!< one line: what and why
};

//! A position as an event's detail names it: "(north, east)", to the decimetre.
std::string positionText(double north, double east);

class MapKeeper;

class Behavior {
 public:
  Behavior(std::string name, int priority) : name_(std::move(name)), priority_(priority) {}
  virtual ~Behavior() = default;
  Behavior(const Behavior&) = delete;
  Behavior& operator=(const Behavior&) = delete;

  [[nodiscard]] const std::string& name() const { return name_; }
  //! Lower number = higher priority.
  [[nodiscard]] int priority() const { return priority_; }
  //! One control step: fill the channels this behavior wants. Events go to `events`.
  virtual Request step(const Perception& p, std::vector<Event>& events) = 0;
  //! True when the behavior asks that the mission end now (mission_timer).
  [[nodiscard]] virtual bool endsMission(const Perception&) const { return false; }
  //! A short name of what the behavior is doing ("transit", "lane 3", "done"), for track.csv.
  [[nodiscard]] virtual std::string state() const { return "active"; }
  //! The maps this behavior keeps, when it keeps any (trench_finder); nullptr otherwise.
  [[nodiscard]] virtual const MapKeeper* mapKeeper() const { return nullptr; }

 private:
  std::string name_;
  int priority_;
};

//! A behavior that builds feature maps as it flies, and how it detects the feature.
class MapKeeper {
 public:
  virtual ~MapKeeper() = default;
  [[nodiscard]] virtual const mapping::GridMaps& maps() const = 0;
  //! (t, feature cells mapped), one point per newly mapped cell.
  [[nodiscard]] virtual const std::vector<std::array<double, 2>>& hits() const = 0;
  [[nodiscard]] virtual const mapping::DetectParams& detectParams() const = 0;
};

//! The arbiter's decision at one step.
struct Decision {
  double headingRad = 0;
  double depthM = 0;
  double speedMps = 0;
  int headingOwner = -1;  //!< index into the behavior list, or -1 when no one asked (the last command holds)
  int depthOwner = -1;
  int speedOwner = -1;
  bool endMission = false;
};

//! Gives each channel to the highest-priority behavior asking for it; a channel no one
//! asks for keeps its last command (initially the launch values).
class Arbiter {
 public:
  Arbiter(std::vector<std::unique_ptr<Behavior>> behaviors, double initialHeadingRad, double initialDepthM,
          double initialSpeedMps);
  Decision step(const Perception& p, std::vector<Event>& events);
  [[nodiscard]] const std::vector<std::unique_ptr<Behavior>>& behaviors() const { return behaviors_; }

 private:
  std::vector<std::unique_ptr<Behavior>> behaviors_;  // sorted by priority
  Decision last_;
};

}  // namespace afm::behavior
