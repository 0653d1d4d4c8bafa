#include "afm/mission/Mission.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Units.hpp"

namespace afm::mission {
namespace {

const std::vector<std::array<double, 2>> kNoPoints;

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == ',')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != ',') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (auto& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::vector<std::string_view> sensorNames() {
  std::vector<std::string_view> n;
  for (const auto& k : sensorKeys()) n.emplace_back(k.name);
  return n;
}

std::vector<std::string_view> argNames(const BehaviorSpec& b) {
  std::vector<std::string_view> n;
  for (const auto& k : b.args) n.emplace_back(k.name);
  return n;
}

std::vector<std::string_view> behaviorNames() {
  std::vector<std::string_view> n;
  for (const auto& b : behaviorTypes()) n.emplace_back(b.name);
  return n;
}

std::string didYouMean(std::string_view name, const std::vector<std::string_view>& candidates) {
  const std::string c = closestName(name, candidates);
  return c.empty() ? std::string() : "; did you mean '" + c + "'?";
}

std::string unitSuffix(const KeySpec& k) {
  return k.unit[0] != '\0' ? std::string("(") + k.unit + ")" : std::string();
}

std::string rangeText(const KeySpec& k) {
  const std::string u = k.unit[0] != '\0' && std::string_view(k.unit) != "#" && std::string_view(k.unit) != "int"
                            ? std::string(" ") + k.unit
                            : std::string();
  if (k.minExclusive) return "greater than " + formatDouble(k.min) + " and at most " + formatDouble(k.max) + u;
  return "between " + formatDouble(k.min) + " and " + formatDouble(k.max) + u;
}

//! Splits "name(unit)" into name and unit; unit is nullopt when there are no parentheses.
std::pair<std::string_view, std::optional<std::string_view>> splitKey(std::string_view token) {
  const auto open = token.find('(');
  if (open == std::string_view::npos) return {token, std::nullopt};
  const auto close = token.rfind(')');
  if (close == std::string_view::npos || close < open) return {token.substr(0, open), token.substr(open + 1)};
  return {token.substr(0, open), token.substr(open + 1, close - open - 1)};
}

//! The factor from the unit written with a key to the key's own; `where` prefixes messages
//! ("mission.msn:12: ").
double unitScale(const KeySpec& k, std::optional<std::string_view> unitText, const std::string& where,
                 const std::string& keyText, auto&& fail) {
  // Units: none given means the key's own; a given unit must convert unambiguously.
  double scale = 1.0;
  if (unitText && !unitText->empty() && k.kind != ValueKind::Choice) {
    const auto given = parseUnit(*unitText);
    if (!given) {
      fail(where + keyText + " has the unit '" + std::string(*unitText) + "', which afm does not know; write it in " +
           (k.unit[0] != '\0' ? std::string(k.unit) : std::string("no unit")));
    }
    if (k.unit[0] == '\0') {
      fail(where + k.name + " takes no unit, but '(" + std::string(*unitText) + ")' is given; write '" + k.name +
           " VALUE'");
    }
    const auto own = parseUnit(k.unit);
    const auto factor = convert(1.0, *given, *own);
    if (!factor) {
      fail(where + k.name + " is " + dimensionName(own->dimension) + " in " + k.unit + ", but '(" +
           std::string(*unitText) + ")' is " + dimensionName(given->dimension) + "; write " + k.name + "(" + k.unit +
           ")");
    }
    scale = *factor;
  } else if (unitText && !unitText->empty() && k.kind == ValueKind::Choice) {
    const auto given = parseUnit(*unitText);
    if (!given || given->dimension != Dimension::Count) {
      fail(where + k.name + " takes a name or an integer code, not '(" + std::string(*unitText) + ")'");
    }
  }
  return scale;
}

//! Parses the value words of one key; `where` prefixes messages ("mission.msn:12: ").
Value parseValue(const KeySpec& k, std::optional<std::string_view> unitText, const std::vector<std::string_view>& vals,
                 const std::string& where, const std::string& keyText, auto&& fail) {
  Value v;
  const double scale = unitScale(k, unitText, where, keyText, fail);
  if (vals.empty()) {
    fail(where + keyText + " has no value; write '" + k.name + unitSuffix(k) + " VALUE'");
  }
  auto number = [&](std::string_view w) {
    auto d = parseDouble(w);
    if (!d || !std::isfinite(*d)) {
      std::string hint;
      if (w.find(',') != std::string_view::npos) hint = " (afm reads a decimal point, not a comma)";
      fail(where + keyText + " has the value '" + std::string(w) + "', which is not a number" + hint);
    }
    return *d * scale;
  };
  auto check = [&](double x) {
    const bool low = k.minExclusive ? !(x > k.min) : !(x >= k.min);
    if (low || !(x <= k.max)) {
      fail(where + k.name + unitSuffix(k) + " is " + formatDouble(x) + ", but should be " + rangeText(k));
    }
  };
  auto single = [&]() {
    if (vals.size() > 1) {
      fail(where + keyText + " has " + std::to_string(vals.size()) + " values; it takes one");
    }
    return vals.front();
  };
  switch (k.kind) {
    case ValueKind::Real: {
      v.number = number(single());
      check(v.number);
      break;
    }
    case ValueKind::Integer: {
      v.number = number(single());
      if (v.number != std::floor(v.number)) {
        fail(where + keyText + " is " + formatDouble(v.number) + ", but should be a whole number");
      }
      check(v.number);
      break;
    }
    case ValueKind::Bool: {
      const std::string w = lower(single());
      if (w == "1" || w == "1.0" || w == "true" || w == "yes" || w == "on") {
        v.number = 1;
      } else if (w == "0" || w == "0.0" || w == "false" || w == "no" || w == "off") {
        v.number = 0;
      } else {
        fail(where + keyText + " is '" + w + "', but should be 0 or 1");
      }
      break;
    }
    case ValueKind::Choice: {
      const std::string w = lower(single());
      const auto code = parseInteger(w);
      const ChoiceOption* found = nullptr;
      for (const auto& c : k.choices) {
        if ((code && *code == c.code) || w == c.name) {
          found = &c;
          break;
        }
      }
      if (found == nullptr) {
        std::string list;
        for (const auto& c : k.choices)
          list += (list.empty() ? "" : ", ") + std::string(c.name) + " (" + std::to_string(c.code) + ")";
        fail(where + keyText + " is '" + w + "', but should be one of " + list);
      }
      v.number = found->code;
      v.choice = found->name;
      break;
    }
    case ValueKind::Points: {
      if (vals.size() % 2 != 0) {
        fail(where + keyText + " has " + std::to_string(vals.size()) + " numbers; give NORTH EAST pairs");
      }
      for (std::size_t i = 0; i + 1 < vals.size(); i += 2) v.points.push_back({number(vals[i]), number(vals[i + 1])});
      break;
    }
  }
  return v;
}

//! Arguments without which a behavior cannot run: the zone limits, the timer's time, the
//! waypoint list and the feature's depth. Others without a default mean "not set".
bool isRequired(std::string_view type, const KeySpec& k) {
  if (!std::isnan(k.defaultValue) || k.kind == ValueKind::Choice) return false;
  const std::string_view n(k.name);
  if (n.size() > 4 && n.substr(n.size() - 4) == "_lim") return true;
  return (type == "mission_timer" && n == "time") || (type == "waypoint" && n == "point") ||
         (type == "trench_finder" && n == "detect_thresh");
}

void checkBehavior(const Behavior& b, const std::string& source) {
  const std::string where = source + ":" + std::to_string(b.line) + ": ";
  for (const auto& k : b.spec->args) {
    if (isRequired(b.type, k) && !b.has(k.name)) {
      throw ParseError(where + "behavior " + b.type + " needs 'b_arg: " + k.name + unitSuffix(k) + " VALUE'");
    }
  }
  if (b.type == "setpoint" && !b.has("heading") && !b.has("depth") && !b.has("speed")) {
    throw ParseError(where +
                     "behavior setpoint asks for nothing; give at least one of heading(deg), depth(m), speed(m/s)");
  }
  if (b.has("north_lim") && b.has("south_lim") && !(b.number("north_lim") > b.number("south_lim"))) {
    throw ParseError(where + "behavior " + b.type + " has north_lim " + formatDouble(b.number("north_lim")) +
                     " m not north of south_lim " + formatDouble(b.number("south_lim")) + " m");
  }
  if (b.has("east_lim") && b.has("west_lim") && !(b.number("east_lim") > b.number("west_lim"))) {
    throw ParseError(where + "behavior " + b.type + " has east_lim " + formatDouble(b.number("east_lim")) +
                     " m not east of west_lim " + formatDouble(b.number("west_lim")) + " m");
  }
  if (b.type == "trench_finder" && b.choice("detect_type") == "depth_range" && !b.has("detect_thresh2")) {
    throw ParseError(where + "trench_finder with detect_type depth_range needs 'b_arg: detect_thresh2(m) VALUE'");
  }
}

void checkSensors(const Mission& m) {
  const int beacons = static_cast<int>(m.sensor("u_lbl_beacon_number"));
  for (int i = 1; i <= beacons; ++i) {
    for (const char* axis : {"north", "east", "depth"}) {
      const std::string key = "u_lbl_" + std::to_string(i) + axis;
      if (!m.has(key)) {
        throw ParseError(m.where("u_lbl_beacon_number") + ": u_lbl_beacon_number is " + std::to_string(beacons) +
                         ", but beacon " + std::to_string(i) + " has no " + key + "(m)");
      }
    }
  }
  if (m.sensorChoice("nav_mode") == "lbl" && beacons < 3) {
    throw ParseError(m.where("nav_mode") + ": nav_mode lbl needs at least 3 beacons, but u_lbl_beacon_number is " +
                     std::to_string(beacons));
  }
  if (m.sensor("vehicle_min_speed") > m.sensor("vehicle_max_speed")) {
    throw ParseError(m.where("vehicle_min_speed") + ": vehicle_min_speed(m/s) " +
                     formatDouble(m.sensor("vehicle_min_speed")) + " is above vehicle_max_speed(m/s) " +
                     formatDouble(m.sensor("vehicle_max_speed")));
  }
  for (std::size_t i = 0; i < m.behaviors.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (m.behaviors[i].priority == m.behaviors[j].priority) {
        throw ParseError(m.source + ":" + std::to_string(m.behaviors[i].line) + ": behavior " + m.behaviors[i].type +
                         " has priority " + std::to_string(m.behaviors[i].priority) + ", the same as " +
                         m.behaviors[j].type + " at line " + std::to_string(m.behaviors[j].line) +
                         "; give each behavior its own priority");
      }
    }
  }
}

}  // namespace

