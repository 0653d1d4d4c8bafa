#include "afm/sim/Simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "afm/behavior/Registry.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Random.hpp"
#include "afm/core/Units.hpp"
#include "afm/sim/Navigator.hpp"

namespace afm::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! The look-ahead of the pattern follower: about a turning diameter, so lane ends are flown smoothly.
double lookaheadFor(const SimConfig& c) {
  return std::max(5.0, 1.0 * c.vehicle.turnRadiusM);
}

std::vector<std::unique_ptr<behavior::Behavior>> makeBehaviors(const mission::Mission& m, const SimConfig& c,
                                                               std::uint64_t seed) {
  double speed = c.startSpeedCmd;
  if (const auto* sp = m.behavior("setpoint"); sp && sp->has("speed") && !std::isnan(sp->number("speed")))
    speed = sp->number("speed");
  return behavior::makeBehaviors(m, {.start = {c.navNorth, c.navEast},
                                     .lookaheadM = lookaheadFor(c),
                                     .turnRadiusM = c.vehicle.turnRadiusM,
                                     .seed = seed,
                                     .missionTimeS = c.durationS,
                                     .cruiseSpeedMps = speed});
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

  // Without a start, the centre of the terrain's vertices (a TinTerrain has some).
  const terrain::TinBounds x = terrain.tin().bounds();
  const double startN = std::isnan(m.sensor("real_x")) ? (x.minNorth + x.maxNorth) / 2 : m.sensor("real_x");
  const double startE = std::isnan(m.sensor("real_y")) ? (x.minEast + x.maxEast) / 2 : m.sensor("real_y");
  terrain::TerrainHint hint;
  const auto bottom = terrain.depthAt(startN, startE, hint);
  const std::string where = m.has("real_x") ? m.where("real_x") : m.source;
  if (!bottom) {
    throw SimulationError(where + ": the start position (north " + formatFixed(startN, 1) + " m, east " +
                          formatFixed(startE, 1) + " m) is off the terrain, whose data span north " +
                          formatFixed(x.minNorth, 0) + " to " + formatFixed(x.maxNorth, 0) + " m and east " +
                          formatFixed(x.minEast, 0) + " to " + formatFixed(x.maxEast, 0) +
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
  c.speedScale = m.sensor("speed_scale_noise");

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
  c.gpsSurfaceEveryS = m.sensor("gps_surface_every");
  return c;
}

namespace {

//! One flight: the world, the vehicle, its navigator and behaviors, stepped at a fixed
//! step. Each record goes to the recorder as it happens; only running totals stay here.
class Flight {
 public:
  Flight(const mission::Mission& m, const terrain::TinTerrain& terrain, std::uint64_t seed, SimConfig config,
         Recorder& rec)
      : c_(std::move(config)),
        terrain_(terrain),
        rec_(rec),
        rCurN_(RandomStream::derive(seed, "current_north")),
        rCurE_(RandomStream::derive(seed, "current_east")),
        rSurge_(RandomStream::derive(seed, "surge")),
        rDepth_(RandomStream::derive(seed, "depth_sensor")),
        rCompass_(RandomStream::derive(seed, "compass")),
        rSpeed_(RandomStream::derive(seed, "speed_log")),
        rSonar_(RandomStream::derive(seed, "altimeter")),
        rLbl_(RandomStream::derive(seed, "lbl")),
        rGps_(RandomStream::derive(seed, "gps")),
        vehicle_(c_.vehicle, c_.start),
        nav_(c_.navNorth, c_.navEast, navigatorParams(c_)),
        arbiter_(makeBehaviors(m, c_, seed), c_.navHeadingRad, c_.startDepthCmd, c_.startSpeedCmd),
        filter_(static_cast<std::size_t>(c_.filterWindow)),
        steps_(static_cast<std::uint64_t>(std::llround(c_.durationS / c_.dtS))),
        pingPeriod_(1.0 / c_.sonarRateHz),
        nextLbl_(c_.lblIntervalS),
        gmA_(std::exp(-c_.dtS / c_.currentNoiseTauS)),
        gmB_(c_.currentNoiseMps * std::sqrt(1 - gmA_ * gmA_)),
        depthCommand_(c_.startDepthCmd),
        headingSteps_(arbiter_.behaviors().size() + 1, 0) {}

  //! Launch: the first event and the launch fix.
  void launch() {
    RunStart start;
    start.config = &c_;
    if (const behavior::MapKeeper* keeper = mapKeeper()) start.maps = &keeper->maps();
    rec_.begin(start);
    rec_.event({0, "sim", "launch",
                "launched at north " + formatFixed(c_.start.north, 2) + " m, east " + formatFixed(c_.start.east, 2) +
                    " m, told north " + formatFixed(c_.navNorth, 2) + " m, east " + formatFixed(c_.navEast, 2) +
                    " m; navigation " + (c_.useLbl ? "LBL" : "dead reckoning")});
    rec_.fix({0, "gps_launch", "ok", c_.navNorth, c_.navEast, c_.start.north, c_.start.east, c_.navNorth, c_.navEast, 0,
              0, c_.gpsNoiseM});
  }

  //! Senses, decides, records and, unless the mission is over, advances the world by one
  //! step. Returns false when the mission is over.
  bool step(StepTimings& tm, Clock& clock) {
    t_ = static_cast<double>(k_) * c_.dtS;
    clock.reset();
    const VehicleState& s = vehicle_.state();
    // The terrain may drift (thesis §5.1.1): query it in its own moving frame.
    const double offN = c_.driftNorthMps * t_, offE = c_.driftEastMps * t_;
    const auto bottomHere = terrain_.depthAt(s.north - offN, s.east - offE, hintTruth_);
    const double depthMeas = measureDepth(s.depth);
    clock.lap(tm.dynamics);

    behavior::Perception p;
    p.timeS = t_;
    p.newPing = false;
    if (t_ + 1e-9 >= nextPing_) {
      nextPing_ += pingPeriod_;
      ping(s, offN, offE, depthMeas);
      p.newPing = true;
    }
    clock.lap(tm.altimeter);
    if (c_.useLbl && t_ + 1e-9 >= nextLbl_) {
      nextLbl_ += c_.lblIntervalS;
      lblFix(s, depthMeas);
    }
    clock.lap(tm.navigation);
    gpsFix(s);
    const double compass = measureCompass(s.headingRad);
    const double speedLog = measureSpeed(vehicle_.surgeMps());
    const double pitch = s.pitchRad;  // read with the compass; `s` moves on with advance()
    p.north = nav_.north();
    p.east = nav_.east();
    p.depthM = depthMeas;
    p.headingRad = compass;
    p.speedMps = speedLog;
    p.altitudeM = lastAltitude_;
    p.rawBottomDepthM = lastRawBottom_;
    if (!filter_.empty()) p.bottomDepthM = filter_.mean();
    events_.clear();
    behavior::Decision d = arbiter_.step(p, events_);
    surfaceForFix(d);
    depthCommand_ = d.depthM;
    for (auto& e : events_) rec_.event({e.timeS, e.behavior, e.kind, e.detail});
    const int headingSlot = d.headingOwner + 1;  // -1, no owner, counts in slot 0
    headingSteps_[static_cast<std::size_t>(headingSlot)]++;
    clock.lap(tm.behaviors);

    record(s, d, compass, speedLog, depthMeas, bottomHere);
    clock.lap(tm.recording);
    if (d.endMission || k_ >= steps_) return false;

    advance(d, bottomHere);
    clock.lap(tm.dynamics);
    // The attitude sensor's pitch (taken as exact: a few tenths of a degree change the
    // horizontal speed by parts in ten thousand) turns the speed along the hull into the
    // speed over the horizontal, as the vehicle itself moves; a dive at 25° would otherwise
    // put the navigated track 10 % of the dive's path ahead (8 m over a 40 m dive).
    nav_.deadReckon(c_.dtS, compass, speedLog, pitch);
    navPathLength_ += std::abs(speedLog) * c_.dtS;  // the path the vehicle believes it flew, without fix jumps
    clock.lap(tm.navigation);
    ++k_;
    return true;
  }

  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] std::uint64_t stepIndex() const { return k_; }

  //! Recovery: the last fix and event, the simulator's metrics and the maps, to the recorder.
  void finish() {
    const VehicleState& s = vehicle_.state();
    const double finalErr = std::hypot(s.north - nav_.north(), s.east - nav_.east());
    // Recovery: the vehicle surfaces and takes a GPS fix, which shows how far off it was.
    const double gpsN = s.north + rGps_.normal(0, c_.gpsNoiseM), gpsE = s.east + rGps_.normal(0, c_.gpsNoiseM);
    rec_.fix({t_, "gps_recovery", "ok", gpsN, gpsE, s.north, s.east, nav_.north(), nav_.east(), 0, 0, c_.gpsNoiseM});
    rec_.event({t_, "sim", "mission_end",
                "mission over after " + formatFixed(t_, 1) + " s; navigation error at recovery " +
                    formatFixed(finalErr, 2) + " m"});
    RunEnd end;
    end.endTimeS = t_;
    end.pathLengthM = pathLength_;
    end.metrics = metrics(finalErr);
    for (const auto& b : arbiter_.behaviors()) {
      if (const behavior::MapKeeper* keeper = b->mapKeeper()) {
        end.maps = &keeper->maps();
        end.hits = &keeper->hits();
        end.mapBehavior = b->name();
        end.detect = keeper->detectParams();
        break;
      }
    }
    rec_.end(end);
  }

  //! The first behavior that keeps maps, if any.
  [[nodiscard]] const behavior::MapKeeper* mapKeeper() const {
    for (const auto& b : arbiter_.behaviors()) {
      if (const behavior::MapKeeper* keeper = b->mapKeeper()) return keeper;
    }
    return nullptr;
  }

 private:
  static NavigatorParams navigatorParams(const SimConfig& c) {
    NavigatorParams np;
    np.useLbl = c.useLbl;
    np.beacons = c.beacons;
    np.lbl = c.lbl;
    np.driftMps = c.navDriftMps;
    np.gateSigma = c.lblGateSigma;
    np.initialSigmaM = c.gpsNoiseM;
    return np;
  }
  double measureCompass(double heading) {
    return wrapTwoPi(heading + c_.compassBiasRad +
                     (c_.compassNoiseRad > 0 ? rCompass_.normal(0, c_.compassNoiseRad) : 0.0));
  }
  double measureSpeed(double surge) {
    return (1.0 + c_.speedScale) * surge + c_.speedBiasMps +
           (c_.speedNoiseMps > 0 ? rSpeed_.normal(0, c_.speedNoiseMps) : 0.0);
  }
  double measureDepth(double depth) { return depth + (c_.depthNoiseM > 0 ? rDepth_.normal(0, c_.depthNoiseM) : 0.0); }

  void ping(const VehicleState& s, double offN, double offE, double depthMeas) {
    const terrain::Ned origin{s.north - offN, s.east - offE, s.depth};
    const Ping ping = simulatePing(terrain_, origin, s.headingRad, s.pitchRad, c_.altimeter, rSonar_, hintPing_);
    ++pingCounts_[static_cast<std::size_t>(ping.status)];
    ++pingTotal_;
    double rebuilt = kNaN;
    if (ping.hasRange()) {
      rebuilt = bottomDepthFromRange(depthMeas, ping.slantRangeM, s.pitchRad);
      filter_.add(rebuilt);
      lastAltitude_ = ping.slantRangeM * std::cos(s.pitchRad);
      lastRawBottom_ = rebuilt;
    } else {
      lastAltitude_.reset();
      lastRawBottom_.reset();
    }
    rec_.ping({t_, s.north, s.east, nav_.north(), nav_.east(), depthMeas, s.pitchRad, ping.status,
               ping.hasRange() ? ping.slantRangeM : kNaN, rebuilt, filter_.empty() ? kNaN : filter_.mean()});
  }

  void lblFix(const VehicleState& s, double depthMeas) {
    std::vector<double> tt;
    tt.reserve(c_.beacons.size());
    for (const auto& b : c_.beacons) {
      tt.push_back(twoWayTravelTime(s.north, s.east, s.depth, b, c_.lbl) + rLbl_.normal(0, c_.lbl.timingNoiseS));
    }
    const double priorN = nav_.north(), priorE = nav_.east();
    const LblFix fix = nav_.lblUpdate(tt, depthMeas);
    if (fix.ok()) {
      ++lblOk_;
      lblResidualSum_ += fix.residualRmsM;
    } else if (fix.status == FixStatus::Gated) {
      ++lblGated_;
    } else {
      ++lblFailed_;
    }
    rec_.fix({t_, "lbl", fixStatusName(fix.status), fix.north, fix.east, s.north, s.east, priorN, priorE,
              fix.residualRmsM, fix.beaconsUsed, c_.lbl.soundSpeedMps * c_.lbl.timingNoiseS / 2});
  }

  //! gps_surface_every: when a periodic fix is due the depth command is the surface, whoever
  //! asked for another depth, until the fix is taken; then the behaviors' depth holds again.
  void surfaceForFix(behavior::Decision& d) {
    if (!(c_.gpsSurfaceEveryS > 0) || t_ + 1e-9 < nextSurface_) return;
    if (!surfacing_) {
      surfacing_ = true;
      rec_.event({t_, "sim", "surfacing", "surfacing for the periodic GPS fix (gps_surface_every)"});
    }
    d.depthM = 0;
  }

  //! At the surface the vehicle hears GPS: a fix replaces the estimate. Only a surfacing the
  //! mission asked for counts: a hull pushed onto a bank is not at the surface.
  void gpsFix(const VehicleState& s) {
    if (depthCommand_ <= c_.gpsSurfaceDepthM && s.depth <= c_.gpsSurfaceDepthM && !vehicle_.grounded() && t_ > 0 &&
        t_ + 1e-9 >= lastGps_ + c_.gpsFixIntervalS) {
      lastGps_ = t_;
      const double gn = s.north + rGps_.normal(0, c_.gpsNoiseM), ge = s.east + rGps_.normal(0, c_.gpsNoiseM);
      rec_.fix({t_, "gps_surface", "ok", gn, ge, s.north, s.east, nav_.north(), nav_.east(), 0, 0, c_.gpsNoiseM});
      nav_.gpsFix(gn, ge, c_.gpsNoiseM);
      ++gpsFixes_;
      if (surfacing_) {
        surfacing_ = false;
        nextSurface_ = t_ + c_.gpsSurfaceEveryS;
        rec_.event({t_, "sim", "diving", "periodic GPS fix taken; diving again"});
      }
    }
  }

  //! Errors and records at this instant.
  void record(const VehicleState& s, const behavior::Decision& d, double compass, double speedLog, double depthMeas,
              std::optional<double> bottomHere) {
    const double err = std::hypot(s.north - nav_.north(), s.east - nav_.east());
    errSum2_ += err * err;
    errMax_ = std::max(errMax_, err);
    ++errCount_;
    if (t_ + 1e-9 < nextTrack_) return;
    nextTrack_ += c_.trackIntervalS;
    const auto& behaviors = arbiter_.behaviors();
    std::string st = d.headingOwner >= 0 ? behaviors[static_cast<std::size_t>(d.headingOwner)]->name() + ":" +
                                               behaviors[static_cast<std::size_t>(d.headingOwner)]->state()
                                         : std::string("none");
    auto it = std::find(states_.begin(), states_.end(), st);
    if (it == states_.end()) it = states_.insert(states_.end(), st);
    const double bd = bottomHere ? *bottomHere : kNaN;
    rec_.track({t_, s.north, s.east, s.depth, s.headingRad, s.pitchRad, s.speedMps, nav_.north(), nav_.east(), compass,
                bottomHere ? bd - s.depth : kNaN, bd, static_cast<std::uint16_t>(it - states_.begin()),
                vehicle_.grounded(), speedLog, depthMeas},
               *it);
  }

  //! The world moves on by one step: currents, the vehicle, groundings.
  void advance(const behavior::Decision& d, std::optional<double> bottomHere) {
    const double dt = c_.dtS;
    if (c_.currentNoiseMps > 0) {
      curN_ = gmA_ * curN_ + gmB_ * rCurN_.normal();
      curE_ = gmA_ * curE_ + gmB_ * rCurE_.normal();
    }
    const double surge = c_.surgeNoise > 0 ? rSurge_.normal(0, c_.surgeNoise) : 0.0;
    const double bottomForHull = bottomHere ? *bottomHere : std::numeric_limits<double>::quiet_NaN();
    const double n0 = vehicle_.state().north, e0 = vehicle_.state().east;
    vehicle_.step(dt, {d.headingRad, d.depthM, d.speedMps}, c_.currentNorthMps + curN_, c_.currentEastMps + curE_,
                  surge, bottomForHull);
    pathLength_ += std::hypot(vehicle_.state().north - n0, vehicle_.state().east - e0);
    if (vehicle_.grounded()) {
      groundedTime_ += dt;
      if (!wasGrounded_) {
        ++groundings_;
        rec_.event({t_ + dt, "sim", "grounding",
                    "the hull touched the bottom at depth " + formatFixed(vehicle_.state().depth, 2) + " m (north " +
                        formatFixed(vehicle_.state().north, 1) + ", east " + formatFixed(vehicle_.state().east, 1) +
                        "); it rests on it and keeps moving"});
      }
    } else if (wasGrounded_) {
      rec_.event({t_ + dt, "sim", "afloat", "the hull left the bottom"});
    }
    wasGrounded_ = vehicle_.grounded();
  }

  [[nodiscard]] nlohmann::json metrics(double finalErr) const {
    const auto& behaviors = arbiter_.behaviors();
    nlohmann::json pings = {{"total", pingTotal_}};
    for (std::size_t i = 0; i < pingCounts_.size(); ++i) pings[toString(static_cast<PingStatus>(i))] = pingCounts_[i];
    nlohmann::json control = nlohmann::json::object();
    const double total = static_cast<double>(std::max<std::uint64_t>(1, k_ + 1));
    control["none"] = roundDecimals(static_cast<double>(headingSteps_[0]) / total, 4);
    for (std::size_t i = 0; i < behaviors.size(); ++i) {
      control[behaviors[i]->name()] = roundDecimals(static_cast<double>(headingSteps_[i + 1]) / total, 4);
    }
    const double t = t_;
    return {
        {"duration_s", roundDecimals(t, 3)},
        {"path_length_m", roundDecimals(pathLength_, 3)},
        {"navigated_path_length_m", roundDecimals(navPathLength_, 3)},
        {"mean_speed_over_ground_mps", roundDecimals(t > 0 ? pathLength_ / t : 0.0, 4)},
        {"navigation_error_m",
         {{"final", roundDecimals(finalErr, 3)},
          {"max", roundDecimals(errMax_, 3)},
          {"rms", roundDecimals(std::sqrt(errSum2_ / static_cast<double>(std::max<std::uint64_t>(1, errCount_))), 3)}}},
        {"pings", pings},
        {"lbl",
         {{"navigation", c_.useLbl ? "lbl" : "dead_reckoning"},
          {"fixes", lblOk_ + lblGated_ + lblFailed_},
          {"accepted", lblOk_},
          {"gated", lblGated_},
          {"failed", lblFailed_},
          {"mean_residual_m", roundDecimals(lblOk_ > 0 ? lblResidualSum_ / static_cast<double>(lblOk_) : 0.0, 3)}}},
        {"gps_surface_fixes", gpsFixes_},
        {"groundings", {{"count", groundings_}, {"time_on_bottom_s", roundDecimals(groundedTime_, 3)}}},
        {"heading_control_share", control},
    };
  }

  // Configuration and the world.
  const SimConfig c_;
  const terrain::TinTerrain& terrain_;
  Recorder& rec_;
  RandomStream rCurN_, rCurE_, rSurge_, rDepth_, rCompass_, rSpeed_, rSonar_, rLbl_, rGps_;
  Vehicle vehicle_;
  Navigator nav_;
  behavior::Arbiter arbiter_;
  std::vector<behavior::Event> events_;
  MovingWindow filter_;
  terrain::TerrainHint hintTruth_, hintPing_;
  // The clock and the schedules.
  const std::uint64_t steps_;
  const double pingPeriod_;
  std::uint64_t k_ = 0;
  double t_ = 0;
  double nextPing_ = 0, nextLbl_, nextTrack_ = 0, lastGps_ = 0;
  double nextSurface_ = c_.gpsSurfaceEveryS;  // the next periodic surfacing (gps_surface_every)
  bool surfacing_ = false;
  const double gmA_, gmB_;
  double curN_ = 0, curE_ = 0;  // current perturbations
  double depthCommand_;
  std::optional<double> lastAltitude_, lastRawBottom_;
  std::vector<std::string> states_;
  // Running totals for the metrics.
  bool wasGrounded_ = false;
  double groundedTime_ = 0;
  int groundings_ = 0;
  double pathLength_ = 0, navPathLength_ = 0;
  double errSum2_ = 0, errMax_ = 0;
  std::uint64_t errCount_ = 0;
  std::array<std::uint64_t, 5> pingCounts_{};
  std::uint64_t pingTotal_ = 0;
  std::uint64_t lblOk_ = 0, lblGated_ = 0, lblFailed_ = 0, gpsFixes_ = 0;
  double lblResidualSum_ = 0;
  std::vector<std::uint64_t> headingSteps_;
};

}  // namespace

SimConfig simulate(const mission::Mission& m, const terrain::TinTerrain& terrain, std::uint64_t seed,
                   Recorder& recorder, const std::function<void(double)>& progress, StepTimings* timings) {
  SimConfig config = configure(m, terrain);
  Flight flight(m, terrain, seed, config, recorder);
  StepTimings local;
  Clock clock(timings != nullptr);
  flight.launch();
  while (flight.step(local, clock)) {
    if (progress && ((flight.stepIndex() - 1) % 4096) == 0) progress(flight.time());
  }
  flight.finish();
  if (timings != nullptr) *timings = local;
  return config;
}

void MemoryRecorder::track(const TrackRow& row, const std::string& state) {
  TrackRow r = row;
  if (r.state >= run_.states.size()) run_.states.resize(r.state + 1u);
  run_.states[r.state] = state;
  run_.track.push_back(r);
}

void MemoryRecorder::end(const RunEnd& end) {
  run_.endTimeS = end.endTimeS;
  run_.pathLengthM = end.pathLengthM;
  run_.metrics = end.metrics;
  if (end.maps != nullptr) run_.maps = *end.maps;
  if (end.hits != nullptr) run_.hits = *end.hits;
  run_.mapBehavior = end.mapBehavior;
  run_.detect = end.detect;
}

RunResult simulate(const mission::Mission& m, const terrain::TinTerrain& terrain, std::uint64_t seed,
                   const std::function<void(double)>& progress, StepTimings* timings) {
  MemoryRecorder rec;
  SimConfig config = simulate(m, terrain, seed, rec, progress, timings);
  RunResult run = std::move(rec.result());
  run.config = std::move(config);
  return run;
}

}  // namespace afm::sim
