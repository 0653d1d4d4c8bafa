#include "afm/mission/Schema.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "afm/core/Numbers.hpp"

namespace afm::mission {
namespace {

constexpr double kReq = std::numeric_limits<double>::quiet_NaN();  // required, or "not set"
constexpr double kBig = 1e7;

using K = KeySpec;
// One letter a kind, so that each row of the table below stays on one line.
// NOLINTBEGIN(readability-identifier-naming)
constexpr ValueKind R = ValueKind::Real;
constexpr ValueKind I = ValueKind::Integer;
constexpr ValueKind B = ValueKind::Bool;
constexpr ValueKind C = ValueKind::Choice;
constexpr ValueKind P = ValueKind::Points;
// NOLINTEND(readability-identifier-naming)

constexpr std::array kNavModes = {
    ChoiceOption{"auto", 0, "LBL when the script gives beacons, dead reckoning otherwise"},
    ChoiceOption{"lbl", 1, "long-baseline fixes, dead reckoning between them"},
    ChoiceOption{"dead_reckoning", 2, "compass and speed log only"},
};

// Keys of the appendix A script come first, in its order; afm's own keys follow.
constexpr std::array kSensorKeys = {
    K{"speed_bias_noise", "m/s", R, 0, -2, 2, true, "constant bias of the speed log (the thesis' speed error)"},
    K{"compass_bias_noise", "deg", R, 0, -45, 45, true, "constant bias of the compass (the thesis' heading error)"},
    K{"real_current_north", "m/s", R, 0, -3, 3, true,
      "water current, north component (truth; the vehicle is not told)"},
    K{"real_current_east", "m/s", R, 0, -3, 3, true, "water current, east component"},
    K{"current_noise", "m/s", R, 0, 0, 1, true,
      "standard deviation of a slowly varying (Gauss-Markov, 600 s) perturbation of each current component"},
    K{"real_acc_noise", "m/s^2", R, 0, 0, 1, true, "white surge acceleration disturbance, standard deviation"},
    K{"c_weight1_drop", "bool", B, 0, 0, 1, false, "drop weight 1 released (ballast; not simulated)"},
    K{"c_weight2_drop", "bool", B, 0, 0, 1, false, "drop weight 2 released (ballast; not simulated)"},
    K{"real_wdw1", "N", R, 0, 0, 1e4, false, "weight of drop weight 1 (not simulated)"},
    K{"real_wdw2", "N", R, 0, 0, 1e4, false, "weight of drop weight 2 (not simulated)"},
    K{"real_veh_w", "N", R, 1173, 0, 1e5, false, "vehicle weight in air (not simulated: trimmed neutral)"},
    K{"real_veh_b", "N", R, 1173, 0, 1e5, false, "vehicle buoyancy (not simulated: trimmed neutral)"},
    K{"c_modem_active", "bool", B, 1, 0, 1, false, "acoustic modem on (not simulated)"},
    K{"uo_depth_map_k", "", R, 0.5, 0, 100, false,
      "gain of the on-board depth map of the original code (not simulated)"},
    K{"real_depth_noise", "m", R, 0, 0, 10, true, "depth sensor noise, standard deviation"},
    K{"real_sonar_frac_dropout", "0-1", R, 0, 0, 1, true, "share of altimeter pings that return nothing"},
    K{"real_z", "m", R, 1.5, 0, 1000, true, "true depth at launch"},
    K{"real_u", "m/s", R, 1.4, 0, 3, true, "true speed through the water at launch"},
    K{"uo_control_kpp", "", R, 1, 0, 100, true, "depth loop: proportional gain (rad of pitch per m of depth error)"},
    K{"uo_control_kdp", "", R, 0.9, 0, 100, true, "depth loop: derivative gain (rad per m/s of depth rate)"},
    K{"uo_control_kip", "", R, 0.2, 0, 100, true, "depth loop: integral gain (rad per m·s)"},
    K{"uo_control_kph", "", R, 0.5, 0, 100, true,
      "heading loop: proportional gain (rad/s of yaw rate per rad of error)"},
    K{"uo_control_kdh", "", R, 1.5, 0, 100, true, "heading loop: derivative gain (on the yaw rate)"},
    K{"uo_control_kih", "", R, 0, 0, 100, true, "heading loop: integral gain"},
    K{"u_bottom_noise", "m", R, 0, 0, 10, true, "altimeter range noise, standard deviation"},
    K{"u_bottom_type", "int", I, 7, 0, 100, false, "bottom type code of the original code (not simulated)"},
    K{"real_x", "m", R, kReq, -kBig, kBig, true,
      "true north at launch (local frame; default: the centre of the terrain)"},
    K{"real_y", "m", R, kReq, -kBig, kBig, true, "true east at launch (default: the centre of the terrain)"},
    K{"u_veh_init_north", "m", R, kReq, -kBig, kBig, true, "north the vehicle believes at launch (default: real_x)"},
    K{"u_veh_init_east", "m", R, kReq, -kBig, kBig, true, "east the vehicle believes at launch (default: real_y)"},
    K{"real_psi", "rad", R, 0, -7, 7, true, "true heading at launch, clockwise from north"},
    K{"u_veh_init_heading", "rad", R, kReq, -7, 7, true, "heading the vehicle believes at launch (default: real_psi)"},
    K{"real_lbl_timing_noise", "ms", R, 0, 0, 1000, true, "LBL two-way travel time noise, standard deviation"},
    K{"u_lbl_beacon_number", "#", I, 0, 0, 8, true,
      "number of LBL beacons (their positions: u_lbl_<i>north/east/depth)"},
#define AFM_BEACON(i)                                                                        \
  K{"u_lbl_" #i "north", "m", R, kReq, -kBig, kBig, true, "LBL beacon " #i ": north"},       \
      K{"u_lbl_" #i "east", "m", R, kReq, -kBig, kBig, true, "LBL beacon " #i ": east"}, K { \
    "u_lbl_" #i "depth", "m", R, kReq, 0, 1e4, true, "LBL beacon " #i ": depth"              \
  }
    AFM_BEACON(1),
    AFM_BEACON(2),
    AFM_BEACON(3),
    AFM_BEACON(4),
    AFM_BEACON(5),
    AFM_BEACON(6),
    AFM_BEACON(7),
    AFM_BEACON(8),
#undef AFM_BEACON
    // afm's own keys.
    K{"nav_mode", "", C, 0, 0, 0, true, "navigation", kNavModes},
    K{"lbl_sound_speed", "m/s", R, 1480, 1300, 1700, true, "speed of sound used to turn travel times into ranges"},
    K{"lbl_ping_interval", "s", R, 3, 0.2, 600, true, "time between LBL interrogations"},
    K{"lbl_turnaround", "ms", R, 10, 0, 1000, true, "beacon turn-around delay (known to the navigator and subtracted)"},
    K{"lbl_gate",
      "",
      R,
      3.7,
      0,
      100,
      true,
      "an LBL fix whose innovation exceeds this many standard deviations is rejected as an outlier",
      {},
      true},
    K{"nav_drift", "m/s", R, 0.2, 0, 5, true,
      "the drift rate the navigator allows dead reckoning between fixes (its process noise)"},
    K{"gps_noise", "m", R, 3, 0, 100, true, "surface GPS fix noise, standard deviation per axis"},
    K{"gps_surface_depth", "m", R, 0.3, 0, 5, true,
      "the vehicle gets GPS fixes while shallower than this (at the surface)"},
    K{"gps_fix_interval", "s", R, 30, 0, 1e5, true, "time between GPS fixes while at the surface", {}, true},
    K{"gps_surface_every", "s", R, 0, 0, 1e6, true,
      "every this long the vehicle surfaces for a GPS fix and dives again, whatever behavior holds the heading: the "
      "depth command is the surface until the fix is taken (0: never)"},
    K{"compass_noise", "deg", R, 0, 0, 45, true, "compass noise, standard deviation"},
    K{"speed_noise", "m/s", R, 0, 0, 1, true, "speed log noise, standard deviation"},
    K{"speed_scale_noise", "", R, 0, -0.5, 0.5, true,
      "scale error of the speed log: it reads (1 + this) times the speed through the water, before its bias"},
    K{"sonar_cone", "deg", R, 20, 0, 90, true, "altimeter beam, full cone angle", {}, true},
    K{"sonar_max_range", "m", R, 40, 0, 500, true, "altimeter maximum range", {}, true},
    K{"sonar_rate", "Hz", R, 5, 0, 50, true, "altimeter ping rate", {}, true},
    K{"sonar_false_return", "0-1", R, 0, 0, 1, true, "share of pings answered by a false return at a random range"},
    K{"sonar_specular", "bool", B, 1, 0, 1, true,
      "lose the return when the bottom normal is farther from the beam axis than the half cone (specular bottom)"},
    K{"sonar_filter_window", "#", I, 5, 1, 200, true, "moving-window filter of the bottom depth: pings averaged"},
    K{"vehicle_min_speed", "m/s", R, 0.5, 0, 3, true,
      "lowest speed with fin authority; commands below are raised to it"},
    K{"vehicle_max_speed", "m/s", R, 2.0, 0, 5, true, "highest speed", {}, true},
    K{"vehicle_turn_radius",
      "m",
      R,
      8,
      0,
      1000,
      true,
      "tightest turning radius at any speed; trench_finder's contour tracking scales its distances with it",
      {},
      true},
    K{"vehicle_surge_tau", "s", R, 5, 0, 1000, true, "time constant of the speed response", {}, true},
    K{"vehicle_yaw_tau", "s", R, 1, 0, 100, true, "time constant of the yaw-rate response", {}, true},
    K{"vehicle_pitch_tau", "s", R, 1.5, 0, 100, true, "time constant of the pitch response", {}, true},
    K{"vehicle_max_pitch", "deg", R, 25, 0, 80, true, "largest pitch angle", {}, true},
    K{"vehicle_turn_speed_loss", "0-1", R, 0.2, 0, 0.9, true, "share of speed lost in the tightest turn"},
    K{"vehicle_sideslip", "deg", R, 4, 0, 30, true,
      "side-slip angle in the tightest turn (the speed log does not see it)"},
    K{"feature_drift_north", "m/s", R, 0, -3, 3, true,
      "the whole terrain drifts at this velocity, north (thesis §5.1.1)"},
    K{"feature_drift_east", "m/s", R, 0, -3, 3, true, "terrain drift, east"},
    K{"sim_dt", "s", R, 0.1, 0, 1, true, "simulation step", {}, true},
};

constexpr std::array kTimerArgs = {
    K{"time", "s", R, kReq, 0, 1e7, true, "the mission ends this long after launch", {}, true},
};
constexpr std::array kSetpointArgs = {
    K{"heading", "deg", R, kReq, -720, 720, true, "heading to hold (not set: leave heading to others)"},
    K{"depth", "m", R, kReq, 0, 1e4, true, "depth to hold"},
    K{"speed", "m/s", R, kReq, 0, 5, true, "speed to hold"},
    K{"time", "s", R, kReq, 0, 1e7, true, "stop asking after this time (not set: for the whole mission)", {}, true},
};
constexpr std::array kWaypointArgs = {
    K{"point", "m", P, kReq, -kBig, kBig, true,
      "waypoints as NORTH EAST pairs, in order (repeat the line or list pairs)"},
    K{"capture_radius", "m", R, 5, 0, 1e4, true, "a waypoint is reached within this distance", {}, true},
    K{"speed", "m/s", R, kReq, 0, 5, true, "speed to ask for (not set: leave speed to others)"},
    K{"depth", "m", R, kReq, 0, 1e4, true, "depth to ask for"},
    K{"repeat", "bool", B, 0, 0, 1, true, "start again from the first waypoint after the last"},
};
#define AFM_ZONE(req)                                                                          \
  K{"north_lim", "m", R, req, -kBig, kBig, true, "search zone: northern limit (local north)"}, \
      K{"south_lim", "m", R, req, -kBig, kBig, true, "search zone: southern limit"},           \
      K{"east_lim", "m", R, req, -kBig, kBig, true, "search zone: eastern limit"}, K {         \
    "west_lim", "m", R, req, -kBig, kBig, true, "search zone: western limit"                   \
  }
constexpr std::array kBoundaryArgs = {
    AFM_ZONE(kReq),
    K{"margin", "m", R, 10, 0, 1e4, true, "once outside, head for the zone centre until this far inside"},
};
constexpr std::array kSpiralArgs = {
    AFM_ZONE(kReq),
    K{"center_north", "m", R, kReq, -kBig, kBig, true, "centre of the spiral (default: the vehicle's position)"},
    K{"center_east", "m", R, kReq, -kBig, kBig, true, "centre of the spiral, east"},
    K{"interval", "m", R, 2.5, 0, 1e4, true, "search interval; the lap spacing is 2π times it", {}, true},
};
constexpr std::array kLaneAxes = {
    ChoiceOption{"auto", 0, "along the zone's long axis"},
    ChoiceOption{"north_south", 1, "lanes run north-south"},
    ChoiceOption{"east_west", 2, "lanes run east-west"},
};
constexpr std::array kDetectTypes = {
    ChoiceOption{"depth", 0, "bottom deeper than detect_thresh (a region)"},
    ChoiceOption{"slope", 1, "along-track slope steeper than slope_thresh"},
    ChoiceOption{"contour", 2, "a crossing of detect_thresh, or a depth within dead_band of it"},
    ChoiceOption{"depth_range", 3, "bottom depth between detect_thresh and detect_thresh2"},
    ChoiceOption{"contour_or_slope", 4, "a contour or a slope detection"},
    ChoiceOption{"depth_and_slope", 5, "deeper than detect_thresh and steeper than slope_thresh"},
};
constexpr std::array kFollowModes = {
    ChoiceOption{"contour", 0, "follow the contour"},
    ChoiceOption{"region", 1, "map the region inside the contour"},
    ChoiceOption{"region_outside", 2, "map the region outside the contour"},
};
constexpr std::array kLawnmowerArgs = {
    AFM_ZONE(kReq),
    K{"lane_spacing", "m", R, 10, 0, 1e4, true, "distance between lanes", {}, true},
    K{"lane_axis", "", C, 0, 0, 0, true, "direction of the lanes", kLaneAxes},
    K{"repeat", "bool", B, 0, 0, 1, true, "start again when the zone is covered"},
    K{"detect_thresh", "m", R, kReq, 0, 1e4, true,
      "when set, the run maps this feature from its pings as trench_finder would, for comparison"},
    K{"detect_type", "int", C, 2, 0, 0, true, "mapping: what counts as a feature", kDetectTypes},
    K{"dead_band", "m", R, 0.02, 0, 10, true, "mapping: contour dead band"},
    K{"follow_mode", "int", C, 0, 0, 0, true, "mapping: contour or region", kFollowModes},
    K{"cell_size", "m", R, 10, 0.1, 1e4, true, "mapping: map cell size", {}, true},
};
constexpr std::array kBoxArgs = {
    AFM_ZONE(kReq),
    K{"center_north", "m", R, kReq, -kBig, kBig, true, "centre of the boxes (default: the vehicle's position)"},
    K{"center_east", "m", R, kReq, -kBig, kBig, true, "centre of the boxes, east"},
    K{"interval", "m", R, 15.7, 0, 1e4, true, "distance between successive box sides", {}, true},
};
constexpr std::array kWheelArgs = {
    AFM_ZONE(kReq),
    K{"center_north", "m", R, kReq, -kBig, kBig, true, "hub of the wheel (default: the vehicle's position)"},
    K{"center_east", "m", R, kReq, -kBig, kBig, true, "hub of the wheel, east"},
    K{"radius", "m", R, 200, 0, 1e5, true, "length of each spoke", {}, true},
    K{"spokes", "#", I, 8, 2, 360, true, "number of spokes (out and back along each)"},
};
constexpr std::array kReactiveArgs = {
    AFM_ZONE(kReq),
};
constexpr std::array kSearchModes = {
    ChoiceOption{"spiral", 333, "Archimedean spiral about the search centre (the thesis' default, code 333)"},
    ChoiceOption{"lawnmower", 1, "lanes across the largest unmapped region"},
    ChoiceOption{"box", 2, "expanding box"},
    ChoiceOption{"wagon_wheel", 3, "spokes out from the search centre"},
    ChoiceOption{"reactive", 4, "a random heading until a feature or the boundary"},
};
constexpr std::array kWaypointMethods = {
    ChoiceOption{"lookup", 0, "the omnidirectional lookup table (figure A-1)"},
    ChoiceOption{"directional", 1, "a heading-relative table favouring progress along the heading"},
    ChoiceOption{"cost", 2, "the cost W = alpha*d^2 + beta*|dpsi| (eq. 4.1)"},
};
constexpr std::array kTrenchFinderArgs = {
    AFM_ZONE(kReq),
    K{"search_mode", "int", C, 333, 0, 0, true,
      "search pattern when no candidate cell is left (and the first search, with search_sweep 0)", kSearchModes},
    K{"search_center_north", "m", R, kReq, -kBig, kBig, true,
      "where the first search starts (default: the start point of figure 3-21)"},
    K{"search_center_east", "m", R, kReq, -kBig, kBig, true, "where the first search starts, east"},
    K{"search_interval",
      "m",
      R,
      2.5,
      0,
      1e4,
      true,
      "search interval: lawnmower lane spacing; the spiral's lap spacing is 2π times it",
      {},
      true},
    K{"detect_thresh", "m", R, kReq, 0, 1e4, true, "depth of the feature (the contour's depth)"},
    K{"detect_thresh2", "m", R, kReq, 0, 1e4, true, "depth_range: the deeper limit"},
    K{"detect_type", "int", C, 2, 0, 0, true, "what counts as a feature", kDetectTypes},
    K{"dead_band", "m", R, 0.02, 0, 10, true, "contour detection: a depth within this of the threshold counts"},
    K{"slope_thresh", "deg", R, 10, 0, 90, true, "slope detection: along-track slope threshold"},
    K{"cell_size", "m", R, 10, 0.1, 1e4, true, "map cell size", {}, true},
    K{"adjacency_radius", "#", I, 2, 1, 2, true, "candidate cells lie within this many cells of a feature cell"},
    K{"waypoint_method", "int", C, 0, 0, 0, true, "ranking of candidate cells", kWaypointMethods},
    K{"follow_mode", "int", C, 0, 0, 0, true, "contour or region mapping", kFollowModes},
    K{"cost_alpha", "", R, 1, 0, 1e6, true, "cost ranking: weight of the squared distance"},
    K{"cost_beta", "", R, 1, 0, 1e6, true, "cost ranking: weight of the heading change (rad)"},
    K{"survey_interval", "m", R, kReq, 0, 1e5, true, "optional coarse survey first, at this lane spacing"},
    K{"trap_time", "s", R, 60, 0, 1e6, true,
      "a waypoint not approached by 1 m for this long is dropped (trapping, figure 3-16)"},
    K{"delay", "s", R, 0, 0, 1e6, true, "wait this long after launch before starting"},
    K{"track_buffer", "m", R, 1, 0, 100, true,
      "contour tracking: cells within this distance of the chord between two crossings are marked too"},
    K{"track_hysteresis", "m", R, 0.05, 0, 10, true,
      "contour tracking: a crossing counts once the filtered depth is this far past the level on the new side"},
    K{"seek_spacing", "m", R, 50, 0.1, 1e5, true,
      "searches of unmapped regions for new features: the least lane or lap spacing (half the radius searched when "
      "coarser)"},
    K{"seek_radius", "0-1", R, 0.25, 0.01, 1, true,
      "searches of unmapped regions: the share of the region's radius searched before the next region"},
    K{"seek_beside", "bool", B, 1, 0, 1, true,
      "once no unmapped region inside the zone is two seek_spacing in radius, seek first the largest unvisited water "
      "bordered by water on the feature's side of the level, out to the zone's edge; 0: the largest region always"},
    K{"across_pass", "bool", B, 1, 0, 1, true,
      "after a contour line followed out of the zone (and back the other way), one pass straight across the "
      "feature's side from the line's middle to the zone's edge, for the feature's other lines (a channel's far "
      "edge); the line's own crossings start no run on it; 0: none"},
    K{"search_sweep", "bool", B, 1, 0, 1, true,
      "the first search sweeps the whole zone in lanes, coarse to fine, the nearest unvisited lane first, until a "
      "feature is found; 0: the search_mode pattern about the search start"},
    K{"sweep_share", "0-1", R, 0.25, 0.01, 1, true,
      "zone sweep: the share of the mission's path (time x speed) its first, coarsest lanes take"},
    K{"contour_tracking", "bool", B, 1, 0, 1, true,
      "contour modes: follow a found contour by crossing it back and forth; 0 visits candidate cells one by one, as "
      "the thesis does"},
    K{"track_angle", "deg", R, 45, 5, 85, true, "contour tracking: heading off the contour's tangent"},
    K{"track_chord", "m", R, 40, 0, 1e4, true,
      "contour tracking: successive crossings at most this far apart mark the cells between them as feature "
      "cells (0: only the crossings' cells)"},
};
#undef AFM_ZONE

constexpr std::array kBehaviors = {
    BehaviorSpec{"mission_timer", "ends the mission after a set time", kTimerArgs, true},
    BehaviorSpec{"setpoint", "holds a heading, depth and/or speed", kSetpointArgs, true},
    BehaviorSpec{"waypoint", "goes to a list of points in turn", kWaypointArgs, true},
    BehaviorSpec{"boundary", "turns back into the search zone when outside it", kBoundaryArgs, true},
    BehaviorSpec{"spiral", "Archimedean spiral search", kSpiralArgs, true},
    BehaviorSpec{"lawnmower", "lawnmower survey of the zone, lanes along its long axis", kLawnmowerArgs, true},
    BehaviorSpec{"expanding_box", "expanding box search", kBoxArgs, true},
    BehaviorSpec{"wagon_wheel", "wagon wheel search: spokes out and back from a hub", kWheelArgs, true},
    BehaviorSpec{"reactive", "a random heading until the zone boundary, then a new one", kReactiveArgs, true},
    BehaviorSpec{"trench_finder", "the adaptive feature mapper (thesis §3.7-3.8)", kTrenchFinderArgs, true},
};

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string describeDefault(const KeySpec& k) {
  if (k.kind == ValueKind::Choice) {
    for (const auto& c : k.choices) {
      if (c.code == static_cast<int>(k.defaultValue)) return c.name;
    }
  }
  if (std::isnan(k.defaultValue)) return "—";
  return formatDouble(k.defaultValue);
}

std::string describeRange(const KeySpec& k) {
  switch (k.kind) {
    case ValueKind::Bool:
      return "0 or 1";
    case ValueKind::Choice: {
      std::string s;
      for (const auto& c : k.choices)
        s += (s.empty() ? "" : ", ") + std::string(c.name) + " (" + std::to_string(c.code) + ")";
      return s;
    }
    default:
      break;
  }
  if (k.min <= -kBig && k.max >= kBig) return "any";
  return std::string(k.minExclusive ? "(" : "[") + formatDouble(k.min) + ", " + formatDouble(k.max) + "]";
}

void tableOf(std::ostringstream& out, std::span<const KeySpec> keys) {
  out << "| key | unit | default | range | modelled | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : keys) {
    out << "| `" << k.name << "` | " << (k.unit[0] != '\0' ? k.unit : "—") << " | " << describeDefault(k) << " | "
        << describeRange(k) << " | " << (k.modelled ? "yes" : "no") << " | " << k.doc << " |\n";
  }
}

}  // namespace

std::span<const KeySpec> sensorKeys() {
  return kSensorKeys;
}
std::span<const BehaviorSpec> behaviorTypes() {
  return kBehaviors;
}

const KeySpec* findSensorKey(std::string_view name) {
  for (const auto& k : kSensorKeys) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

const BehaviorSpec* findBehavior(std::string_view name) {
  for (const auto& b : kBehaviors) {
    if (name == b.name) return &b;
  }
  return nullptr;
}

const KeySpec* findArg(const BehaviorSpec& behavior, std::string_view name) {
  for (const auto& k : behavior.args) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

std::string closestName(std::string_view name, const std::vector<std::string_view>& candidates) {
  std::string_view best;
  std::size_t bestD = std::numeric_limits<std::size_t>::max();
  for (auto c : candidates) {
    const std::size_t d = editDistance(name, c);
    if (d < bestD) {
      bestD = d;
      best = c;
    }
  }
  // Accept up to a third of the name's length in edits (at least 2): typos, not unrelated words.
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  return bestD <= limit ? std::string(best) : std::string();
}

std::string schemaMarkdown() {
  std::ostringstream out;
  out << "## sensor: keys\n\n";
  tableOf(out, kSensorKeys);
  for (const auto& b : kBehaviors) {
    out << "\n## behavior: " << b.name << "\n\n" << b.doc << (b.supported ? "." : " (not yet supported).") << "\n\n";
    tableOf(out, b.args);
  }
  return out.str();
}

}  // namespace afm::mission
