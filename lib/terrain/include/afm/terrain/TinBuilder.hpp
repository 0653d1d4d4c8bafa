#pragma once
//! Delaunay triangulation of soundings into a Tin (CGAL, in the only CGAL translation unit).

#include <cstdint>
#include <string>
#include <vector>

#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

//! How soundings at the same (east, north) are merged into one vertex.
enum class DuplicateRule {
  Shoalest,  //!< keep the shallowest depth (the hydrographic, safe-side choice; default)
  Mean,      //!< the mean of the depths
  First,     //!< the first given
};

//! Parses "shoalest", "mean" or "first"; throws UsageError naming the accepted values.
DuplicateRule parseDuplicateRule(const std::string& text);
std::string toString(DuplicateRule rule);

struct BuildStats {
  std::uint64_t inputPoints = 0;
  std::uint64_t mergedDuplicates = 0;  //!< points that fell on an earlier point's (east, north)
};

//! Triangulates points given in the local frame (east, north, depth). Throws GeometryError
//! when fewer than three distinct points remain or all of them lie on one line.
Tin triangulate(std::vector<Vertex> points, DuplicateRule rule, BuildStats* stats = nullptr);

}  // namespace afm::terrain