namespace {

std::string kindName(ValueKind k) {
  switch (k) {
    case ValueKind::Real:
      return "a number";
    case ValueKind::Integer:
      return "a whole number";
    case ValueKind::Bool:
      return "a flag";
    case ValueKind::Choice:
      return "a choice";
    case ValueKind::Points:
      return "a list of points";
  }
  return "a value";
}

//! The declared argument `name` of `b`, or an afm::Error naming the bug.
const KeySpec& declaredArg(const Behavior& b, std::string_view name, const char* accessor) {
  if (b.spec == nullptr) {
    throw Error("afm asked a behavior without a type for its argument '" + std::string(name) + "' (via " + accessor +
                "); this is a bug in afm");
  }
  const KeySpec* k = findArg(*b.spec, name);
  if (k == nullptr) {
    const std::string c = closestName(name, argNames(*b.spec));
    const std::string hint = c.empty() ? std::string() : " (did you mean '" + c + "'?)";
    throw Error("afm asked behavior " + b.type + " for the argument '" + std::string(name) + "' (via " + accessor +
                "), which " + b.type + " does not declare" + hint + "; this is a bug in afm");
  }
  return *k;
}

//! The declared sensor key `key`, or an afm::Error naming the bug.
const KeySpec& declaredSensor(std::string_view key, const char* accessor) {
  const KeySpec* k = findSensorKey(key);
  if (k == nullptr) {
    const std::string c = closestName(key, sensorNames());
    const std::string hint = c.empty() ? std::string() : " (did you mean '" + c + "'?)";
    throw Error("afm asked the mission for the sensor key '" + std::string(key) + "' (via " + accessor +
                "), which is not a sensor key" + hint + "; this is a bug in afm");
  }
  return *k;
}

void requireKind(const KeySpec& k, bool ok, const std::string& owner, const char* accessor) {
  if (!ok) {
    throw Error("afm asked " + owner + " for '" + k.name + "' via " + accessor + ", but it is " + kindName(k.kind) +
                "; this is a bug in afm");
  }
}

std::string defaultChoice(const KeySpec& k) {
  for (const auto& c : k.choices) {
    if (c.code == static_cast<int>(k.defaultValue)) return c.name;
  }
  return {};
}

}  // namespace

