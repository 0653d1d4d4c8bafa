#pragma once
//! The isobath a vehicle mapped, rebuilt from what it knew: its navigated ping positions and
//! filtered depths (edgels), or the mean depths of the cells it visited (marching squares).
//! Everything is in the local frame (north, east in m; depth positive down).

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "afm/mapping/GridMaps.hpp"

namespace afm::analysis {

//! One valid ping as the vehicle knew it: time (s), navigated position (m), filtered depth (m),
//! the depth rebuilt from this ping alone (m; NaN when not known), whether pings without a
//! return came between it and the previous sample, and then how far the farthest of them lay
//! from that sample (m; 0 when not known).
struct PingSample {
  double t = 0;
  double north = 0;
  double east = 0;
  double depthM = 0;
  double rawDepthM = std::numeric_limits<double>::quiet_NaN();
  bool afterGap = false;
  double gapM = 0;
};

//! The judge's samples, made from a run's pings one at a time (pings.csv by validPings, the
//! records by afm sweep): a ping counts when its status is valid and its filtered depth and
//! navigated position are finite; a sample is afterGap when a ping without a return
//! (a NaN raw depth) came since the sample before it.
class PingSamples {
 public:
  void reserve(std::size_t n) { samples_.reserve(n); }
  void add(double t, double north, double east, double filteredDepthM, double rawDepthM, bool valid) {
    if (!std::isfinite(rawDepthM)) noReturn(north, east);
    if (!valid || !std::isfinite(filteredDepthM) || !std::isfinite(north) || !std::isfinite(east)) return;
    const bool afterGap = gap_ && !samples_.empty();
    samples_.push_back({t, north, east, filteredDepthM, rawDepthM, afterGap, afterGap ? gapM_ : 0.0});
    gap_ = false;
    gapM_ = 0;
  }
  [[nodiscard]] const std::vector<PingSample>& samples() const { return samples_; }
  [[nodiscard]] std::vector<PingSample> take() { return std::move(samples_); }

 private:
  // A ping without a return: how far the gap has reached from the last sample.
  void noReturn(double north, double east) {
    gap_ = true;
    if (samples_.empty()) return;
    const double d = std::hypot(north - samples_.back().north, east - samples_.back().east);
    if (d > gapM_) gapM_ = d;  // false for a NaN position
  }

  std::vector<PingSample> samples_;
  bool gap_ = false;  // a ping without a return since the last sample
  double gapM_ = 0;   // the farthest such ping from the last sample
};

//! A crossing of the level between two consecutive valid pings, linearly interpolated.
struct Edgel {
  double t = 0;      //!< interpolated time (s)
  double north = 0;  //!< interpolated navigated position (m)
  double east = 0;
  std::size_t ping = 0;   //!< index (in the input) of the first ping of the pair
  bool deepening = true;  //!< the pair goes from shallower to deeper than the level
};

//! A reconstructed isobath.
struct ReconLine {
  std::vector<Point2> points;  //!< local frame (m); a closed line repeats its first point
  bool closed = false;
  double lengthM = 0;
  std::size_t edgels = 0;  //!< edgels (or grid-edge crossings) it joins
};

//! The crossings of `levelM` between consecutive samples (in input order; the caller gives
//! them in time order), found by mapping::LevelCrossings, the finder trench_finder's
//! contour tracking uses, without its hysteresis: a depth at the level counts as deep; a pair
//! farther apart than `maxPairGapM` (a surfacing, a long dropout) gives no crossing; a gap of
//! pings without a return (`afterGap`) whose pings all lay within 2 × `maxPairGapM` of the
//! sample before it (60 m at the default 10 m cells, the gap trench_finder itself bridges) is
//! bridged: when the first sample's own depth (`rawDepthM`) lies across the level from the
//! last filtered depth before the gap, the crossing lies between those two depths, and the
//! filtered depths' crossings are then skipped until the filter has settled on the new side,
//! as they only mark the window's lag.
std::vector<Edgel> findEdgels(const std::vector<PingSample>& pings, double levelM, double maxPairGapM);

//! Chains edgels spatially into polylines. From the earliest unused edgel a line grows at
//! both ends by the nearest unused edgel within `maxGapM`, a candidate that would turn the
//! line back being penalised (its distance counts up to three times, by the turn's cosine).
//! A line ends where no edgel lies within `maxGapM`. A line is closed when its ends lie
//! within `maxGapM` of each other and it is longer than 3 × `maxGapM`. Lines of a single
//! edgel are left out (`isolated` counts them). Lines come in the order of their earliest edgel.
std::vector<ReconLine> chainEdgels(const std::vector<Edgel>& edgels, double maxGapM, std::size_t* isolated = nullptr);

//! Marching squares at `levelM` over the grid of cell centres, `meanDepths` row-major (row 0 =
//! south, NaN = unvisited). A square with a NaN corner gives no segment. A corner at the level
//! counts as deep. A saddle (deep corners diagonal) is resolved by the mean of its four
//! corners: when it is deep, the deep corners are joined. Lines keep the deeper side on their
//! right, walking from first point to last; `edgels` counts their crossing points.
std::vector<ReconLine> gridIsolines(const mapping::GridSpec& grid, const std::vector<double>& meanDepths,
                                    double levelM);

//! The default longest link between two edgels of a line (m), for a run whose maps have cells
//! of `cellM` (nullopt: a run without maps): trench_finder's default tracking chord, 40 m, or
//! three cells when they are larger. The tracker joins crossings up to that far apart into
//! the contour it maps (and fills the cells between them), so the isobath rebuilt from its
//! edgels joins the same crossings: where a wall too steep for returns makes it cross
//! straight and loop back, its crossings lie 30 to 40 m apart along the contour.
double defaultEdgelLinkM(std::optional<double> cellM);

//! The default longest pair of pings an edgel lies between (m; findEdgels' `maxPairGapM`,
//! which bridges gaps of no returns up to twice that, as trench_finder does): three cells,
//! or 30 m for a run without maps.
double defaultEdgelPairM(std::optional<double> cellM);

//! The length of a polyline (m).
double polylineLength(const std::vector<Point2>& points);

}  // namespace afm::analysis
