#pragma once
//! The validated mission: what a mission script (.msn) says, with every value
//! converted to the unit its key names, checked against its range, and tied to
//! the line it came from. Parsing throws afm::ParseError naming file and line;
//! overrides throw afm::UsageError naming the override (as option("override") 'KEY=VALUE',
//! which the afm binary spells `--set`, a sweep file "setting"). Asking for a key
//! the schema does not declare (a misspelt name in code) throws afm::Error with
//! ExitCode::Internal: it is a bug in the caller, never an answer of NaN.

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "afm/mission/Schema.hpp"

namespace afm::mission {

//! One value as given in the script (or by an override), in the key's canonical unit.
struct Value {
  double number = 0.0;                        //!< Real, Integer, Bool; Choice: its code
  std::string choice;                         //!< Choice: the option's name
  std::vector<std::array<double, 2>> points;  //!< Points: (north, east) pairs
  int line = 0;                               //!< line in the script; 0 for an override
  std::string asWritten;                      //!< "real_u(m/s) 1.4", for messages
};

using ValueMap = std::map<std::string, Value, std::less<>>;

//! A behavior of the script: type, priority (lower number = higher priority) and arguments.
struct Behavior {
  const BehaviorSpec* spec = nullptr;
  std::string type;
  int priority = 0;
  int line = 0;
  ValueMap args;

  //! A Real, Integer, Bool or Choice (its code) argument in its canonical unit, or its
  //! default; NaN for an argument that has no default and is not given ("not set").
  //! Throws afm::Error when this behavior type declares no such argument, or it is a list.
  [[nodiscard]] double number(std::string_view name) const;
  //! A Choice argument's name, or its default's. Throws afm::Error when this behavior type
  //! declares no such argument, or it is not a Choice.
  [[nodiscard]] std::string choice(std::string_view name) const;
  //! Whether the script (or an override) gives the argument. False for an argument of
  //! other behavior types only; a name no behavior type declares throws afm::Error.
  [[nodiscard]] bool has(std::string_view name) const;
  //! A Points argument's pairs (empty when not given). Throws afm::Error when this behavior
  //! type declares no such argument, or it is not a Points list.
  [[nodiscard]] const std::vector<std::array<double, 2>>& points(std::string_view name) const;
};

class Mission {
 public:
  std::string source;               //!< file name for messages
  std::string name;                 //!< the mission's name: the file's stem
  std::string pState;               //!< the P_state line's value ("one")
  ValueMap sensors;                 //!< the sensor: keys the script gives
  std::vector<Behavior> behaviors;  //!< in script order

  //! A sensor key's value in its canonical unit, or its default (NaN when it has none).
  //! Throws afm::Error for a key the schema does not declare.
  [[nodiscard]] double sensor(std::string_view key) const;
  //! A Choice sensor key's name, or its default's. Throws afm::Error for a key the schema
  //! does not declare, or one that is not a Choice.
  [[nodiscard]] std::string sensorChoice(std::string_view key) const;
  //! Whether the script (or an override) gives the sensor key; throws afm::Error for an undeclared key.
  [[nodiscard]] bool has(std::string_view key) const;
  //! The line a key came from, for messages ("mission.msn:12"); the file alone when it is a
  //! default. Throws afm::Error for an undeclared key.
  [[nodiscard]] std::string where(std::string_view key) const;
  //! Keys given in the script that afm accepts but does not simulate.
  [[nodiscard]] std::vector<std::string> unmodelledKeys() const;
  //! The mission as a script, after overrides, every value in its canonical unit.
  [[nodiscard]] std::string toScript() const;
  //! The first behavior of a type, or nullptr.
  [[nodiscard]] const Behavior* behavior(std::string_view type) const;
};

//! Parses a mission script. `source` names it in messages.
Mission parseMission(std::string_view text, const std::string& source);
//! Reads and parses a mission file.
Mission loadMission(const std::filesystem::path& path);

//! Checks what the parser checks across keys: required arguments, zone limits the right
//! way round, beacons for the beacon count, distinct priorities, … Throws afm::ParseError.
void checkMission(const Mission& mission);

//! Applies overrides "KEY[(UNIT)]=VALUE" (a sensor key) or "BEHAVIOR.ARG[(UNIT)]=VALUE" (an
//! argument of the first behavior of that type), as `afm simulate --set` takes them, in order (a later one
//! wins), then checks the mission once: each value is checked as it is applied, the rules
//! between keys only after all of them, so overrides that move a zone's two limits together
//! work whatever the order. Throws afm::UsageError; the mission is unchanged when it throws.
void applyOverrides(Mission& mission, const std::vector<std::string>& assignments);

//! Applies one override and checks its value (unit, range, choice), but not the rules between
//! keys: call checkMission() after the last one, or use applyOverrides(), which does both.
void applyOverride(Mission& mission, std::string_view assignment);

//! Checks the key of an override, "KEY[(UNIT)]" or "BEHAVIOR.ARG[(UNIT)]", as applyOverride
//! checks it before it reads a value: a sensor key, or an argument of a behavior the mission
//! has, in a unit that converts to the key's own. A sweep's axis is checked so when its file is
//! read, its values when each run starts. Throws afm::UsageError with applyOverride's message,
//! without its "override '…': " prefix.
void checkOverrideKey(const Mission& mission, std::string_view key);

}  // namespace afm::mission