double Behavior::number(std::string_view name) const {
  const KeySpec& k = declaredArg(*this, name, "number()");
  requireKind(k, k.kind != ValueKind::Points, "behavior " + type, "number()");
  auto it = args.find(name);
  return it != args.end() ? it->second.number : k.defaultValue;
}

std::string Behavior::choice(std::string_view name) const {
  const KeySpec& k = declaredArg(*this, name, "choice()");
  requireKind(k, k.kind == ValueKind::Choice, "behavior " + type, "choice()");
  auto it = args.find(name);
  return it != args.end() ? it->second.choice : defaultChoice(k);
}

bool Behavior::has(std::string_view name) const {
  if (spec != nullptr && findArg(*spec, name) != nullptr) return args.find(name) != args.end();
  for (const auto& other : behaviorTypes()) {
    if (findArg(other, name) != nullptr) return false;
  }
  (void)declaredArg(*this, name, "has()");  // throws, naming the closest argument of this type
  return false;
}

const std::vector<std::array<double, 2>>& Behavior::points(std::string_view name) const {
  const KeySpec& k = declaredArg(*this, name, "points()");
  requireKind(k, k.kind == ValueKind::Points, "behavior " + type, "points()");
  auto it = args.find(name);
  return it != args.end() ? it->second.points : kNoPoints;
}

