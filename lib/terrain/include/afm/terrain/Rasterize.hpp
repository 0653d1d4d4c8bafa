#pragma once
//! A TIN sampled on a regular grid: the depth at each cell centre, interpolated linearly in
//! the triangle that holds it (the depth GeoTIFF of `afm export-geotiff TIN.afmtin`).

#include <cstddef>
#include <vector>

#include "afm/terrain/Terrain.hpp"

namespace afm::terrain {

//! The most cells rasterizeTin() fills by default (about 480 MB of memory while writing).
inline constexpr std::size_t kMaxRasterizedCells = 40'000'000;

//! Depths on a grid in the local frame. Cell (r, c) covers north ∈ [southM + r·cellM,
//! southM + (r+1)·cellM), east likewise from westM; row 0 is the south row. Values are
//! row-major (index r·cols + c) in metres, positive down; NaN where there is no data.
struct DepthGrid {
  double southM = 0;
  double westM = 0;
  double cellM = 1;
  int rows = 0;
  int cols = 0;
  std::vector<double> depths;
  std::size_t validCells = 0;  //!< cells holding a depth
  [[nodiscard]] std::size_t cellCount() const {
    return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  }
};

//! The grid of `cellM` squares covering the unmasked triangles of the TIN, its edges on
//! whole multiples of `cellM` in the local frame, each cell holding the TIN's depth at the
//! cell centre (NaN outside the TIN and in masked triangles). The cells are visited row by
//! row with one walking hint, so each query costs about one triangle step.
//! Throws UsageError unless 0 < cellM (finite) and the grid has at most `maxCells` cells
//! (the message gives the smallest cell size that fits), GeometryError when every
//! triangle is masked.
DepthGrid rasterizeTin(const TinTerrain& terrain, double cellM, std::size_t maxCells = kMaxRasterizedCells);

}  // namespace afm::terrain
