#include "afm/sim/Simulation.hpp"

#include "afm/mapping/PingMapper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "afm/analysis/Metrics.hpp"
#include "afm/analysis/TruthCells.hpp"
#include "afm/behavior/Basic.hpp"
#include "afm/behavior/Patterns.hpp"
#include "afm/behavior/TrenchFinder.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Random.hpp"
#include "afm/core/Units.hpp"
#include "afm/sim/Navigator.hpp"

namespace afm::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! The horizontal extent of the terrain's unmasked data.
struct Extent {
  double minN = std::numeric_limits<double>::max(), maxN = -std::numeric_limits<double>::max();
  double minE = std::numeric_limits<double>::max(), maxE = -std::numeric_limits<double>::max();
};

Extent extentOf(const terrain::Tin& tin) {
  Extent x;
  for (const auto& v : tin.vertices) {
    x.minN = std::min(x.minN, v.north);
    x.maxN = std::max(x.maxN, v.north);
    x.minE = std::min(x.minE, v.east);
    x.maxE = std::max(x.maxE, v.east);
  }
  return x;
}

std::optional<double> opt(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

behavior::Zone zoneOf(const mission::Behavior& b) {
  return {b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim")};
}

//! The look-ahead of the pattern follower: about a turning diameter, so lane ends are flown smoothly.
double lookaheadFor(const SimConfig& c) {
  return std::max(5.0, 1.0 * c.vehicle.turnRadiusM);
}

std::vector<std::unique_ptr<behavior::Behavior>> makeBehaviors(const mission::Mission& m, const SimConfig& c,
                                                               std::uint64_t seed) {
  std::vector<std::unique_ptr<behavior::Behavior>> out;
  const behavior::Point2 start{c.navNorth, c.navEast};
  for (const auto& b : m.behaviors) {
    const std::string at = m.source + ":" + std::to_string(b.line) + ": ";
    auto centre = [&](const char* n, const char* e) {
      return behavior::Point2{std::isnan(b.number(n)) ? start.north : b.number(n),
                              std::isnan(b.number(e)) ? start.east : b.number(e)};
    };
    if (b.type == "mission_timer") {
      out.push_back(std::make_unique<behavior::MissionTimer>(b.priority, b.number("time")));
    } else if (b.type == "setpoint") {
      const double h = b.number("heading");
      out.push_back(std::make_unique<behavior::Setpoint>(
          b.priority, std::isnan(h) ? std::nullopt : std::optional<double>(wrapTwoPi(degToRad(h))),
          opt(b.number("depth")), opt(b.number("speed")), opt(b.number("time"))));
    } else if (b.type == "waypoint") {
      std::vector<behavior::Point2> pts;
      for (const auto& p : b.points("point")) pts.push_back({p[0], p[1]});
      out.push_back(std::make_unique<behavior::WaypointBehavior>(b.priority, std::move(pts), b.number("capture_radius"),
                                                                 opt(b.number("speed")), opt(b.number("depth")),
                                                                 b.number("repeat") != 0));
    } else if (b.type == "boundary") {
      out.push_back(std::make_unique<behavior::BoundaryBehavior>(b.priority, zoneOf(b), b.number("margin")));
    } else if (b.type == "spiral") {
      const auto z = zoneOf(b);
      const auto ctr = centre("center_north", "center_east");
      out.push_back(std::make_unique<behavior::PatternBehavior>(
          "spiral", b.priority, behavior::spiralPath(ctr, b.number("interval"), z.farthestCornerFrom(ctr)),
          lookaheadFor(c), false));
    } else if (b.type == "lawnmower") {
      const auto axis = b.choice("lane_axis");
      const int a = axis == "north_south" ? 1 : axis == "east_west" ? 2 : 0;
      out.push_back(std::make_unique<behavior::PatternBehavior>(
          "lawnmower", b.priority, behavior::lawnmowerPath(zoneOf(b), b.number("lane_spacing"), a, start),
          lookaheadFor(c), b.number("repeat") != 0));
    } else if (b.type == "expanding_box") {
      const auto z = zoneOf(b);
      const auto ctr = centre("center_north", "center_east");
      out.push_back(std::make_unique<behavior::PatternBehavior>(
          "expanding_box", b.priority, behavior::expandingBoxPath(ctr, b.number("interval"), z.farthestCornerFrom(ctr)),
          lookaheadFor(c), false));
    } else if (b.type == "wagon_wheel") {
      const auto ctr = centre("center_north", "center_east");
      out.push_back(std::make_unique<behavior::PatternBehavior>(
          "wagon_wheel", b.priority,
          behavior::wagonWheelPath(ctr, b.number("radius"), static_cast<int>(b.number("spokes"))), lookaheadFor(c),
          false));
    } else if (b.type == "reactive") {
      out.push_back(std::make_unique<behavior::ReactiveBehavior>("reactive", b.priority, zoneOf(b),
                                                                 RandomStream::derive(seed, "reactive")));
    } else if (b.type == "trench_finder") {
      behavior::TrenchFinderParams tp;
      tp.zone = zoneOf(b);
      tp.cellM = b.number("cell_size");
      tp.adjacencyRadius = static_cast<int>(b.number("adjacency_radius"));
      tp.detect.type = mapping::parseDetectType(b.choice("detect_type"));
      tp.detect.threshM = b.number("detect_thresh");
      tp.detect.thresh2M = b.number("detect_thresh2");
      tp.detect.deadBandM = b.number("dead_band");
      tp.detect.slopeThreshRad = degToRad(b.number("slope_thresh"));
      tp.detect.follow = mapping::parseFollowMode(b.choice("follow_mode"));
      tp.ranking = mapping::parseRankMethod(b.choice("waypoint_method"));
      tp.costAlpha = b.number("cost_alpha");
      tp.costBeta = b.number("cost_beta");
      tp.searchMode = b.choice("search_mode");
      if (b.has("search_center_north") || b.has("search_center_east"))
        tp.searchStart = centre("search_center_north", "search_center_east");
      tp.searchIntervalM = b.number("search_interval");
      if (b.has("survey_interval")) tp.surveyIntervalM = b.number("survey_interval");
      tp.trapTimeS = b.number("trap_time");
      tp.delayS = b.number("delay");
      tp.lookaheadM = lookaheadFor(c);
      tp.contourTracking = b.number("contour_tracking") != 0;
      tp.trackAngleRad = degToRad(b.number("track_angle"));
      tp.maxChordM = b.number("track_chord");
      tp.chordBufferM = b.number("track_buffer");
      tp.seekSpacingM = b.number("seek_spacing");
      tp.seekRadiusFraction = b.number("seek_radius");
      out.push_back(std::make_unique<behavior::TrenchFinder>(b.priority, std::move(tp),
                                                             RandomStream::derive(seed, "trench_finder")));
    } else {
      throw SimulationError(at + "behavior " + b.type +
                            " is not yet supported by this afm; the other behaviors of the script run without it "
                            "if you remove it");
    }
  }
  return out;
}

const char* fixStatusName(FixStatus s) {
  return toString(s);
}

class Clock {
 public:
  explicit Clock(bool on) : on_(on) {}
  void lap(double& bucket) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    bucket += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  void reset() {
    if (on_) last_ = std::chrono::steady_clock::now();
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

SimConfig configure(const mission::Mission& m, const terrain::TinTerrain& terrain) {
  SimConfig c;
  c.dtS = m.sensor("sim_dt");
  c.durationS = m.behavior("mission_timer")->number("time");
  auto& v = c.vehicle;
  v.minSpeedMps = m.sensor("vehicle_min_speed");
  v.maxSpeedMps = m.sensor("vehicle_max_speed");
  v.turnRadiusM = m.sensor("vehicle_turn_radius");
  v.surgeTauS = m.sensor("vehicle_surge_tau");
  v.yawTauS = m.sensor("vehicle_yaw_tau");
  v.pitchTauS = m.sensor("vehicle_pitch_tau");
  v.maxPitchRad = degToRad(m.sensor("vehicle_max_pitch"));
  v.turnSpeedLoss = m.sensor("vehicle_turn_speed_loss");
  v.sideslipRad = degToRad(m.sensor("vehicle_sideslip"));
  v.kph = m.sensor("uo_control_kph");
  v.kdh = m.sensor("uo_control_kdh");
  v.kih = m.sensor("uo_control_kih");
  v.kpp = m.sensor("uo_control_kpp");
  v.kdp = m.sensor("uo_control_kdp");
  v.kip = m.sensor("uo_control_kip");

  const Extent x = extentOf(terrain.tin());
  const double startN = std::isnan(m.sensor("real_x")) ? (x.minN + x.maxN) / 2 : m.sensor("real_x");
  const double startE = std::isnan(m.sensor("real_y")) ? (x.minE + x.maxE) / 2 : m.sensor("real_y");
  terrain::TerrainHint hint;
  const auto bottom = terrain.depthAt(startN, startE, hint);
  const std::string where = m.has("real_x") ? m.where("real_x") : m.source;
  if (!bottom) {
    throw SimulationError(where + ": the start position (north " + formatFixed(startN, 1) + " m, east " +
                          formatFixed(startE, 1) + " m) is off the terrain, whose data span north " +
                          formatFixed(x.minN, 0) + " to " + formatFixed(x.maxN, 0) + " m and east " +
                          formatFixed(x.minE, 0) + " to " + formatFixed(x.maxE, 0) +
                          " m; move real_x and real_y onto it");
  }
  c.start.north = startN;
  c.start.east = startE;
  c.start.depth = m.sensor("real_z");
  if (c.start.depth >= *bottom) {
    throw SimulationError(m.where("real_z") + ": the launch depth real_z " + formatDouble(c.start.depth) +
                          " m is at or below the bottom there (" + formatFixed(*bottom, 2) + " m)");
  }
  c.start.headingRad = wrapTwoPi(m.sensor("real_psi"));
  c.start.speedMps = m.sensor("real_u");
  c.navNorth = std::isnan(m.sensor("u_veh_init_north")) ? startN : m.sensor("u_veh_init_north");
  c.navEast = std::isnan(m.sensor("u_veh_init_east")) ? startE : m.sensor("u_veh_init_east");
  c.navHeadingRad =
      std::isnan(m.sensor("u_veh_init_heading")) ? c.start.headingRad : wrapTwoPi(m.sensor("u_veh_init_heading"));
  c.startDepthCmd = c.start.depth;
  c.startSpeedCmd = std::max(c.start.speedMps, v.minSpeedMps);

  c.currentNorthMps = m.sensor("real_current_north");
  c.currentEastMps = m.sensor("real_current_east");
  c.currentNoiseMps = m.sensor("current_noise");
  c.surgeNoise = m.sensor("real_acc_noise");
  c.driftNorthMps = m.sensor("feature_drift_north");
  c.driftEastMps = m.sensor("feature_drift_east");
  c.depthNoiseM = m.sensor("real_depth_noise");
  c.compassBiasRad = degToRad(m.sensor("compass_bias_noise"));
  c.compassNoiseRad = degToRad(m.sensor("compass_noise"));
  c.speedBiasMps = m.sensor("speed_bias_noise");
  c.speedNoiseMps = m.sensor("speed_noise");

  auto& a = c.altimeter;
  a.coneFullAngleRad = degToRad(m.sensor("sonar_cone"));
  a.maxRangeM = m.sensor("sonar_max_range");
  a.rangeNoiseM = m.sensor("u_bottom_noise");
  a.dropoutFraction = m.sensor("real_sonar_frac_dropout");
  a.falseReturnFraction = m.sensor("sonar_false_return");
  a.specular = m.sensor("sonar_specular") != 0;
  c.sonarRateHz = m.sensor("sonar_rate");
  c.filterWindow = static_cast<int>(m.sensor("sonar_filter_window"));

  const int n = static_cast<int>(m.sensor("u_lbl_beacon_number"));
  for (int i = 1; i <= n; ++i) {
    const std::string k = "u_lbl_" + std::to_string(i);
    c.beacons.push_back({m.sensor(k + "north"), m.sensor(k + "east"), m.sensor(k + "depth")});
  }
  const std::string mode = m.sensorChoice("nav_mode");
  c.useLbl = mode == "lbl" || (mode == "auto" && n >= 3);
  c.lbl.soundSpeedMps = m.sensor("lbl_sound_speed");
  c.lbl.turnaroundS = m.sensor("lbl_turnaround") / 1000.0;
  c.lbl.timingNoiseS = m.sensor("real_lbl_timing_noise") / 1000.0;
  c.lblGateSigma = m.sensor("lbl_gate");
  c.navDriftMps = m.sensor("nav_drift");
  c.lblIntervalS = m.sensor("lbl_ping_interval");
  c.gpsNoiseM = m.sensor("gps_noise");
  c.gpsSurfaceDepthM = m.sensor("gps_surface_depth");
  c.gpsFixIntervalS = m.sensor("gps_fix_interval");
  return c;
}

RunResult simulate(const mission::Mission& m, const terrain::TinTerrain& terrain, std::uint64_t seed,
                   const std::function<void(double)>& progress, StepTimings* timings) {
  RunResult run;
  run.config = configure(m, terrain);
  const SimConfig& c = run.config;

  auto rCurN = RandomStream::derive(seed, "current_north");
  auto rCurE = RandomStream::derive(seed, "current_east");
  auto rSurge = RandomStream::derive(seed, "surge");
  auto rDepth = RandomStream::derive(seed, "depth_sensor");
  auto rCompass = RandomStream::derive(seed, "compass");
  auto rSpeed = RandomStream::derive(seed, "speed_log");
  auto rSonar = RandomStream::derive(seed, "altimeter");
  auto rLbl = RandomStream::derive(seed, "lbl");
  auto rGps = RandomStream::derive(seed, "gps");

  Vehicle vehicle(c.vehicle, c.start);
  NavigatorParams np;
  np.useLbl = c.useLbl;
  np.beacons = c.beacons;
  np.lbl = c.lbl;
  np.driftMps = c.navDriftMps;
  np.gateSigma = c.lblGateSigma;
  np.initialSigmaM = c.gpsNoiseM;
  Navigator nav(c.navNorth, c.navEast, np);
  behavior::Arbiter arbiter(makeBehaviors(m, c, seed), c.navHeadingRad, c.startDepthCmd, c.startSpeedCmd);
  const auto& behaviors = arbiter.behaviors();
  std::vector<behavior::Event> events;
  MovingWindow filter(static_cast<std::size_t>(c.filterWindow));

  run.events.push_back({0, "sim", "launch",
                        "launched at north " + formatFixed(c.start.north, 2) + " m, east " +
                            formatFixed(c.start.east, 2) + " m, told north " + formatFixed(c.navNorth, 2) +
                            " m, east " + formatFixed(c.navEast, 2) + " m; navigation " +
                            (c.useLbl ? "LBL" : "dead reckoning")});
  run.fixes.push_back(
      {0, "gps_launch", "ok", c.navNorth, c.navEast, c.start.north, c.start.east, c.navNorth, c.navEast, 0, 0});

  terrain::TerrainHint hintTruth, hintPing;
  const double dt = c.dtS;
  const auto steps = static_cast<std::uint64_t>(std::llround(c.durationS / dt));
  const double pingPeriod = 1.0 / c.sonarRateHz;
  double nextPing = 0, nextLbl = c.lblIntervalS, nextTrack = 0;
  const double gmA = std::exp(-dt / c.currentNoiseTauS);
  const double gmB = c.currentNoiseMps * std::sqrt(1 - gmA * gmA);
  double curN = 0, curE = 0;  // current perturbations
  bool wasGrounded = false;
  double groundedTime = 0;
  int groundings = 0;
  double pathLength = 0, navPathLength = 0;
  double errSum2 = 0, errMax = 0;
  std::uint64_t errCount = 0;
  std::array<std::uint64_t, 5> pingCounts{};
  std::uint64_t lblOk = 0, lblGated = 0, lblFailed = 0, gpsFixes = 0;
  double lastGps = 0;
  double depthCommand = c.startDepthCmd;
  double lblResidualSum = 0;
  std::vector<std::uint64_t> headingSteps(behaviors.size() + 1, 0);
  std::optional<double> lastAltitude, lastRawBottom;

  // Measurements of the current step (the navigator integrates them over the step).
  auto measureCompass = [&](double heading) {
    return wrapTwoPi(heading + c.compassBiasRad +
                     (c.compassNoiseRad > 0 ? rCompass.normal(0, c.compassNoiseRad) : 0.0));
  };
  auto measureSpeed = [&](double surge) {
    return surge + c.speedBiasMps + (c.speedNoiseMps > 0 ? rSpeed.normal(0, c.speedNoiseMps) : 0.0);
  };
  auto measureDepth = [&](double depth) { return depth + (c.depthNoiseM > 0 ? rDepth.normal(0, c.depthNoiseM) : 0.0); };
  StepTimings local;
  Clock clock(timings != nullptr);

  std::uint64_t k = 0;
  double t = 0;
  for (;; ++k) {
    t = static_cast<double>(k) * dt;
    clock.reset();
    const VehicleState& s = vehicle.state();
    // The terrain may drift (thesis §5.1.1): query it in its own moving frame.
    const double offN = c.driftNorthMps * t, offE = c.driftEastMps * t;
    const auto bottomHere = terrain.depthAt(s.north - offN, s.east - offE, hintTruth);
    const double depthMeas = measureDepth(s.depth);
    clock.lap(local.dynamics);

    behavior::Perception p;
    p.timeS = t;
    p.newPing = false;
    if (t + 1e-9 >= nextPing) {
      nextPing += pingPeriod;
      const terrain::Ned origin{s.north - offN, s.east - offE, s.depth};
      const Ping ping = simulatePing(terrain, origin, s.headingRad, s.pitchRad, c.altimeter, rSonar, hintPing);
      ++pingCounts[static_cast<std::size_t>(ping.status)];
      double rebuilt = kNaN;
      if (ping.hasRange()) {
        rebuilt = bottomDepthFromRange(depthMeas, ping.slantRangeM, s.pitchRad);
        filter.add(rebuilt);
        lastAltitude = ping.slantRangeM * std::cos(s.pitchRad);
        lastRawBottom = rebuilt;
      } else {
        lastAltitude.reset();
        lastRawBottom.reset();
      }
      run.pings.push_back({t, s.north, s.east, nav.north(), nav.east(), depthMeas, s.pitchRad, ping.status,
                           ping.hasRange() ? ping.slantRangeM : kNaN, rebuilt, filter.empty() ? kNaN : filter.mean()});
      p.newPing = true;
    }
    clock.lap(local.altimeter);

    if (c.useLbl && t + 1e-9 >= nextLbl) {
      nextLbl += c.lblIntervalS;
      std::vector<double> tt;
      tt.reserve(c.beacons.size());
      for (const auto& b : c.beacons) {
        tt.push_back(twoWayTravelTime(s.north, s.east, s.depth, b, c.lbl) + rLbl.normal(0, c.lbl.timingNoiseS));
      }
      const double priorN = nav.north(), priorE = nav.east();
      const LblFix fix = nav.lblUpdate(tt, depthMeas);
      if (fix.ok()) {
        ++lblOk;
        lblResidualSum += fix.residualRmsM;
      } else if (fix.status == FixStatus::Gated) {
        ++lblGated;
      } else {
        ++lblFailed;
      }
      run.fixes.push_back({t, "lbl", fixStatusName(fix.status), fix.north, fix.east, s.north, s.east, priorN, priorE,
                           fix.residualRmsM, fix.beaconsUsed});
    }
    clock.lap(local.navigation);

    // At the surface the vehicle hears GPS: a fix replaces the estimate.
    // Only a surfacing the mission asked for counts: a hull pushed onto a bank is not at the surface.
    if (depthCommand <= c.gpsSurfaceDepthM && s.depth <= c.gpsSurfaceDepthM && !vehicle.grounded() && t > 0 &&
        t + 1e-9 >= lastGps + c.gpsFixIntervalS) {
      lastGps = t;
      const double gn = s.north + rGps.normal(0, c.gpsNoiseM), ge = s.east + rGps.normal(0, c.gpsNoiseM);
      run.fixes.push_back({t, "gps_surface", "ok", gn, ge, s.north, s.east, nav.north(), nav.east(), 0, 0});
      nav.gpsFix(gn, ge, c.gpsNoiseM);
      ++gpsFixes;
    }
    const double compass = measureCompass(s.headingRad);
    const double speedLog = measureSpeed(vehicle.surgeMps());
    p.north = nav.north();
    p.east = nav.east();
    p.depthM = depthMeas;
    p.headingRad = compass;
    p.speedMps = speedLog;
    p.altitudeM = lastAltitude;
    p.rawBottomDepthM = lastRawBottom;
    if (!filter.empty()) p.bottomDepthM = filter.mean();
    events.clear();
    const behavior::Decision d = arbiter.step(p, events);
    depthCommand = d.depthM;
    for (auto& e : events) run.events.push_back({e.timeS, e.behavior, e.kind, e.detail});
    headingSteps[static_cast<std::size_t>(d.headingOwner + 1)]++;
    clock.lap(local.behaviors);

    // Errors and records at this instant.
    const double err = std::hypot(s.north - nav.north(), s.east - nav.east());
    errSum2 += err * err;
    errMax = std::max(errMax, err);
    ++errCount;
    if (t + 1e-9 >= nextTrack) {
      nextTrack += c.trackIntervalS;
      std::string st = d.headingOwner >= 0 ? behaviors[static_cast<std::size_t>(d.headingOwner)]->name() + ":" +
                                                 behaviors[static_cast<std::size_t>(d.headingOwner)]->state()
                                           : std::string("none");
      auto it = std::find(run.states.begin(), run.states.end(), st);
      if (it == run.states.end()) it = run.states.insert(run.states.end(), st);
      const double bd = bottomHere ? *bottomHere : kNaN;
      run.track.push_back({t, s.north, s.east, s.depth, s.headingRad, s.pitchRad, s.speedMps, nav.north(), nav.east(),
                           compass, bottomHere ? bd - s.depth : kNaN, bd,
                           static_cast<std::uint16_t>(it - run.states.begin()), vehicle.grounded()});
    }
    clock.lap(local.recording);
    if (d.endMission || k >= steps) break;

    // Advance the world by one step.
    if (c.currentNoiseMps > 0) {
      curN = gmA * curN + gmB * rCurN.normal();
      curE = gmA * curE + gmB * rCurE.normal();
    }
    const double surge = c.surgeNoise > 0 ? rSurge.normal(0, c.surgeNoise) : 0.0;
    const double bottomForHull = bottomHere ? *bottomHere : std::numeric_limits<double>::quiet_NaN();
    const double n0 = s.north, e0 = s.east;
    vehicle.step(dt, {d.headingRad, d.depthM, d.speedMps}, c.currentNorthMps + curN, c.currentEastMps + curE, surge,
                 bottomForHull);
    pathLength += std::hypot(vehicle.state().north - n0, vehicle.state().east - e0);
    if (vehicle.grounded()) {
      groundedTime += dt;
      if (!wasGrounded) {
        ++groundings;
        run.events.push_back({t + dt, "sim", "grounding",
                              "the hull touched the bottom at depth " + formatFixed(vehicle.state().depth, 2) +
                                  " m (north " + formatFixed(vehicle.state().north, 1) + ", east " +
                                  formatFixed(vehicle.state().east, 1) + "); it rests on it and keeps moving"});
      }
    } else if (wasGrounded) {
      run.events.push_back({t + dt, "sim", "afloat", "the hull left the bottom"});
    }
    wasGrounded = vehicle.grounded();
    clock.lap(local.dynamics);
    nav.deadReckon(dt, compass, speedLog);
    navPathLength += std::abs(speedLog) * dt;  // the path the vehicle believes it flew, without fix jumps
    clock.lap(local.navigation);
    if (progress && (k % 4096) == 0) progress(t);
  }
  run.endTimeS = t;
  const behavior::TrenchFinder* mapper = nullptr;
  for (const auto& b : behaviors) {
    if (const auto* tf = dynamic_cast<const behavior::TrenchFinder*>(b.get())) {
      mapper = tf;
      run.maps = tf->maps();
      run.hits = tf->hits();
      run.mapBehavior = tf->name();
      break;
    }
  }
  // A lawnmower with a detect_thresh maps the same feature from its pings, passively, so
  // that the baseline is judged as trench_finder is.
  std::optional<mapping::DetectParams> passiveDetect;
  if (mapper == nullptr) {
    for (const auto& b : m.behaviors) {
      if (b.type != "lawnmower" || !b.has("detect_thresh")) continue;
      mapping::DetectParams dp;
      dp.type = mapping::parseDetectType(b.choice("detect_type"));
      dp.threshM = b.number("detect_thresh");
      dp.deadBandM = b.number("dead_band");
      dp.follow = mapping::parseFollowMode(b.choice("follow_mode"));
      const mapping::MapZone zone{b.number("south_lim"), b.number("north_lim"), b.number("west_lim"),
                                  b.number("east_lim")};
      std::vector<mapping::PingSample> samples;
      samples.reserve(run.pings.size());
      for (const auto& pr : run.pings) {
        samples.push_back({pr.t, pr.navNorth, pr.navEast, pr.bottomDepthM, pr.filteredDepthM});
      }
      auto pm = mapping::mapPings(samples, zone, b.number("cell_size"), dp);
      run.maps = std::move(pm.maps);
      run.hits = std::move(pm.hits);
      run.mapBehavior = b.type;
      passiveDetect = dp;
      break;
    }
  }
  const VehicleState& s = vehicle.state();
  const double finalErr = std::hypot(s.north - nav.north(), s.east - nav.east());
  // Recovery: the vehicle surfaces and takes a GPS fix, which shows how far off it was.
  const double gpsN = s.north + rGps.normal(0, c.gpsNoiseM), gpsE = s.east + rGps.normal(0, c.gpsNoiseM);
  run.fixes.push_back({t, "gps_recovery", "ok", gpsN, gpsE, s.north, s.east, nav.north(), nav.east(), 0, 0});
  run.events.push_back({t, "sim", "mission_end",
                        "mission over after " + formatFixed(t, 1) + " s; navigation error at recovery " +
                            formatFixed(finalErr, 2) + " m"});

  nlohmann::json pings = {{"total", run.pings.size()}};
  for (std::size_t i = 0; i < pingCounts.size(); ++i) pings[toString(static_cast<PingStatus>(i))] = pingCounts[i];
  nlohmann::json control = nlohmann::json::object();
  const double total = static_cast<double>(std::max<std::uint64_t>(1, k + 1));
  control["none"] = roundDecimals(static_cast<double>(headingSteps[0]) / total, 4);
  for (std::size_t i = 0; i < behaviors.size(); ++i) {
    control[behaviors[i]->name()] = roundDecimals(static_cast<double>(headingSteps[i + 1]) / total, 4);
  }
  run.metrics = {
      {"duration_s", roundDecimals(t, 3)},
      {"path_length_m", roundDecimals(pathLength, 3)},
      {"navigated_path_length_m", roundDecimals(navPathLength, 3)},
      {"mean_speed_over_ground_mps", roundDecimals(t > 0 ? pathLength / t : 0.0, 4)},
      {"navigation_error_m",
       {{"final", roundDecimals(finalErr, 3)},
        {"max", roundDecimals(errMax, 3)},
        {"rms", roundDecimals(std::sqrt(errSum2 / static_cast<double>(std::max<std::uint64_t>(1, errCount))), 3)}}},
      {"pings", pings},
      {"lbl",
       {{"navigation", c.useLbl ? "lbl" : "dead_reckoning"},
        {"fixes", lblOk + lblGated + lblFailed},
        {"accepted", lblOk},
        {"gated", lblGated},
        {"failed", lblFailed},
        {"mean_residual_m", roundDecimals(lblOk > 0 ? lblResidualSum / static_cast<double>(lblOk) : 0.0, 3)}}},
      {"gps_surface_fixes", gpsFixes},
      {"groundings", {{"count", groundings}, {"time_on_bottom_s", roundDecimals(groundedTime, 3)}}},
      {"heading_control_share", control},
  };
  if (mapper != nullptr || passiveDetect) {
    // Judge the map against the truth, which only the simulator knows: the cells the true
    // isobath crosses (contour mode) or the region on its side (region modes).
    const auto& dp = mapper != nullptr ? mapper->params().detect : *passiveDetect;
    const auto mode = dp.follow == mapping::FollowMode::Region          ? analysis::TruthMode::Region
                      : dp.follow == mapping::FollowMode::RegionOutside ? analysis::TruthMode::RegionOutside
                                                                        : analysis::TruthMode::Contour;
    analysis::MetricsInput in;
    in.maps = &*run.maps;
    in.truth = analysis::trueFeatureCells(terrain, run.maps->spec(), dp.threshM, mode);
    for (const auto& row : run.track) in.truePath.push_back({row.t, row.north, row.east});
    in.durationS = t;
    in.pathLengthM = pathLength;
    const auto rm = analysis::computeMetrics(in);
    run.truthHits = rm.hits;
    auto j = analysis::toJson(rm);
    j.erase("hits");
    j["level_m"] = dp.threshM;
    j["mode"] = mapping::followModeName(dp.follow);
    run.metrics["feature"] = j;
  }
  if (timings != nullptr) *timings = local;
  return run;
}

}  // namespace afm::sim