double Mission::sensor(std::string_view key) const {
  const KeySpec& k = declaredSensor(key, "sensor()");
  requireKind(k, k.kind != ValueKind::Points, "the mission", "sensor()");
  auto it = sensors.find(key);
  return it != sensors.end() ? it->second.number : k.defaultValue;
}

std::string Mission::sensorChoice(std::string_view key) const {
  const KeySpec& k = declaredSensor(key, "sensorChoice()");
  requireKind(k, k.kind == ValueKind::Choice, "the mission", "sensorChoice()");
  auto it = sensors.find(key);
  return it != sensors.end() ? it->second.choice : defaultChoice(k);
}

bool Mission::has(std::string_view key) const {
  (void)declaredSensor(key, "has()");
  return sensors.find(key) != sensors.end();
}

std::string Mission::where(std::string_view key) const {
  (void)declaredSensor(key, "where()");
  auto it = sensors.find(key);
  if (it != sensors.end() && it->second.line > 0) return source + ":" + std::to_string(it->second.line);
  // A value given by an override is named by it ("override 'real_x=9000'", the option marked
  // for a program to spell as its own: the afm binary's --set), not by the script.
  if (it != sensors.end() && !it->second.asWritten.empty()) return it->second.asWritten;
  return source;
}

std::vector<std::string> Mission::unmodelledKeys() const {
  std::vector<std::string> out;
  for (const auto& k : sensorKeys()) {
    if (!k.modelled && has(k.name)) out.emplace_back(k.name);
  }
  for (const auto& b : behaviors) {
    for (const auto& k : b.spec->args) {
      if (!k.modelled && b.has(k.name)) out.push_back(b.type + "." + k.name);
    }
  }
  return out;
}

const Behavior* Mission::behavior(std::string_view type) const {
  for (const auto& b : behaviors) {
    if (b.type == type) return &b;
  }
  return nullptr;
}

