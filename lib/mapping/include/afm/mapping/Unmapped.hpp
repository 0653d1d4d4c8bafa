#pragma once
//! Seeking new features (thesis §3.7.2): "proceed to the center of the largest unmapped
//! region". The largest unmapped region is the largest empty circle of the visitation
//! map: centred on an unvisited cell centre, bounded by the nearest visited cell centre
//! and by the grid's edge. Local frame, north and east in metres.

#include <optional>
#include <vector>

#include "afm/mapping/GridMaps.hpp"

namespace afm::mapping {

//! A circle in the local frame (metres) and the cell it is centred on.
struct Circle {
  double north = 0;
  double east = 0;
  double radiusM = 0;
  Cell cell{};  //!< the cell whose centre is (north, east)
};

//! The largest empty circle. For every unvisited cell c not in `alsoExcluded`, its radius
//! is min(distance from c's centre to the nearest centre of a visited or `alsoExcluded`
//! cell, distance from c's centre to the nearest grid edge); the cell of largest radius
//! (ties to the first row-major, row 0 = south) gives the circle. The cells of
//! `alsoExcluded` (e.g. regions already searched in vain) count as visited — they are
//! neither centres nor free space; those outside the grid are ignored. nullopt when no
//! cell qualifies (every cell visited or excluded).
//!
//! Radii are computed in cell units, min(√D, b) with D the exact integer squared
//! distance of an exact Euclidean distance transform (Felzenszwalb & Huttenlocher's two
//! 1-D lower-envelope-of-parabolas passes) and b the edge distance (row + ½ etc.), then
//! multiplied by cellM, so results are reproducible bit for bit. Time and memory
//! O(rows·cols): a 200×200 grid takes well under a millisecond.
std::optional<Circle> largestUnmappedRegion(const GridMaps& maps, const std::vector<Cell>& alsoExcluded = {});

//! The side of a level that holds the feature sought: deeper than `levelM` (a trench, the
//! region inside a depth contour), or shallower.
struct FeatureSide {
  double levelM = 0;
  bool deeper = true;
  [[nodiscard]] bool holds(double depthM) const { return deeper ? depthM > levelM : depthM < levelM; }
};

//! The largest unmapped region beside the feature: the largest circle centred on an
//! unvisited cell not in `alsoExcluded`, its radius the distance to the nearest centre of a
//! visited or excluded cell alone (the grid's edge does not bound it: a strip along the
//! zone's edge counts as far as it reaches inward), whose border lies on the feature's side:
//! of the cells with a mean depth within a cell and a half beyond the radius of its centre,
//! at least half hold `side`. Ties to the first row-major, as largestUnmappedRegion.
//! nullopt when no circle qualifies (none borders mapped depths on that side). Time
//! O(rows·cols·log) plus the border scans of the circles tried, largest first.
std::optional<Circle> largestUnmappedRegionBesideFeature(const GridMaps& maps, const FeatureSide& side,
                                                         const std::vector<Cell>& alsoExcluded = {});

//! The squared Euclidean distance transform of a rows×cols row-major mask, in cell units:
//! for every cell, the squared distance to the nearest cell with site[i] != 0, or −1 when
//! there is no site at all. Exposed for testing; O(rows·cols).
std::vector<long long> squaredDistanceTransform(const std::vector<unsigned char>& site, int rows, int cols);

}  // namespace afm::mapping
