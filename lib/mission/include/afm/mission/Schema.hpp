#pragma once
//! Every key a mission script may hold: the `sensor:` settings of the vehicle,
//! its sensors, navigation and environment, and the `b_arg:` arguments of each
//! behavior — with unit, default, range and whether afm models it. The schema
//! is the single source of docs/mission-format.md and of the parser's checks.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace afm::mission {

//! How a key's value is written.
enum class ValueKind {
  Real,     //!< a number
  Integer,  //!< a whole number
  Bool,     //!< 0 or 1 (also true/false, yes/no, on/off)
  Choice,   //!< a name from a list, or its integer code
  Points,   //!< one or more pairs "NORTH EAST" (a waypoint list); the unit applies to each
};

//! One named choice of a Choice key, with the integer code scripts may use instead.
struct ChoiceOption {
  const char* name;
  int code;
  const char* doc;
};

//! A key of the mission script.
struct KeySpec {
  const char* name;  //!< e.g. "real_current_east"
  const char* unit;  //!< canonical unit as written in parentheses ("m/s", "deg", …); "" for none
  ValueKind kind;
  double defaultValue;  //!< in `unit` (Choice: the code); NaN when the key is required
  double min;           //!< inclusive range, in `unit`
  double max;
  bool modelled;    //!< false: accepted for compatibility with the thesis' scripts, not simulated
  const char* doc;  //!< one line for docs/mission-format.md
  std::span<const ChoiceOption> choices = {};
  bool minExclusive = false;  //!< the range is (min, max] rather than [min, max]
};

//! A behavior type and its arguments.
struct BehaviorSpec {
  const char* name;  //!< e.g. "setpoint"
  const char* doc;
  std::span<const KeySpec> args;
  bool supported;  //!< false: known, but afm cannot run it yet
};

//! The `sensor:` keys, in documentation order.
std::span<const KeySpec> sensorKeys();
//! The behavior types, in documentation order.
std::span<const BehaviorSpec> behaviorTypes();

const KeySpec* findSensorKey(std::string_view name);
const BehaviorSpec* findBehavior(std::string_view name);
const KeySpec* findArg(const BehaviorSpec& behavior, std::string_view name);

//! The known name closest to `name` (edit distance), for "did you mean" hints; empty if none is close.
std::string closestName(std::string_view name, const std::vector<std::string_view>& candidates);

//! The Markdown reference of every key (the body of docs/mission-format.md's tables).
std::string schemaMarkdown();

}  // namespace afm::mission