std::string Mission::toScript() const {
  auto valueText = [](const KeySpec& k, const Value& v) {
    switch (k.kind) {
      case ValueKind::Choice:
        return v.choice;
      case ValueKind::Points: {
        std::string s;
        for (const auto& p : v.points) {
          if (!s.empty()) s.push_back(' ');
          s.append(formatDouble(p[0])).push_back(' ');
          s.append(formatDouble(p[1]));
        }
        return s;
      }
      default:
        return formatDouble(v.number);
    }
  };
  std::string out = "# " + name + ", as run by afm (values in each key's own unit)\n";
  out += "P_state: " + (pState.empty() ? std::string("one") : pState) + "\n";
  for (const auto& k : sensorKeys()) {
    auto it = sensors.find(k.name);
    if (it != sensors.end())
      out += "sensor: " + std::string(k.name) + unitSuffix(k) + " " + valueText(k, it->second) + "\n";
  }
  for (const auto& b : behaviors) {
    out += "behavior: " + b.type + " " + std::to_string(b.priority) + "\n";
    for (const auto& k : b.spec->args) {
      auto it = b.args.find(k.name);
      if (it != b.args.end())
        out += "b_arg: " + std::string(k.name) + unitSuffix(k) + " " + valueText(k, it->second) + "\n";
    }
  }
  return out;
}

