#include "afm/behavior/Registry.hpp"

#include <cmath>

#include "afm/behavior/Basic.hpp"
#include "afm/behavior/Patterns.hpp"
#include "afm/behavior/TrenchFinder.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Random.hpp"
#include "afm/core/Units.hpp"

namespace afm::behavior {
namespace {

std::optional<double> opt(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

Zone zoneOf(const mission::Behavior& b) {
  return {b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim")};
}

//! The point the arguments `n`, `e` name, or the launch point where they are not given.
Point2 centre(const mission::Behavior& b, const BuildContext& ctx, const char* n, const char* e) {
  return Point2{std::isnan(b.number(n)) ? ctx.start.north : b.number(n),
                std::isnan(b.number(e)) ? ctx.start.east : b.number(e)};
}

}  // namespace

const std::map<std::string, BehaviorFactory, std::less<>>& behaviorRegistry() {
  static const std::map<std::string, BehaviorFactory, std::less<>> kRegistry = {
      {"mission_timer",
       [](const mission::Behavior& b, const BuildContext& /*ctx*/) -> std::unique_ptr<Behavior> {
         return std::make_unique<behavior::MissionTimer>(b.priority, b.number("time"));
       }},
      {"setpoint",
       [](const mission::Behavior& b, const BuildContext& /*ctx*/) -> std::unique_ptr<Behavior> {
         const double h = b.number("heading");
         return std::make_unique<behavior::Setpoint>(
             b.priority, std::isnan(h) ? std::nullopt : std::optional<double>(wrapTwoPi(degToRad(h))),
             opt(b.number("depth")), opt(b.number("speed")), opt(b.number("time")));
       }},
      {"waypoint",
       [](const mission::Behavior& b, const BuildContext& /*ctx*/) -> std::unique_ptr<Behavior> {
         std::vector<Point2> pts;
         for (const auto& p : b.points("point")) pts.push_back({p[0], p[1]});
         return std::make_unique<behavior::WaypointBehavior>(b.priority, std::move(pts), b.number("capture_radius"),
                                                             opt(b.number("speed")), opt(b.number("depth")),
                                                             b.number("repeat") != 0);
       }},
      {"boundary",
       [](const mission::Behavior& b, const BuildContext& /*ctx*/) -> std::unique_ptr<Behavior> {
         return std::make_unique<behavior::BoundaryBehavior>(b.priority, zoneOf(b), b.number("margin"));
       }},
      {"spiral",
       [](const mission::Behavior& b, const BuildContext& ctx) -> std::unique_ptr<Behavior> {
         const auto z = zoneOf(b);
         const auto ctr = centre(b, ctx, "center_north", "center_east");
         return std::make_unique<behavior::PatternBehavior>(
             "spiral", b.priority, behavior::spiralPath(ctr, b.number("interval"), z.farthestCornerFrom(ctr)),
             ctx.lookaheadM, false);
       }},
      {"lawnmower",
       [](const mission::Behavior& b, const BuildContext& ctx) -> std::unique_ptr<Behavior> {
         const auto axis = b.choice("lane_axis");
         const int a = axis == "north_south" ? 1 : axis == "east_west" ? 2 : 0;
         return std::make_unique<behavior::PatternBehavior>(
             "lawnmower", b.priority, behavior::lawnmowerPath(zoneOf(b), b.number("lane_spacing"), a, ctx.start),
             ctx.lookaheadM, b.number("repeat") != 0);
       }},
      {"expanding_box",
       [](const mission::Behavior& b, const BuildContext& ctx) -> std::unique_ptr<Behavior> {
         const auto z = zoneOf(b);
         const auto ctr = centre(b, ctx, "center_north", "center_east");
         return std::make_unique<behavior::PatternBehavior>(
             "expanding_box", b.priority,
             behavior::expandingBoxPath(ctr, b.number("interval"), z.farthestCornerFrom(ctr)), ctx.lookaheadM, false);
       }},
      {"wagon_wheel",
       [](const mission::Behavior& b, const BuildContext& ctx) -> std::unique_ptr<Behavior> {
         const auto ctr = centre(b, ctx, "center_north", "center_east");
         return std::make_unique<behavior::PatternBehavior>(
             "wagon_wheel", b.priority,
             behavior::wagonWheelPath(ctr, b.number("radius"), static_cast<int>(b.number("spokes"))), ctx.lookaheadM,
             false);
       }},
      {"reactive",
       [](const mission::Behavior& b, const BuildContext& ctx) -> std::unique_ptr<Behavior> {
         return std::make_unique<behavior::ReactiveBehavior>("reactive", b.priority, zoneOf(b),
                                                             RandomStream::derive(ctx.seed, "reactive"));
       }},
      {"trench_finder",
       [](const mission::Behavior& b, const BuildContext& ctx) -> std::unique_ptr<Behavior> {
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
           tp.searchStart = centre(b, ctx, "search_center_north", "search_center_east");
         tp.searchIntervalM = b.number("search_interval");
         if (b.has("survey_interval")) tp.surveyIntervalM = b.number("survey_interval");
         tp.trapTimeS = b.number("trap_time");
         tp.delayS = b.number("delay");
         tp.lookaheadM = ctx.lookaheadM;
         tp.turnRadiusM = ctx.turnRadiusM;
         tp.contourTracking = b.number("contour_tracking") != 0;
         tp.trackAngleRad = degToRad(b.number("track_angle"));
         tp.maxChordM = b.number("track_chord");
         tp.chordBufferM = b.number("track_buffer");
         tp.hysteresisM = b.number("track_hysteresis");
         tp.seekSpacingM = b.number("seek_spacing");
         tp.seekRadiusFraction = b.number("seek_radius");
         tp.seekBeside = b.number("seek_beside") != 0;
         tp.acrossPass = b.number("across_pass") != 0;
         tp.zoneSweep = b.number("search_sweep") != 0;
         tp.sweepShare = b.number("sweep_share");
         tp.missionTimeS = ctx.missionTimeS;
         tp.cruiseSpeedMps = ctx.cruiseSpeedMps;
         return std::make_unique<behavior::TrenchFinder>(b.priority, std::move(tp),
                                                         RandomStream::derive(ctx.seed, "trench_finder"));
       }},
  };
  return kRegistry;
}

std::vector<std::unique_ptr<Behavior>> makeBehaviors(const mission::Mission& m, const BuildContext& ctx) {
  const auto& registry = behaviorRegistry();
  std::vector<std::unique_ptr<Behavior>> out;
  for (const auto& b : m.behaviors) {
    const auto it = registry.find(b.type);
    if (it == registry.end()) {
      throw SimulationError(m.source + ":" + std::to_string(b.line) + ": behavior " + b.type +
                            " is not yet supported by this afm; the other behaviors of the script run without it "
                            "if you remove it");
    }
    // The schema has checked each argument; a combination the mapper or a pattern still
    // refuses (a UsageError of its parameters) is this mission's, named by its line.
    try {
      out.push_back(it->second(b, ctx));
    } catch (const UsageError& e) {
      throw SimulationError(m.source + ":" + std::to_string(b.line) + ": behavior " + b.type + ": " + e.what());
    }
  }
  return out;
}

}  // namespace afm::behavior
