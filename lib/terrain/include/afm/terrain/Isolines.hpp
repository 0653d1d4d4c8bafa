#pragma once
//! Exact isobaths of a TIN: each level's crossings, found by walking triangle adjacency and
//! chained into polylines in the local frame. A vertex exactly at a level counts as deeper,
//! so a line through a vertex has no gap and no repeated point.

#include <optional>
#include <vector>

#include "afm/core/LocalFrame.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

struct Isoline {
  double level = 0;     //!< depth of the line, m
  bool closed = false;  //!< a ring (first point repeated at the end); otherwise open at the hull or a mask
  double lengthM = 0;
  std::vector<Point2> points;  //!< walked with the deeper side on the right
};

//! Isolines of the unmasked triangles at each of `levels` (any order; duplicates ignored).
std::vector<Isoline> isolines(const Tin& tin, std::vector<double> levels);

//! The levels to contour: `explicitLevels`, plus every multiple of `intervalM` (when given)
//! inside the depth range of the TIN's unmasked vertices, sorted and without duplicates.
//! Throws UsageError for a non-positive interval, GeometryError when no level lies inside
//! the data and `requireInside` is set.
std::vector<double> contourLevels(const Tin& tin, const std::vector<double>& explicitLevels,
                                  std::optional<double> intervalM, bool requireInside = true);

}  // namespace afm::terrain
