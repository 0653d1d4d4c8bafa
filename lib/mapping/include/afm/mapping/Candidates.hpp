#pragma once
//! Candidate waypoint cells (thesis §3.7.2, figure 3-18): the cells inside the grid that
//! are not visited and lie within the adjacency radius of a feature cell, i.e. in the
//! 3×3 (radius 1) or 5×5 (radius 2) block centred on one (Chebyshev distance). A feature
//! cell that is itself unvisited is a candidate too. Cells excluded by the planner (a
//! dropped or trapped waypoint) never come back.

#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

#include "afm/mapping/GridMaps.hpp"

namespace afm::mapping {

//! The candidate set, kept up to date incrementally: call onFeature(f) whenever a cell
//! becomes (or is again found to be) a feature cell and onVisit(c) whenever a cell is
//! visited, each right after the GridMaps update (onFeature reads maps.visited(), so a
//! visit must reach the maps before the next onFeature). Then the set equals
//! {c ∈ grid : ¬visited(c), ¬excluded(c), ∃ f fed to onFeature with max(|Δrow|,|Δcol|) ≤ r}.
//! Each update costs O(r² log n) for n candidates; contains() is O(1).
//! The set keeps a reference to `maps`, which must outlive it.
class CandidateSet {
 public:
  //! Throws afm::UsageError unless adjacencyRadius is 1 or 2.
  CandidateSet(const GridMaps& maps, int adjacencyRadius);

  [[nodiscard]] int adjacencyRadius() const { return radius_; }
  //! Adds the unvisited, unexcluded cells of the (2r+1)² block around feature cell f that
  //! lie inside the grid. Reads maps.visited(). f may lie outside the grid (its in-grid
  //! neighbours are added).
  void onFeature(Cell f);
  //! Removes c (a visited cell is never a candidate); c outside the grid is ignored.
  void onVisit(Cell c);
  //! Removes c now and for good (a dropped or trapped waypoint); c outside the grid is ignored.
  void exclude(Cell c);
  //! Rebuilds the set from scratch from the maps' feature and visitation layers (keeping
  //! the exclusions): O(rows·cols·r²). For recovery, not for every step.
  void rebuild();

  [[nodiscard]] bool contains(Cell c) const;
  [[nodiscard]] bool excluded(Cell c) const;
  [[nodiscard]] bool empty() const { return cells_.empty(); }
  [[nodiscard]] std::size_t size() const { return cells_.size(); }
  //! The candidates sorted row-major (by row, then col; row 0 = south).
  [[nodiscard]] std::vector<Cell> cells() const { return {cells_.begin(), cells_.end()}; }
  //! The same, without copying.
  [[nodiscard]] const std::set<Cell>& cellSet() const { return cells_; }
  [[nodiscard]] const GridMaps& maps() const { return maps_; }
  //! Grows by one whenever the set changes.
  [[nodiscard]] std::uint64_t version() const { return version_; }

 private:
  void remove(Cell c);

  const GridMaps& maps_;
  int radius_;
  std::vector<unsigned char> member_;    // row-major flags
  std::vector<unsigned char> excluded_;  // row-major flags
  std::set<Cell> cells_;
  std::uint64_t version_ = 0;
};

}  // namespace afm::mapping
