#pragma once
//! The behaviors afm can fly, made by name from a mission's behavior blocks: one registry
//! keyed by the script's type name, instead of a chain of comparisons in the simulator.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "afm/behavior/Behavior.hpp"
#include "afm/behavior/Patterns.hpp"
#include "afm/mission/Mission.hpp"

namespace afm::behavior {

//! What a behavior is built with besides its own arguments.
struct BuildContext {
  Point2 start;                 //!< where the vehicle is told it starts (the default centre of a pattern)
  double lookaheadM = 5;        //!< the pattern follower's look-ahead
  double turnRadiusM = 8;       //!< the vehicle's tightest turn (vehicle_turn_radius)
  std::uint64_t seed = 0;       //!< the run's seed; a behavior derives its own stream from it
  double missionTimeS = 14400;  //!< the mission's time (mission_timer)
  double cruiseSpeedMps = 1;    //!< the speed the mission commands (setpoint), else the launch speed
};

using BehaviorFactory = std::function<std::unique_ptr<Behavior>(const mission::Behavior&, const BuildContext&)>;

//! Every behavior type afm flies, by its name in the mission script.
const std::map<std::string, BehaviorFactory, std::less<>>& behaviorRegistry();

//! The mission's behaviors, in script order. Throws SimulationError naming the script line
//! for a type the registry does not hold, or for arguments the behavior's mapper refuses
//! (their afm::UsageError, prefixed by the line), and what a behavior throws otherwise.
std::vector<std::unique_ptr<Behavior>> makeBehaviors(const mission::Mission& mission, const BuildContext& context);

}  // namespace afm::behavior
