#pragma once
//! trench_finder's contour tracking (docs/models.md, "Follow by contour tracking"): the
//! crossings of the contour found in each ping's filtered depth (with hysteresis, and
//! bridged across a gap of no returns), and the run that follows the contour by crossing it
//! back and forth at the tracking angle off its tangent. The crossings are
//! mapping::LevelCrossings', the judge's own. It sees the maps only through ContourMap.

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "afm/behavior/Patterns.hpp"
#include "afm/mapping/GridMaps.hpp"
#include "afm/mapping/LevelCrossings.hpp"

namespace afm::behavior {

//! What the tracker needs of the maps.
class ContourMap {
 public:
  virtual ~ContourMap() = default;
  //! Marks the cell at (n, e) as a feature cell at the contour's depth at time t, when it
  //! lies in the zone and is no feature cell yet; returns the cell then.
  virtual std::optional<mapping::Cell> markContourCell(double n, double e, double t) = 0;
  //! Whether the cell at (n, e) became a feature cell before time t.
  [[nodiscard]] virtual bool mappedBefore(double n, double e, double t) const = 0;
  //! The cost of a run's first cells at (n, e): 3 outside the grid or the zone, 2 a feature
  //! cell, 1 a visited cell, 0 otherwise.
  [[nodiscard]] virtual double startCost(double n, double e) const = 0;
};

struct ContourTrackerParams {
  double threshM = 7;                         //!< the contour's depth
  double hysteresisM = 0.05;                  //!< TrenchFinderParams::hysteresisM
  double cellM = 10;                          //!< the grid's cell size
  double trackAngleRad = 0.7853981633974483;  //!< TrenchFinderParams::trackAngleRad
  double maxChordM = 40;                      //!< TrenchFinderParams::maxChordM
  double chordBufferM = 1;                    //!< TrenchFinderParams::chordBufferM
  double turnRadiusM = 8;                     //!< the vehicle's tightest turn (vehicle_turn_radius)
};

//! A crossing of the contour, at the navigated position interpolated between pings.
struct Edgel {
  double north = 0, east = 0, t = 0;
  bool toDeep = false;    //!< the crossing went from the shoal to the deep side
  double headingRad = 0;  //!< the compass heading at the crossing
};

//! Two successive crossings of a run farther apart than the chord (and at most
//! ContourTracker::kHoleMaxM): the cells between them are not marked, and the isobath drawn
//! from the crossings has a hole there.
struct ContourHole {
  Point2 a, b;
  double t = 0;  //!< when the later crossing was made
};

class ContourTracker {
 public:
  // The tangent is taken over crossings at least kTangentBaseM apart (metres of contour,
  // above the crossings' scatter of about a metre). The track's distances: a crossing is
  // overdue (the vehicle then steers by turning instead) after kOverduePerTurnRadius turning
  // radii of track, and the contour lost after kLostPerTurnRadius, since each crossing at
  // the tracking angle is followed by a turn of that radius before the next; but never
  // sooner than kOverdueM and kLostM, which a steep wall's blind band and the depth filter's
  // lag take whatever the vehicle (Odyssey II's 8 m turn gives just these). A run reverses
  // at the zone edge only when it began more than the overdue distance away.
  static constexpr double kTangentBaseM = 5;
  static constexpr double kOverduePerTurnRadius = 3.75;
  static constexpr double kLostPerTurnRadius = 7.5;
  static constexpr double kOverdueM = 30;
  static constexpr double kLostM = 60;
  // A crossing tells which side is deep only when made at least 20° across the tangent:
  // |cos(heading − the tangent's right normal)| = |sin(heading − tangent)| ≥ sin 20°. Nearer
  // along it, the heading's noise and the contour's bend decide the sign.
  static constexpr double kOrientMinAcross = 0.3420201433256687;
  // Inside a gap of no returns that may still be bridged, the heading off the tangent: the
  // contour lies somewhere in the blind band, and straight across is the shortest way out.
  static constexpr double kGapAngleRad = 1.5707963267948966;

  //! What a ping with a return did.
  enum class Ping {
    GapCrossing,  //!< the first return after a gap lies on the other side: edgel() is the crossing
    Settling,     //!< the filter still holds depths from before such a gap
    Depth,        //!< an ordinary return (edgel() holds a crossing if one became firm)
  };
  //! Why a run ended.
  enum class End { None, Closed, Lost };
  struct Step {
    std::optional<double> headingRad;  //!< the heading to steer, unless the run ended
    End end = End::None;
  };

  explicit ContourTracker(ContourTrackerParams params)
      : p_(params),
        overdueM_(std::max(kOverdueM, kOverduePerTurnRadius * params.turnRadiusM)),
        lostM_(std::max(kLostM, kLostPerTurnRadius * params.turnRadiusM)),
        crossings_(mapping::CrossingParams{params.threshM, params.hysteresisM, std::numeric_limits<double>::infinity(),
                                           lostM_, false}) {}

  //! Track run after the last crossing beyond which a crossing is overdue (m).
  [[nodiscard]] double overdueM() const { return overdueM_; }
  //! ... and the contour lost (m); also the longest gap of no returns bridged.
  [[nodiscard]] double lostM() const { return lostM_; }
  //! Successive crossings farther apart than this are not one stretch of contour with a
  //! hole (the run went round a bend, or came back to the contour elsewhere).
  [[nodiscard]] double holeMaxM() const { return 2 * lostM_; }

