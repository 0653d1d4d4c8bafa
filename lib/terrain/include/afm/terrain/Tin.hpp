#pragma once
//! The triangulated irregular network (TIN) afm simulates over: vertices in the local frame
//! (north, east in metres from the origin; depth in metres, positive down), triangles
//! counter-clockwise seen from above (in the east-north plane), their neighbours and a mask.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "afm/geo/Crs.hpp"

namespace afm::terrain {

struct Vertex {
  double north = 0;  //!< m from the origin
  double east = 0;   //!< m from the origin
  double depth = 0;  //!< m, positive down
};

//! Why a triangle is masked: bit flags of Tin::mask; 0 = water, part of the surface.
inline constexpr std::uint8_t kMaskLongEdge = 1;     //!< an edge is longer than the import's max_edge_m
inline constexpr std::uint8_t kMaskOutsideClip = 2;  //!< outside the import's clip (water) polygons
inline constexpr std::uint8_t kMaskExcluded = 4;     //!< inside one of the import's exclude (land) polygons

constexpr std::int32_t kNoNeighbor = -1;

//! The extent of a TIN's vertices: north and east (m from the origin) and depth (m). Without
//! vertices every minimum is +∞ and every maximum −∞.
struct TinBounds {
  double minNorth = std::numeric_limits<double>::infinity(), maxNorth = -std::numeric_limits<double>::infinity();
  double minEast = std::numeric_limits<double>::infinity(), maxEast = -std::numeric_limits<double>::infinity();
  double minDepth = std::numeric_limits<double>::infinity(), maxDepth = -std::numeric_limits<double>::infinity();
};

struct Tin {
  geo::LocalFrame frame;  //!< projected CRS and origin
  std::vector<Vertex> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;  //!< vertex indices, counter-clockwise
  std::vector<std::array<std::int32_t, 3>> neighbors;  //!< neighbour opposite vertex i, or kNoNeighbor
  std::vector<std::uint8_t> mask;                      //!< the kMask* bits of each triangle
  std::string metadata;                                //!< JSON text: provenance, import report

  [[nodiscard]] std::size_t maskedCount() const;
  //! The extent of all vertices, masked triangles' included.
  [[nodiscard]] TinBounds bounds() const;
  //! Throws GeometryError when the arrays are inconsistent (sizes, indices, neighbour symmetry).
  void validate(const std::string& what) const;
};

}  // namespace afm::terrain
