#pragma once
//! The adaptive feature mapper's grid maps (thesis §3.7, appendix A): a regular grid of
//! square cells over the survey zone with a visitation layer, a feature layer and a
//! bottom-depth layer, plus a small registry of further named layers for other sensors.
//!
//! Frame: the local frame, north and east in metres. A cell is (row, col); row 0 is the
//! southernmost row and rows increase northward, col 0 is the westernmost column and
//! columns increase eastward. Every raw layer is stored row-major (index = row·cols + col),
//! so element 0 is the south-west cell. Depths are metres below the surface (positive
//! down); times are simulation seconds.

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "afm/core/LocalFrame.hpp"

namespace afm::mapping {

//! A grid cell: row northward from the south edge, col eastward from the west edge.
//! Ordered row-major (by row, then col).
struct Cell {
  int row = 0;
  int col = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
  // NOLINTNEXTLINE(modernize-use-nullptr): the literal 0 is in the defaulted comparison
  friend auto operator<=>(const Cell&, const Cell&) = default;
};

//! The most cells a map grid may have (rows × cols), refused by GridSpec::forZone (and
//! GridMaps) before any layer is allocated. The eight layers of GridMaps take 52 bytes a
//! cell, and a simulation or `afm metrics` 80 to 110 bytes a cell at its peak with the
//! candidate, path and truth cells beside them (measured: 0.8 GB for `afm simulate` with a
//! trench_finder grid of 9.8 million cells, 1.1 GB for `afm metrics` mapping pings on 9.7
//! million), so the limit keeps a run near 1 GB of memory, two runs of a sweep side by side
//! on an ordinary machine. A real survey is far below it: the thesis' zone (1.4 × 1.8 km in
//! 10 m cells) has 25 200 cells, a 10 km square in 3.2 m cells 9.8 million. It also keeps
//! every row-major index well within an int.
inline constexpr std::size_t kMaxGridCells = 10'000'000;

//! How a refusal of too many cells names the options a grid comes from, so that it can say
//! what to change (each may hold option marks, afm/core/Option.hpp).
struct GridNames {
  std::string zone = "the zone";           //!< what the zone is: "the zone of lawnmower in RUN/mission.msn"
  std::string zoneFix = "a smaller zone";  //!< what to give instead; empty when the zone cannot be changed
  std::string cellSize = "cell size";      //!< the cell size's key: "cell_size", option("cell_size_m")
  //! The zone the caller would give at another cell size, when it depends on it (a box
  //! widened to whole cells); empty when the zone is fixed. The cell size the refusal names
  //! is one at which that zone fits.
  std::function<Zone(double cellM)> zoneAt;
};

//! The names of the zone and cell size of a mission's mapping behavior (trench_finder, or a
//! lawnmower given a detect_thresh), as its script gives them.
inline GridNames behaviorGridNames() {
  return {"the zone", "a smaller zone (north_lim, south_lim, east_lim and west_lim)", "cell_size", {}};
}

//! The geometry of a grid: its south-west corner, cell size and extent. Cell (r, c)
//! covers north ∈ [southM + r·cellM, southM + (r+1)·cellM), east likewise from westM.
struct GridSpec {
  double southM = 0;  //!< north coordinate of the grid's south edge (m)
  double westM = 0;   //!< east coordinate of the grid's west edge (m)
  double cellM = 1;   //!< side of a square cell (m), > 0
  int rows = 0;       //!< number of rows (south → north)
  int cols = 0;       //!< number of columns (west → east)

  //! The grid covering the zone south ≤ north ≤ north, west ≤ east ≤ east with cells of
  //! `cellM`: rows = ceil((north − south)/cellM), cols = ceil((east − west)/cellM) (a
  //! quotient within 1e-9 relative of an integer counts as that integer, so a 100 m zone
  //! of 0.1 m cells has 1000 rows, not 1001). The grid may overhang the zone's north and
  //! east edges by less than a cell. Throws afm::UsageError unless cellM > 0,
  //! north > south and east > west (all finite), and when the grid would have more than
  //! kMaxGridCells cells: "the map grid would have too many cells: …", naming the zone and
  //! the cell size as `names` says and giving the smallest cell size that fits. Nothing is
  //! allocated, so it is also the check of a zone before the grid is made.
  static GridSpec forZone(double south, double north, double west, double east, double cellM,
                          const GridNames& names = {});

