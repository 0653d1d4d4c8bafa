// Fuzzes the --set override parser (afm::mission::applyOverrides) on a mission that has a
// behavior of each kind the overrides are most often aimed at. Each line of the input is
// one override; all of them are applied together, as repeated --set options are.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/mission/Mission.hpp"

namespace {

constexpr std::string_view kBase =
    "P_state: one\n"
    "sensor: real_u(m/s) 1.4\n"
    "sensor: real_z(m) 1.5\n"
    "sensor: real_current_east(m/s) 0\n"
    "sensor: u_lbl_beacon_number(#) 1\n"
    "sensor: u_lbl_1north(m) 500.0\n"
    "sensor: u_lbl_1east(m) 500.0\n"
    "sensor: u_lbl_1depth(m) 10.0\n"
    "behavior: mission_timer 1\n"
    "b_arg: time(s) 2400.0\n"
    "behavior: trench_finder 2\n"
    "b_arg: north_lim(m) 1600.0\n"
    "b_arg: south_lim(m) 200.0\n"
    "b_arg: east_lim(m) 2000.0\n"
    "b_arg: west_lim(m) 200.0\n"
    "b_arg: detect_thresh(m) 7.0\n"
    "behavior: waypoint 3\n"
    "b_arg: point(m) 10 20 30 40\n"
    "behavior: setpoint 4\n"
    "b_arg: depth(m) 1.5\n"
    "b_arg: speed(m/s) 1.0\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const afm::mission::Mission base = afm::mission::parseMission(kBase, "fuzz.msn");
  afm::mission::Mission m = base;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    overrides.emplace_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  try {
    afm::mission::applyOverrides(m, overrides);
  } catch (const afm::Error&) {
    // A refused set of overrides must leave the mission as it was.
    if (m.toScript() != base.toScript()) __builtin_trap();
  }
  // The mission after overrides is written into a run directory and must read back.
  const auto script = m.toScript();
  (void)afm::mission::parseMission(script, "fuzz.msn");
  return 0;
}
