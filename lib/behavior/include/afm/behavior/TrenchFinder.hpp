#pragma once
//! trench_finder, the adaptive feature mapper of thesis §3.7–3.8: a feature map and a
//! visitation map over the search zone, candidate cells next to known feature cells,
//! ranked and visited in turn; a coarse-to-fine sweep of the whole zone until a feature
//! is found; after a contour line followed out of the zone, one pass across the feature's
//! side for its other lines; then, whenever no candidate is left, the nearest hole in a
//! contour tracked before, or search patterns at the centre of the largest unmapped
//! region. It asks for heading only (depth and speed are left to other behaviors, as in
//! appendix A). It sees only the navigated position and the filtered bottom depth.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afm/behavior/Behavior.hpp"
#include "afm/behavior/ContourTracker.hpp"
#include "afm/behavior/Patterns.hpp"
#include "afm/core/Random.hpp"
#include "afm/mapping/Candidates.hpp"
#include "afm/mapping/Detector.hpp"
#include "afm/mapping/GridMaps.hpp"
#include "afm/mapping/Ranking.hpp"
#include "afm/mapping/Unmapped.hpp"

namespace afm::behavior {

struct TrenchFinderParams {
  Zone zone;
  double cellM = 10;
  int adjacencyRadius = 2;
  mapping::DetectParams detect;
  mapping::RankMethod ranking = mapping::RankMethod::Lookup;
  double costAlpha = 1, costBeta = 1;
  std::string searchMode = "spiral";      //!< spiral, lawnmower, box, wagon_wheel, reactive
  std::optional<Point2> searchStart;      //!< search_center_north/east; default: figure 3-21
  double searchIntervalM = 2.5;           //!< lane spacing; the spiral's laps are 2π times it
  std::optional<double> surveyIntervalM;  //!< an optional coarse survey first (lawnmower lanes)
  double trapTimeS = 60;                  //!< no progress towards a waypoint for this long drops it
  double delayS = 0;                      //!< wait this long after launch
  double lookaheadM = 8;                  //!< carrot distance of the pattern follower
  //! The vehicle's tightest turn (vehicle_turn_radius): contour tracking scales its overdue
  //! and lost distances with it.
  double turnRadiusM = 8;
  //! Contour modes: follow a found contour by crossing it back and forth (contour
  //! tracking) instead of visiting candidate cells one by one; candidates are still used
  //! to pick the contour up again. False gives the thesis' cell-by-cell follow.
  bool contourTracking = true;
  double trackAngleRad = 0.7853981633974483;  //!< tracking: heading off the contour's tangent (45°)
  //! Tracking: successive crossings at most this far apart (m) mark the cells along the
  //! chord between them as feature cells; 0 marks only the cells of the crossings.
  double maxChordM = 40;
  //! Tracking: cells within this distance of such a chord are marked too (the chord is
  //! uncertain by the navigation error, and the contour bends off it); 0 marks the cells
  //! the chord passes through only.
  double chordBufferM = 1;
  //! Tracking: a crossing counts once the filtered depth is this far past the level on the
  //! new side (the latest crossing of the level is the one taken): the noise of a gentle
  //! slope crosses the level back and forth within metres. 0: every crossing counts.
  double hysteresisM = 0.05;
  //! The searches of unmapped regions for new features: their least lane or lap spacing
  //! (seekSpacing()), and the share of the region's radius they cover before the next
  //! largest region is tried (coarse to fine: a large region is crossed and sampled before
  //! it is combed). With `seekBeside`, once no region inside the zone is two seek spacings
  //! in radius, the largest region beside the feature
  //! (mapping::largestUnmappedRegionBesideFeature) is sought first, when there is one.
  double seekSpacingM = 50;
  double seekRadiusFraction = 0.25;
  bool seekBeside = true;
  //! After a contour line followed out of the zone (and back the other way), one pass
  //! straight across the feature's side from the middle of the line, to the zone's edge: the
  //! feature's other lines (a channel's far edge, a trench's other wall) lie across it. The
  //! line's own crossings, within the lost distance of the run, start no run on the pass.
  bool acrossPass = true;
  //! The zone sweep (coarse to fine), the first search: lanes across the whole zone, the
  //! unvisited part of the lane nearest the vehicle first, until a feature is found. The
  //! first (coarsest) set of lanes is spaced so that it takes `sweepShare` of the
  //! mission's path (mission time × cruise speed); each further set lies halfway between
  //! the lanes flown, until lanes would be closer than two cells. False gives the
  //! search_mode pattern at the search start.
  bool zoneSweep = true;
  double sweepShare = 0.25;
  double missionTimeS = 14400;  //!< the mission's time (mission_timer), for the sweep's spacing
  double cruiseSpeedMps = 1;    //!< the commanded speed (setpoint), for the sweep's spacing
};

//! The lane positions of the zone sweep's set `level` (0 the coarsest), as offsets across
//! the lanes from the zone's west (north-south lanes) or south (east-west lanes) edge:
//! set 0 spaced s0 = across / round(across / spacing0M) from s0/2, set k > 0 the positions
//! s0/2 + m·s0/2^k not in an earlier set and more than a quarter of their spacing from the
//! zone's edges. Empty once the spacing would drop below `minSpacingM`.
std::vector<double> sweepLaneOffsets(double acrossM, double spacing0M, int level, double minSpacingM);

//! The first spacing of the zone sweep: the zone's area over the share of the mission's
//! path (time × speed) its first lanes may take, at most the zone's width across the lanes.
double sweepFirstSpacing(const Zone& zone, double share, double missionTimeS, double speedMps);

//! The lane or lap spacing of a search of an unmapped region out to `radiusM`: the seek
//! spacing, or half that radius when coarser. A large region is sampled in two laps before
//! the next is tried, not combed at the seek spacing (coarse to fine).
double seekSpacing(double seekSpacingM, double radiusM);

//! The side of its level that a mission's feature lies on: deeper than detect_thresh, or
//! shallower with follow_mode region_outside; nullopt for a slope or a depth range, which
//! have no one side.
std::optional<mapping::FeatureSide> featureSide(const mapping::DetectParams& detect);

//! The internal states of figure 3-20.
enum class TfState { Initialize, Delay, Transit, Survey, Search, Follow, Waypoint, Boundary };
const char* toString(TfState s);

//! The start point of figure 3-21 when no search centre is given: equidistant from the
//! zone's two long sides, and that far from its western (east-west zone) or southern
//! (north-south zone) end.
Point2 defaultSearchStart(const Zone& zone);

class TrenchFinder final : public Behavior, public MapKeeper, private ContourMap {
 public:
  TrenchFinder(int priority, TrenchFinderParams params, RandomStream rng);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override { return toString(state_); }
  [[nodiscard]] const mapping::GridMaps& maps() const override { return maps_; }
  [[nodiscard]] const mapping::DetectParams& detectParams() const override { return p_.detect; }
  [[nodiscard]] const MapKeeper* mapKeeper() const override { return this; }
  [[nodiscard]] const TrenchFinderParams& params() const { return p_; }
  //! (time, feature cells mapped so far), one point per new feature cell.
  [[nodiscard]] const std::vector<std::array<double, 2>>& hits() const override { return hits_; }

