#pragma once
//! Where a vehicle's track crossed a depth level (an edgel), found from its pings one at a
//! time. trench_finder's contour tracking steers by these crossings while it flies, and the
//! judge of a run's mapped isobath rebuilds the isobath from them afterwards: both use this
//! one finder, so a ping means the same to both (docs/models.md, "Edgels").
//! Local frame: north, east in metres; depths positive down.

#include <cstddef>
#include <limits>
#include <optional>

namespace afm::mapping {

//! The side of the level a depth lies on: a depth at the level counts as deep, as in the
//! terrain's isolines and the gridded isobath.
[[nodiscard]] inline bool deepOf(double depthM, double levelM) {
  return depthM >= levelM;
}

struct CrossingParams {
  double levelM = 0;  //!< the level (m)
  //! A crossing is taken once the filtered depth lies this far past the level on the new side
  //! (deep: ≥ level + h; shoal: < level − h), and then lies halfway between the first and the
  //! last crossing the depth made since it was last that far on one side: the noise of a gentle
  //! slope crosses the level back and forth within a few metres. 0 takes every crossing as it
  //! comes.
  double hysteresisM = 0;
  //! Consecutive returns farther apart than this give no crossing (a surfacing, a long jump).
  double maxPairM = std::numeric_limits<double>::infinity();
  //! A gap of pings without a return is bridged while each of them lies within this of the
  //! last return before it; a ping farther away ends the chain.
  double maxBridgeM = 60;
  //! After a gap too long to bridge whose first return lies across the level: true, no
  //! crossing at all, the filter's lagging one skipped as after a bridged gap (for placing
  //! the isobath: that one lies beyond the gap's end by the filter's window); false, the
  //! chain starts afresh at that return and the filter's crossing counts when it comes (for
  //! steering: a crossing a window late keeps a contour tracked, where none would lose it).
  bool settleAfterLongGap = true;
};

//! One ping with a return: time (s), navigated position (m), the depth of this ping alone
//! (m) and the filtered depth after it (m), and what the caller wants carried into a
//! crossing it makes (the vehicle's heading).
struct CrossingSample {
  double t = 0;
  double north = 0;
  double east = 0;
  double rawM = 0;
  double filteredM = 0;
  double headingRad = 0;
};

//! A crossing of the level, linearly interpolated between the two depths that lie across it.
struct Crossing {
  double t = 0;        //!< interpolated time (s)
  double sampleT = 0;  //!< the time of the sample that showed the crossing (s)
  double north = 0;    //!< interpolated navigated position (m)
  double east = 0;
  bool toDeep = false;     //!< from the shoal side to the deep side
  double headingRad = 0;   //!< as given with the sample that showed it
  std::size_t sample = 0;  //!< index (among the samples given) of the pair's first sample
};

//! The finder. Feed it every ping in time order: sample() for a ping with a return,
//! noReturn() for one without.
//! - Two consecutive returns whose filtered depths lie across the level make a crossing
//!   between them (subject to the hysteresis and the pair limit).
//! - After a gap of pings without a return, the filter's window still holds depths from
//!   before the gap, so the first return's own depth stands for it: when it lies across the
//!   level from the last filtered depth before the gap, the level was crossed in the gap.
//!   When every ping of the gap lay within the bridge limit of that last return, the
//!   crossing is placed between those two depths (a GapCrossing), and the filtered depth's
//!   crossings are then skipped (Settling) until it lies on the new side too: they only mark
//!   the window's lag. After a longer gap where the level was crossed is not known: see
//!   CrossingParams::settleAfterLongGap.
class LevelCrossings {
 public:
  //! What a sample did.
  enum class Result {
    GapCrossing,  //!< the first return after a bridged gap lies on the other side: crossing() is set
    Settling,     //!< the filter still holds depths from before a gap the level was crossed in
    Depth,        //!< an ordinary return (crossing() holds one if it became firm)
  };

  explicit LevelCrossings(CrossingParams params) : p_(params) {}
  [[nodiscard]] const CrossingParams& params() const { return p_; }

  //! A ping without a return at (n, e); true when it begins a gap.
  bool noReturn(double n, double e);
  //! The same, for a ping `distanceM` from the last return (for samples that keep only that).
  bool noReturnAt(double distanceM);
  //! A ping with a return.
  Result sample(const CrossingSample& s);
  //! The crossing the latest sample made, if any.
  [[nodiscard]] const std::optional<Crossing>& crossing() const { return crossing_; }

  //! The latest pings had no return, since the last one that had.
  [[nodiscard]] bool inGap() const { return inGap_; }
  //! The filtered depth of the last return the next one is compared with; none at the start,
  //! after a crossing in a gap until the filter has settled, and after a chain-ending gap
  //! when the chain starts afresh.
  [[nodiscard]] const std::optional<double>& previousDepth() const { return prevDepth_; }
  //! In a gap: whether a crossing in it can still be placed (no ping of it has yet lain
  //! beyond the bridge limit).
  [[nodiscard]] bool bridging() const { return inGap_ && prevDepth_.has_value() && bridgeable_; }

 private:
  [[nodiscard]] Crossing between(const CrossingSample& s, double depthA, double depthB) const;
  void keep(const CrossingSample& s, std::size_t index);

  CrossingParams p_;
  std::optional<double> prevDepth_;  // the previous return's filtered depth, time and position
  double prevT_ = 0, prevN_ = 0, prevE_ = 0;
  std::size_t prevIndex_ = 0;
  std::size_t samples_ = 0;             // samples given so far
  bool inGap_ = false;                  // the latest pings had no return
  bool bridgeable_ = true;              // no ping of the gap lay beyond the bridge limit
  std::optional<bool> settleDeep_;      // after a crossing in a gap: the side the filter is to settle on
  std::optional<bool> side_;            // the side the depth is clearly on (true: deep), if known
  std::optional<Crossing> firstCross_;  // the first and the latest crossing of the level since
  std::optional<Crossing> lastCross_;   // the depth was last clearly on one side
  std::optional<Crossing> crossing_;    // the crossing the latest sample made
};

}  // namespace afm::mapping
