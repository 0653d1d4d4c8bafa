#pragma once
//! trench_finder, the adaptive feature mapper of thesis §3.7–3.8: a feature map and a
//! visitation map over the search zone, candidate cells next to known feature cells,
//! ranked and visited in turn; search patterns when no candidate is left, first at the
//! search start and then at the centre of the largest unmapped region. It asks for
//! heading only (depth and speed are left to other behaviors, as in appendix A). It sees
//! only the navigated position and the filtered bottom depth.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afm/behavior/Behavior.hpp"
#include "afm/behavior/Patterns.hpp"
#include "afm/core/Random.hpp"
#include "afm/mapping/Candidates.hpp"
#include "afm/mapping/Detector.hpp"
#include "afm/mapping/GridMaps.hpp"
#include "afm/mapping/Ranking.hpp"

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
};

//! The internal states of figure 3-20.
enum class TfState { Initialize, Delay, Transit, Survey, Search, Follow, Waypoint, Boundary };
const char* toString(TfState s);

//! The start point of figure 3-21 when no search centre is given: equidistant from the
//! zone's two long sides, and that far from its western (east-west zone) or southern
//! (north-south zone) end.
Point2 defaultSearchStart(const Zone& zone);

class TrenchFinder final : public Behavior {
 public:
  TrenchFinder(int priority, TrenchFinderParams params, RandomStream rng);
  Request step(const Perception& p, std::vector<Event>& events) override;
  [[nodiscard]] std::string state() const override { return toString(state_); }
  [[nodiscard]] const mapping::GridMaps& maps() const { return maps_; }
  [[nodiscard]] const TrenchFinderParams& params() const { return p_; }
  //! (time, feature cells mapped so far), one point per new feature cell.
  [[nodiscard]] const std::vector<std::array<double, 2>>& hits() const { return hits_; }

 private:
  void updateMaps(const Perception& p, bool& newFeatureCell, bool& featureSample);
  void enter(TfState s, double t, const std::string& why, std::vector<Event>& events);
  void startSearch(Point2 centre, double radiusM, double t, std::vector<Event>& events, const std::string& why);
  void seekNewFeatures(const Perception& p, std::vector<Event>& events);
  bool chooseWaypoint(const Perception& p, std::vector<Event>& events);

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
  bool transitThenSearch_ = true;
  double searchRadius_ = 0;
  std::optional<mapping::Cell> target_;
  double bestDistance_ = 0, bestTime_ = 0;
  double followHeading_ = 0;
  int followMisses_ = 0;
  std::uint64_t rankedVersion_ = ~0ULL;
  std::vector<std::array<double, 2>> hits_;
  std::vector<mapping::Cell> searched_;  // centres of finished searches, not searched again
};

}  // namespace afm::behavior
