#pragma once
//! Ground truth on the mapper's grid: which cells hold the true feature (an isobath of the TIN).

#include <vector>

#include "afm/mapping/GridMaps.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::analysis {

//! What counts as a true feature cell.
enum class TruthMode {
  Contour,        //!< the cells the isobath passes through
  Region,         //!< those, plus every cell whose centre is deeper than the level
  RegionOutside,  //!< those, plus every cell whose centre is shallower than the level
};

//! The cells of `grid` a segment from (n0, e0) to (n1, e1) (local frame, m) passes through,
//! in order from the first end, each once; cells outside the grid are left out. Walked exactly
//! cell by cell (Amanatides–Woo): a cell whose square the segment meets is listed, one it only
//! misses is not. Where the segment passes exactly through a cell corner, one of the two cells
//! beside the corner (the one across the vertical, east–west boundary first) is listed too.
//! A point on a cell boundary belongs to the cell north (east) of it, as in
//! GridSpec::cellAtUnbounded.
std::vector<mapping::Cell> segmentCells(const mapping::GridSpec& grid, double n0, double e0, double n1, double e1);

//! Row-major flags (1 = true feature cell, size grid.cellCount(), row 0 = south).
//! Contour: every cell a polyline of terrain::isolines(tin, {levelM}) passes through.
//! Region / RegionOutside: those plus every cell whose centre's TinTerrain depth is strictly
//! deeper / shallower than levelM; a centre with no data (outside the hull, in a masked
//! triangle) adds nothing. The Tin overload copies the TIN into a TinTerrain for the region
//! modes; pass a TinTerrain to avoid that. Throws UsageError, before the flags are
//! allocated, for a grid of more than mapping::kMaxGridCells cells.
std::vector<unsigned char> trueFeatureCells(const terrain::Tin& tin, const mapping::GridSpec& grid, double levelM,
                                            TruthMode mode);
std::vector<unsigned char> trueFeatureCells(const terrain::TinTerrain& terrain, const mapping::GridSpec& grid,
                                            double levelM, TruthMode mode);

}  // namespace afm::analysis
