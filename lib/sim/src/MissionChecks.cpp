// Checks of a mission's settings against one another that `afm simulate` warns of before
// flying: they make a run poor, not impossible.
#include <cmath>

#include "afm/core/Numbers.hpp"
#include "afm/sim/Simulation.hpp"

namespace afm::sim {

std::vector<std::string> cellSizeWarnings(const mission::Mission& mission) {
  std::vector<std::string> out;
  const double turn = mission.sensor("vehicle_turn_radius");
  if (!(turn > 0)) return out;
  for (const auto& b : mission.behaviors) {
    if (b.type != "trench_finder") continue;
    // The rule is about the follow that steers from cell to cell: the region follow, and the
    // contour follow without tracking. Contour tracking follows the contour itself, whatever
    // the cells, and steers to a cell only to pick a contour up again.
    const bool region = b.choice("follow_mode") == "region";
    const bool tracking = b.number("contour_tracking") != 0;
    if (tracking && !region) continue;
    const double cell = b.number("cell_size");
    if (!(cell < 2 * turn)) continue;
    out.push_back(mission.source + ":" + std::to_string(b.line) + ": the cell_size of " + b.type + " (" +
                  formatDouble(cell) + " m) is less than twice the vehicle's turning radius (vehicle_turn_radius " +
                  formatDouble(turn) + " m), so in its cell-by-cell follow (" +
                  (region ? std::string("follow_mode region") : std::string("contour_tracking 0")) +
                  ") the vehicle cannot turn onto a cell next to the one it is in; give cell_size " +
                  formatDouble(2 * turn) + " m or more");
  }
  return out;
}

}  // namespace afm::sim