 private:
  //! What this step's ping found: a new feature cell, a feature sample.
  struct Sensed {
    bool newFeatureCell = false, featureSample = false;
  };
  // One step in each state of figure 3-20.
  Request inDelay(const Perception& p, std::vector<Event>& events);
  Request inTransit(const Perception& p, std::vector<Event>& events, Sensed s);
  Request inSurvey(const Perception& p, std::vector<Event>& events);
  Request inSearch(const Perception& p, std::vector<Event>& events, Sensed s);
  Request inFollow(const Perception& p, std::vector<Event>& events, Sensed s);
  Request inWaypoint(const Perception& p, std::vector<Event>& events, Sensed s);
  Request inBoundary(const Perception& p, std::vector<Event>& events);
  void updateMaps(const Perception& p, bool& newFeatureCell, bool& featureSample);
  //! A feature sample at `depthM` in cell `c`; true when `c` becomes a feature cell by it:
  //! then it is counted in hits() and, unless the contour is being tracked, the cells
  //! around it become candidates. The callers check the cell lies in the zone.
  bool markFeature(mapping::Cell c, double depthM, double t);
  void enter(TfState s, double t, const std::string& why, std::vector<Event>& events);
  void startSearch(Point2 centre, double radiusM, double t, std::vector<Event>& events, const std::string& why);
  void seekNewFeatures(const Perception& p, std::vector<Event>& events);
  //! To the nearest hole in a contour tracked before (ContourTracker::holes()) that is still
  //! open, was not sought yet and lies within `withinM`; false when there is none.
  bool seekHole(const Perception& p, std::vector<Event>& events, double withinM);
  //! To a seek's target `at`, there to search out to `radiusM` (a hole's search) or the
  //! seek_radius share of it (an unmapped region's).
  void transitToSeek(const Perception& p, std::vector<Event>& events, Point2 at, double radiusM, bool hole,
                     const std::string& why);
  //! The zone sweep: to the nearest unvisited part of a lane of the current set (a finer
  //! set when it is flown); false when no lane is left.
  bool resumeSweep(const Perception& p, std::vector<Event>& events, const std::string& why);
  bool nextSweepLevel();
  //! The stretch of the lane not yet visited, from the end nearer (n, e); nullopt when
  //! little of it is left.
  [[nodiscard]] std::optional<std::array<Point2, 2>> unvisitedSpan(std::size_t lane, double n, double e) const;
  bool chooseWaypoint(const Perception& p, std::vector<Event>& events);
  [[nodiscard]] bool tracks() const;
  void startTrack(const Perception& p, std::vector<Event>& events, const std::string& why, bool reversed = false);
  Request trackStep(const Perception& p, std::vector<Event>& events, bool newFeatureCell);
  void joinSoughtHole(double t);
  void endTrack(const Perception& p, std::vector<Event>& events, const std::string& why, bool closed);
  //! The pass across the feature's side from the middle of `line`, a run that left the zone
  //! (TrenchFinderParams::acrossPass); false when it is not flown.
  bool passAcross(const Perception& p, std::vector<Event>& events, const std::vector<Edgel>& line);
  // ContourMap: what the tracker sees of the maps.
  std::optional<mapping::Cell> markContourCell(double n, double e, double t) override;
  [[nodiscard]] bool mappedBefore(double n, double e, double t) const override;
  [[nodiscard]] double startCost(double n, double e) const override;