Mission parseMission(std::string_view text, const std::string& source) {
  Mission m;
  m.source = source;
  m.name = std::filesystem::path(source).stem().string();
  auto fail = [](const std::string& msg) { throw ParseError(msg); };
  std::size_t pos = 0;
  int lineNo = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) {
      // '#' starts a comment, except inside a unit such as "(#)".
      const auto paren = line.find("(#)");
      if (paren == std::string_view::npos || paren + 1 != hash) {
        line = line.substr(0, hash);
      } else if (const auto next = line.find('#', hash + 1); next != std::string_view::npos) {
        line = line.substr(0, next);
      }
    }
    line = trim(line);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    const std::string where = source + ":" + std::to_string(lineNo) + ": ";
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) {
      fail(where + "'" + std::string(line) +
           "' is not a statement; write 'sensor: KEY(UNIT) VALUE', "
           "'behavior: NAME PRIORITY' or 'b_arg: KEY(UNIT) VALUE'");
    }
    const std::string statement(trim(line.substr(0, colon)));
    const auto rest = words(line.substr(colon + 1));
    if (statement == "P_state") {
      if (rest.size() != 1) fail(where + "P_state takes one name, as in 'P_state: one'");
      if (rest[0] != "one") {
        fail(where + "P_state '" + std::string(rest[0]) +
             "' is not yet supported; afm runs single-state missions ('P_state: one')");
      }
      m.pState = std::string(rest[0]);
    } else if (statement == "sensor") {
      if (rest.empty()) fail(where + "sensor: needs a key and a value, as in 'sensor: real_u(m/s) 1.4'");
      const auto [key, unit] = splitKey(rest[0]);
      const KeySpec* k = findSensorKey(key);
      if (k == nullptr) {
        std::string hint = didYouMean(key, sensorNames());
        fail(where + "sensor '" + std::string(key) + "' is not a key afm knows" +
             (hint.empty() ? "; docs/mission-format.md lists them all" : hint));
      }
      if (auto it = m.sensors.find(k->name); it != m.sensors.end()) {
        fail(where + "sensor " + k->name + " is given twice (first at line " + std::to_string(it->second.line) + ")");
      }
      Value v = parseValue(*k, unit, {rest.begin() + 1, rest.end()}, where, std::string(rest[0]), fail);
      v.line = lineNo;
      v.asWritten = std::string(line);
      m.sensors.emplace(k->name, std::move(v));
    } else if (statement == "behavior") {
      if (rest.empty()) fail(where + "behavior: needs a name and a priority, as in 'behavior: setpoint 3'");
      const BehaviorSpec* spec = findBehavior(rest[0]);
      if (spec == nullptr) {
        std::string hint = didYouMean(rest[0], behaviorNames());
        std::string list;
        for (const auto& b : behaviorTypes()) list += (list.empty() ? "" : ", ") + std::string(b.name);
        fail(where + "behavior '" + std::string(rest[0]) + "' is not one afm knows" +
             (hint.empty() ? "; the behaviors are " + list : hint));
      }
      if (rest.size() < 2) {
        fail(where + "behavior " + spec->name + " has no priority; write 'behavior: " + spec->name +
             " PRIORITY' (a whole number, lower is stronger)");
      }
      // A whole number, written as an integer or as "2.0"; one outside int's range would not
      // survive the conversion (found by fuzzing: "15555…5" was undefined behaviour).
      const auto prio = parseInteger(rest[1]);
      const auto prioD = parseDouble(rest[1]);
      constexpr double kMinPriority = std::numeric_limits<int>::min();
      constexpr double kMaxPriority = std::numeric_limits<int>::max();
      int priority = 0;
      if (prio && *prio >= std::numeric_limits<int>::min() && *prio <= std::numeric_limits<int>::max()) {
        priority = static_cast<int>(*prio);
      } else if (!prio && prioD && *prioD == std::floor(*prioD) && *prioD >= kMinPriority && *prioD <= kMaxPriority) {
        priority = static_cast<int>(*prioD);
      } else if (prio || (prioD && *prioD == std::floor(*prioD))) {
        fail(where + "behavior " + spec->name + " has the priority '" + std::string(rest[1]) +
             "', but a priority is a whole number from " + std::to_string(std::numeric_limits<int>::min()) + " to " +
             std::to_string(std::numeric_limits<int>::max()) + " (lower is stronger)");
      } else {
        fail(where + "behavior " + spec->name + " has the priority '" + std::string(rest[1]) +
             "', but a priority is a whole number (lower is stronger)");
      }
      if (rest.size() > 2)
        fail(where + "behavior " + spec->name + " takes a priority only; put arguments on b_arg: lines");
      Behavior b;
      b.spec = spec;
      b.type = spec->name;
      b.priority = priority;
      b.line = lineNo;
      m.behaviors.push_back(std::move(b));
    } else if (statement == "b_arg") {
      if (m.behaviors.empty())
        fail(where + "b_arg: comes before any behavior; put it after the 'behavior:' line it belongs to");
      Behavior& b = m.behaviors.back();
      if (rest.empty()) fail(where + "b_arg: needs a key and a value, as in 'b_arg: time(s) 600'");
      const auto [key, unit] = splitKey(rest[0]);
      const KeySpec* k = findArg(*b.spec, key);
      if (k == nullptr) {
        std::string hint = didYouMean(key, argNames(*b.spec));
        std::string list;
        for (const auto& a : b.spec->args) list += (list.empty() ? "" : ", ") + std::string(a.name);
        fail(where + "b_arg '" + std::string(key) + "' is not an argument of " + b.type +
             (hint.empty() ? "; its arguments are " + list : hint));
      }
      Value v = parseValue(*k, unit, {rest.begin() + 1, rest.end()}, where, std::string(rest[0]), fail);
      v.line = lineNo;
      v.asWritten = std::string(line);
      if (auto it = b.args.find(k->name); it != b.args.end()) {
        if (k->kind != ValueKind::Points) {
          fail(where + "b_arg " + k->name + " of " + b.type + " is given twice (first at line " +
               std::to_string(it->second.line) + ")");
        }
        it->second.points.insert(it->second.points.end(), v.points.begin(), v.points.end());
      } else {
        b.args.emplace(k->name, std::move(v));
      }
    } else {
      std::string hint = didYouMean(statement, {"P_state", "sensor", "behavior", "b_arg"});
      fail(where + "'" + statement + ":' is not a statement" +
           (hint.empty() ? "; write sensor:, behavior:, b_arg: or P_state:" : hint));
    }
    if (end == text.size()) break;
  }
  if (m.behaviors.empty()) {
    throw ParseError(source + " has no behavior; a mission needs at least 'behavior: mission_timer 1' and its time(s)");
  }
  if (m.behavior("mission_timer") == nullptr) {
    throw ParseError(source + " has no mission_timer; add 'behavior: mission_timer 1' and 'b_arg: time(s) SECONDS'");
  }
  checkMission(m);
  return m;
}

Mission loadMission(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open '" + path.string() + "': no such file");
  if (std::filesystem::is_directory(path, ec))
    throw IoError("'" + path.string() + "' is a directory, not a mission script");
  return parseMission(readTextFile(path), path.string());
}

void checkMission(const Mission& mission) {
  for (const auto& b : mission.behaviors) checkBehavior(b, mission.source);
  checkSensors(mission);
}