  //! North coordinate of the grid's north edge: southM + rows·cellM (m).
  [[nodiscard]] double northM() const { return southM + rows * cellM; }
  //! East coordinate of the grid's east edge: westM + cols·cellM (m).
  [[nodiscard]] double eastM() const { return westM + cols * cellM; }
  //! rows·cols.
  [[nodiscard]] std::size_t cellCount() const {
    return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  }
  //! True when 0 ≤ row < rows and 0 ≤ col < cols.
  [[nodiscard]] bool contains(Cell c) const { return c.row >= 0 && c.row < rows && c.col >= 0 && c.col < cols; }
  //! The cell holding the point (north, east) in metres; nullopt outside the grid. The
  //! grid is closed: a point exactly on the north (east) edge belongs to the last row
  //! (column); each interior cell boundary belongs to the cell north (east) of it.
  [[nodiscard]] std::optional<Cell> cellAt(double north, double east) const;
  //! The cell whose square would hold (north, east) if the grid were unbounded
  //! (floor((north − southM)/cellM), floor((east − westM)/cellM)); may lie outside.
  [[nodiscard]] Cell cellAtUnbounded(double north, double east) const;
  //! The centre of cell c (metres, local frame); c need not lie inside the grid.
  [[nodiscard]] Point2 centre(Cell c) const { return {southM + (c.row + 0.5) * cellM, westM + (c.col + 0.5) * cellM}; }
  //! Row-major index row·cols + col (c must lie inside the grid).
  [[nodiscard]] int index(Cell c) const { return c.row * cols + c.col; }
  //! The cell of a row-major index.
  [[nodiscard]] Cell cellOf(int index) const { return {index / cols, index % cols}; }
};

//! Throws afm::UsageError for a grid made by hand (not by GridSpec::forZone, which names the
//! zone) of more than kMaxGridCells cells, before anything of it is allocated.
void checkCellCount(const GridSpec& spec);

//! An extra named layer: one double per cell, row-major, initialised to `fill`.
class Layer {
 public:
  Layer(std::string name, const GridSpec& spec, double fill);
  [[nodiscard]] const std::string& name() const { return name_; }
  //! The value of cell c (c must lie inside the grid).
  [[nodiscard]] double at(Cell c) const { return values_[index(c)]; }
  //! Sets the value of cell c (c must lie inside the grid).
  void set(Cell c, double v) { values_[index(c)] = v; }
  //! The raw values, row-major, row 0 = south.
  [[nodiscard]] const std::vector<double>& values() const { return values_; }
  [[nodiscard]] std::vector<double>& values() { return values_; }

 private:
  // Row-major, computed in size_t: rows × cols may exceed the range of int.
  [[nodiscard]] std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c.col);
  }

  std::string name_;
  int cols_;
  std::vector<double> values_;
};

//! The grid maps of one mission.
//!
//! Mutators (visit, addFeature, addDepth) throw afm::Error (ExitCode::Internal: a caller
//! bug) for a cell outside the grid; queries of a cell outside the grid return the
//! never-touched value (0, NaN or false) instead.
class GridMaps {
 public:
  //! Throws afm::UsageError unless spec.rows > 0, spec.cols > 0, spec.cellM > 0 and the
  //! grid has at most kMaxGridCells cells (checked before any layer is allocated).
  explicit GridMaps(GridSpec spec);
  [[nodiscard]] const GridSpec& spec() const { return spec_; }

  // --- visitation layer: where the vehicle has been ---------------------------------
  //! Records a visit of cell c at time t (s): the count grows by one, the first visit
  //! time is set on the first visit, the last visit time becomes t. A first visit bumps
  //! version().
  void visit(Cell c, double t);
  //! The number of visit() calls for c (0 if never).
  [[nodiscard]] int visits(Cell c) const;
  //! The time (s) of the first visit of c; NaN if never visited.
  [[nodiscard]] double firstVisitS(Cell c) const;
  //! The time (s) given to the latest visit() of c; NaN if never visited.
  [[nodiscard]] double lastVisitS(Cell c) const;
  //! visits(c) > 0.
  [[nodiscard]] bool visited(Cell c) const { return visits(c) > 0; }