  TrenchFinderParams p_;
  RandomStream rng_;
  mapping::GridMaps maps_;
  mapping::FeatureDetector detector_;
  mapping::CandidateSet candidates_;
  TfState state_ = TfState::Initialize;
  TfState beforeBoundary_ = TfState::Search;
  std::unique_ptr<PathFollower> pattern_;
  std::unique_ptr<Behavior> reactive_;
  Point2 transitTarget_{};
  double searchRadius_ = 0;
  bool seeking_ = false;          // the coming search is one of an unmapped region
  bool holeSeek_ = false;         // ... of a hole in a tracked contour: out to searchRadius_ itself
  ContourHole passHole_;          // the hole holePass_ crosses
  Path holePass_;                 // the hole's pass, across its chord through its middle (transitTarget_ its start)
  std::vector<char> holeSought_;  // per tracker_.holes(): sought, or found closed or outside the zone
  std::optional<mapping::Cell> target_;
  double bestDistance_ = 0, bestTime_ = 0;
  double followHeading_ = 0;
  int followMisses_ = 0;
  std::uint64_t rankedVersion_ = ~0ULL;
  std::vector<std::array<double, 2>> hits_;
  std::vector<mapping::Cell> searched_;  // centres of finished searches, not searched again
  ContourTracker tracker_;
  // The zone sweep.
  struct Lane {
    Point2 a, b;  // its ends, inside the zone
    int tries = 0;
    bool done = false;
  };
  std::vector<Lane> lanes_;                        // the lanes of the current set
  int sweepLevel_ = -1;                            // the current set, -1 before the first
  bool sweepOver_ = false;                         // every set flown
  double sweepSpacing0_ = 0;                       // the first set's spacing
  std::optional<std::size_t> lane_;                // the lane being flown or transited to
  std::optional<std::array<Point2, 2>> laneSpan_;  // its stretch to fly
  // Near misses: the depth came most of the way to the level along a search or a transit
  // and went back, so a small feature may lie beside the track.
  struct Cue {
    double baseM = 0;              // slow running mean of |depth - level| (m)
    double devM = 0;               // slow running mean of its absolute deviation from baseM (m)
    double base0M = 0, dev0M = 0;  // both when the current stretch began
    double minM = 0;               // the least |depth - level| since the last reset, and where
    Point2 minAt{};
    double sinceMinM = 0;  // track run since that least value
    double lastN = 0, lastE = 0;
    double runM = 0;                             // track run since the stretch began
    double sinceEntryM = 0;                      // track run since the search or transit began
    std::vector<std::array<double, 2>> profile;  // (track run, |depth - level|) since then
    bool have = false;
  } cue_;
  struct Interrupted {  // what the near miss's search interrupted (set while that search runs)
    TfState state = TfState::Search;
    Point2 transitTarget{};
    double searchRadius = 0;
    bool seeking = false, holeSeek = false;
    std::optional<std::size_t> lane;
    std::optional<std::array<Point2, 2>> laneSpan;
    std::unique_ptr<PathFollower> pattern;
  };
  std::optional<Interrupted> interrupted_;
  std::vector<Point2> cuesSearched_;  // where near misses were searched
  // The pass across the feature's side after a line left the zone.
  std::vector<Edgel> leftLine_;       // the crossings of the last run that left the zone
  bool passDue_ = false;              // ... not passed across from yet
  std::vector<Point2> passedFrom_;    // the middles of the lines passed across from
  std::optional<Point2> passTarget_;  // the far end of the pass being flown
  std::vector<Edgel> passLine_;       // the line it started from, whose crossings start no run
  [[nodiscard]] bool onPass() const;  // in transit on the pass
  //! Follows the depth's distance to the level along a search pattern or a transit; at a
  //! near miss (docs/models.md, "Near misses") starts the spiral about it and returns true.
  bool nearMiss(const Perception& p, std::vector<Event>& events);
};

}  // namespace afm::behavior
