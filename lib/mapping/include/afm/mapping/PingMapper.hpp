#pragma once
//! Maps built from a run's pings after the fact, the way trench_finder builds its own
//! while it flies: for a lawnmower baseline, or any run, so that its feature map can be
//! judged against the truth with the same detector and the same cells.

#include <array>
#include <vector>

#include "afm/core/LocalFrame.hpp"
#include "afm/mapping/Detector.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::mapping {

//! One altimeter ping as the vehicle knew it.
struct PingSample {
  double t = 0;      //!< time (s)
  double north = 0;  //!< navigated position (m)
  double east = 0;
  double rawDepthM = 0;       //!< bottom depth of this ping alone; NaN without a return
  double filteredDepthM = 0;  //!< filtered bottom depth after this ping; NaN before any
};

struct PingMap {
  GridMaps maps;
  //! (time, feature cells mapped so far), one point per new feature cell.
  std::vector<std::array<double, 2>> hits;
};

//! Maps pings one at a time, as they come (mapPings' rules, below).
class PingMapper {
 public:
  //! Throws afm::UsageError for an empty zone, a bad cell size or a grid of too many cells
  //! (GridSpec::forZone, whose message names the zone and cell size as `names` says), before
  //! the maps are allocated, and what the detector throws for bad parameters.
  PingMapper(const Zone& zone, double cellM, const DetectParams& detect, const GridNames& names = {});
  void add(const PingSample& ping);
  [[nodiscard]] const GridMaps& maps() const { return out_.maps; }
  [[nodiscard]] const std::vector<std::array<double, 2>>& hits() const { return out_.hits; }
  //! The maps and hits so far, moved out.
  [[nodiscard]] PingMap take() { return std::move(out_); }

 private:
  Zone zone_;
  PingMap out_;
  FeatureDetector detector_;
};

//! Feeds the pings in order through a FeatureDetector with `detect` into maps on the grid
//! of `zone` with cells of `cellM`, with trench_finder's rules: a ping inside the zone
//! visits its cell; a ping with a return and a filtered depth adds that depth to its cell
//! (inside the grid) and is a feature sample when the detector says so, which marks its
//! cell when inside the zone; a ping without a return feeds nothing to the detector.
//! Throws what PingMapper's constructor throws.
PingMap mapPings(const std::vector<PingSample>& pings, const Zone& zone, double cellM, const DetectParams& detect,
                 const GridNames& names = {});

}  // namespace afm::mapping