  // --- feature layer: where the detector fired ---------------------------------------
  //! Records a feature sample of bottom depth depthM (m, positive down) in cell c at time
  //! t (s): the count grows by one, the mean feature depth is updated (running mean), the
  //! first detection time is set on the first one. The first feature of a cell bumps
  //! version().
  void addFeature(Cell c, double depthM, double t);
  //! The number of feature samples in c (0 if none).
  [[nodiscard]] int featureCount(Cell c) const;
  //! Mean bottom depth (m) of c's feature samples; NaN if none.
  [[nodiscard]] double featureMeanDepth(Cell c) const;
  //! Time (s) of c's first feature sample; NaN if none.
  [[nodiscard]] double firstFeatureS(Cell c) const;
  //! featureCount(c) > 0.
  [[nodiscard]] bool isFeature(Cell c) const { return featureCount(c) > 0; }

  // --- depth layer: every bottom depth sampled, for later contouring -----------------
  //! Adds one bottom-depth sample depthM (m, positive down) to cell c (count and running
  //! mean). Does not change version().
  void addDepth(Cell c, double depthM);
  //! The number of depth samples in c.
  [[nodiscard]] int depthCount(Cell c) const;
  //! Mean of c's depth samples (m); NaN if none.
  [[nodiscard]] double meanDepth(Cell c) const;

  // --- summary --------------------------------------------------------------------------
  //! Starts at 0 and grows by one at every change of the visited set or of the feature
  //! set (first visit of a cell, first feature of a cell); a cached derived product
  //! (candidates, unmapped regions) is stale when the version it was built at differs.
  [[nodiscard]] std::uint64_t version() const { return version_; }
  //! Number of cells visited at least once.
  [[nodiscard]] std::size_t visitedCount() const { return visitedCount_; }
  //! Number of cells with at least one feature sample.
  [[nodiscard]] std::size_t featureCellCount() const { return featureCellCount_; }

  // --- raw layers for export: row-major, row 0 = south, size rows·cols ---------------
  [[nodiscard]] const std::vector<int>& visitCounts() const { return visitCounts_; }
  [[nodiscard]] const std::vector<double>& firstVisitTimes() const { return firstVisit_; }  //!< s, NaN = never
  [[nodiscard]] const std::vector<double>& lastVisitTimes() const { return lastVisit_; }    //!< s, NaN = never
  [[nodiscard]] const std::vector<int>& featureCounts() const { return featureCounts_; }
  [[nodiscard]] const std::vector<double>& featureMeanDepths() const { return featureMean_; }   //!< m, NaN = none
  [[nodiscard]] const std::vector<double>& firstFeatureTimes() const { return featureFirst_; }  //!< s, NaN = none
  [[nodiscard]] const std::vector<int>& depthCounts() const { return depthCounts_; }
  [[nodiscard]] const std::vector<double>& meanDepths() const { return depthMean_; }  //!< m, NaN = none

  // --- named layers -------------------------------------------------------------------
  //! The names of the built-in layers, in this order: "visits", "first_visit_s",
  //! "last_visit_s", "features", "feature_mean_depth_m", "first_feature_s",
  //! "depth_count", "mean_depth_m".
  static const std::vector<std::string>& builtinLayerNames();
  //! The extra layer `name`, created filled with `fill` (default NaN) if absent (`fill`
  //! is ignored when it exists). References stay valid for the life of the GridMaps.
  //! Throws afm::UsageError if `name` is a built-in layer's name or empty.
  Layer& layer(std::string_view name, double fill = std::numeric_limits<double>::quiet_NaN());
  //! The extra layer `name`, or nullptr.
  [[nodiscard]] const Layer* findLayer(std::string_view name) const;
  //! Every layer's name: the built-in ones (above order), then the extra ones (sorted).
  [[nodiscard]] std::vector<std::string> layerNames() const;
  //! A copy of any layer (built-in or extra) as doubles, row-major, for export. Throws
  //! afm::UsageError for an unknown name.
  [[nodiscard]] std::vector<double> layerValues(std::string_view name) const;

 private:
  [[nodiscard]] std::size_t checkedIndex(Cell c, const char* what) const;
  [[nodiscard]] std::optional<std::size_t> queryIndex(Cell c) const;

  GridSpec spec_;
  std::vector<int> visitCounts_;
  std::vector<double> firstVisit_, lastVisit_;
  std::vector<int> featureCounts_;
  std::vector<double> featureMean_, featureFirst_;
  std::vector<int> depthCounts_;
  std::vector<double> depthMean_;
  std::map<std::string, Layer, std::less<>> extra_;
  std::uint64_t version_ = 0;
  std::size_t visitedCount_ = 0;
  std::size_t featureCellCount_ = 0;
};

}  // namespace afm::mapping