  //! At the start of each step: no edgel found yet.
  void beginStep() { newEdgel_.reset(); }
  //! A ping without a return at (n, e); true when it begins a gap.
  bool noReturn(double n, double e);
  //! A ping with a return: the raw and filtered depths at (n, e), time t, heading h.
  Ping ping(double n, double e, double t, double headingRad, double rawM, double filteredM);
  //! The vehicle is at (n, e): counts the distance run since the last edgel.
  void moved(double n, double e);
  //! The crossing found at this step, if any.
  [[nodiscard]] const std::optional<Edgel>& edgel() const { return newEdgel_; }
  [[nodiscard]] bool inGap() const { return crossings_.inGap(); }

  //! Starts a run here; `reversed`: back at the start of the last one, to follow it the
  //! other way. Returns the description of the run for the "track" event.
  std::string start(ContourMap& map, double n, double e, double t, double headingRad, const std::string& why,
                    bool reversed = false);
  //! The run has just begun in `hole` (a pass across it met the contour there): joins its
  //! first crossing to those of the hole's ends within the chord of it, as successive
  //! crossings are joined, so the hole's cells are marked.
  void joinHole(ContourMap& map, const ContourHole& hole, double t);
  //! A new feature cell the vehicle's own sample found at this step, in the run.
  void newCell(std::optional<mapping::Cell> c);
  //! One step of the run: the heading to steer, or why it ended. `filteredM`: the
  //! filtered depth (none without a return).
  Step step(ContourMap& map, double t, double headingRad, std::optional<double> filteredM);
  //! A run's end: the cells around which candidates are to be put (none for a run that
  //! closed on mapped cells), and the description for the "track_end" event.
  struct Ended {
    std::vector<mapping::Cell> around;
    std::string text;
  };
  //! Ends the run, for the reason `why`.
  Ended end(bool closed, const std::string& why);
  //! The vehicle left the zone at (n, e) while the run went on: remember where it began,
  //! to follow the contour the other way from there.
  void leftZone(double n, double e);
  //! Where to go back to after the zone edge, if anywhere.
  [[nodiscard]] const std::optional<Point2>& reverseTo() const { return reverseTo_; }
  void clearReverse() { reverseTo_.reset(); }

  [[nodiscard]] double sinceEdgelM() const { return sinceEdgelM_; }
  [[nodiscard]] const std::vector<Edgel>& run() const { return run_; }
  //! The holes of every run so far, in the order they were made.
  [[nodiscard]] const std::vector<ContourHole>& holes() const { return holes_; }
  [[nodiscard]] Point2 tangent() const { return tangent_; }
  //! The point `distanceM` on along the run's latest tangent from its latest crossing (from
  //! where it began, before its first).
  [[nodiscard]] Point2 ahead(double distanceM) const;
  [[nodiscard]] int orient() const { return orient_; }  //!< +1: the deep side is to the right
  [[nodiscard]] bool haveTangent() const { return haveTangent_; }

 private:
  void rememberReverse();
  void markBetween(ContourMap& map, const Edgel& a, const Edgel& b, double t);
  [[nodiscard]] std::string describe(const std::string& why, Point2 from) const;

  ContourTrackerParams p_;
  double overdueM_;                    // overdueM()
  double lostM_;                       // lostM()
  mapping::LevelCrossings crossings_;  // the crossings of the contour in the pings
  double trend_ = 0;                   // change of the filtered depth over the last ping
  std::optional<Edgel> newEdgel_;      // an edgel found at this step
  std::vector<Edgel> run_;             // edgels of the current tracking run
  std::vector<ContourHole> holes_;     // successive crossings too far apart to be joined
  int orient_ = 1;                     // +1: the deep side is to the right of the tangent
  Point2 tangent_{1, 0};               // unit vector along the contour, in the direction of progress
  double sinceEdgelM_ = 0;             // distance run since the last edgel
  double lastN_ = 0, lastE_ = 0;       // the position at the previous step
  Point2 anchor_{};                    // the run's latest crossing, or where it began
  int knownStreak_ = 0;                // consecutive edgels in cells mapped some time ago
  int runNewCells_ = 0;
  std::vector<mapping::Cell> runCells_;  // feature cells the current run found
  bool haveTangent_ = false;
  Point2 reverseTangent_{1, 0};  // where reverseTo_ leads: the sense to track from there
  int reverseOrient_ = 1;
  bool runReversed_ = false;  // the current run went back to follow a contour the other way
  double runStartT_ = 0;      // when the current run began
  //! A span of time [from, to] (s).
  struct Span {
    double from = 0, to = 0;
  };
  Span reverseStart_;  // when the run reverseTo_ returns to (a reversed run: its own) mapped the cells about its start
  std::optional<mapping::Cell> reverseCell_;  // the first cell of the run reverseTo_ returns to
  std::optional<Point2> reverseTo_;           // after the zone edge: the run's start, to follow the other way
};

}  // namespace afm::behavior