namespace {

//! What the key of an override names: a sensor key, or an argument of a behavior of the mission.
struct OverrideTarget {
  static constexpr std::size_t kSensor = std::numeric_limits<std::size_t>::max();
  std::size_t behavior = kSensor;  //!< the index of the behavior in the mission, or kSensor
  const KeySpec* key = nullptr;
  std::optional<std::string_view> unit;
  std::string_view keyText;  //!< the key as written, without the behavior ("time(s)")
};

//! Finds the target of the key `lhs` ("KEY[(UNIT)]" or "BEHAVIOR.ARG[(UNIT)]") in `mission`
//! and checks its unit, as an override and a sweep's axis take it; `prefix` starts messages and
//! `form` is how the override is written ("=VALUE" after the key, or nothing).
OverrideTarget overrideTarget(const Mission& mission, std::string_view lhs, const std::string& prefix,
                              std::string_view form) {
  auto fail = [&](const std::string& msg) { throw UsageError(msg); };
  OverrideTarget t;
  const auto dot = lhs.find('.');
  if (dot == std::string_view::npos || lhs.find('(') < dot) {
    const auto [key, unit] = splitKey(lhs);
    t.key = findSensorKey(key);
    if (t.key == nullptr) {
      std::string hint = didYouMean(key, sensorNames());
      fail(prefix + "'" + std::string(key) + "' is not a sensor key" +
           (hint.empty() ? "; for a behavior argument write BEHAVIOR.ARG" + std::string(form) : hint));
    }
    t.unit = unit;
    t.keyText = lhs;
  } else {
    const std::string_view type = lhs.substr(0, dot);
    auto it = std::find_if(mission.behaviors.begin(), mission.behaviors.end(),
                           [&](const Behavior& b) { return b.type == type; });
    if (it == mission.behaviors.end()) {
      std::string names;
      for (const auto& b : mission.behaviors) names += (names.empty() ? "" : ", ") + b.type;
      fail(prefix + "the mission has no behavior '" + std::string(type) + "'; it has " + names);
    }
    const auto [key, unit] = splitKey(lhs.substr(dot + 1));
    t.key = findArg(*it->spec, key);
    if (t.key == nullptr) {
      std::string hint = didYouMean(key, argNames(*it->spec));
      fail(prefix + "'" + std::string(key) + "' is not an argument of " + it->type + hint);
    }
    t.behavior = static_cast<std::size_t>(it - mission.behaviors.begin());
    t.unit = unit;
    t.keyText = lhs.substr(dot + 1);
  }
  unitScale(*t.key, t.unit, prefix, std::string(t.keyText), fail);
  return t;
}

}  // namespace

void applyOverride(Mission& mission, std::string_view assignment) {
  const std::string what = option("override") + " '" + std::string(assignment) + "'";
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw UsageError(what + " should read KEY=VALUE, e.g. " + option("override") + " real_current_east=0.15");
  const auto vals = words(assignment.substr(eq + 1));
  const std::string prefix = what + ": ";
  // Every check comes before the one change, so a rejected override leaves the mission as it was.
  const auto t = overrideTarget(mission, trim(assignment.substr(0, eq)), prefix, "=VALUE");
  Value v = parseValue(*t.key, t.unit, vals, prefix, std::string(t.keyText),
                       [](const std::string& msg) { throw UsageError(msg); });
  v.asWritten = what;
  auto& values = t.behavior == OverrideTarget::kSensor ? mission.sensors : mission.behaviors[t.behavior].args;
  values.insert_or_assign(t.key->name, std::move(v));
}

void checkOverrideKey(const Mission& mission, std::string_view key) {
  (void)overrideTarget(mission, trim(key), "", "");
}

void applyOverrides(Mission& mission, const std::vector<std::string>& assignments) {
  if (assignments.empty()) return;
  Mission changed = mission;
  for (const auto& a : assignments) applyOverride(changed, a);
  try {
    checkMission(changed);
  } catch (const ParseError& e) {
    // A message that names its cause by a value an override gave (Mission::where) says enough.
    const std::string message = markedMessage(e);
    if (message.starts_with(option("override") + " '")) throw UsageError(message);
    std::string given;
    for (const auto& a : assignments) given += (given.empty() ? "" : " ") + option("override") + " '" + a + "'";
    throw UsageError("with " + given + ": " + message);
  }
  mission = std::move(changed);
}

}  // namespace afm::mission
