#include "afm/analysis/TruthCells.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/terrain/Isolines.hpp"

namespace afm::analysis {
namespace {

void checkGrid(const mapping::GridSpec& grid, const char* what) {
  if (grid.rows <= 0 || grid.cols <= 0 || !(grid.cellM > 0) || !std::isfinite(grid.cellM)) {
    throw Error(std::string(what) + ": the grid has no cells");
  }
}

//! Clips the parameter range [t0, t1] of p + t·d to lo ≤ p + t·d ≤ hi (one axis, Liang–Barsky).
bool clipAxis(double p, double d, double lo, double hi, double& t0, double& t1) {
  if (d == 0) return p >= lo && p <= hi;
  double ta = (lo - p) / d;
  double tb = (hi - p) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

//! Visits the cells of the segment in grid units (x = columns east of the west edge, y = rows
//! north of the south edge), clipped to a margin of one cell around the grid.
template <typename Visit>
void traverse(const mapping::GridSpec& grid, double x0, double y0, double x1, double y1, Visit&& visit) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  double tEnter = 0;
  double tExit = 1;
  if (!clipAxis(x0, dx, -1.0, grid.cols + 1.0, tEnter, tExit)) return;
  if (!clipAxis(y0, dy, -1.0, grid.rows + 1.0, tEnter, tExit)) return;
  const auto cellIndex = [](double v) { return static_cast<long long>(std::floor(v)); };
  long long ix = cellIndex(tEnter == 0 ? x0 : x0 + tEnter * dx);
  long long iy = cellIndex(tEnter == 0 ? y0 : y0 + tEnter * dy);
  const long long ixEnd = cellIndex(tExit == 1 ? x1 : x0 + tExit * dx);
  const long long iyEnd = cellIndex(tExit == 1 ? y1 : y0 + tExit * dy);
  const int stepX = dx > 0 ? 1 : -1;
  const int stepY = dy > 0 ? 1 : -1;
  long long leftX = std::llabs(ixEnd - ix);
  long long leftY = std::llabs(iyEnd - iy);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameter t at which the line crosses the next vertical (horizontal) cell boundary, computed
  // from the unclipped start so every boundary's parameter is exact and consistent.
  const auto nextX = [&](long long i) { return dx == 0 ? kInf : (static_cast<double>(dx > 0 ? i + 1 : i) - x0) / dx; };
  const auto nextY = [&](long long i) { return dy == 0 ? kInf : (static_cast<double>(dy > 0 ? i + 1 : i) - y0) / dy; };
  double tMaxX = nextX(ix);
  double tMaxY = nextY(iy);
  const auto emit = [&] {
    if (ix >= 0 && ix < grid.cols && iy >= 0 && iy < grid.rows) {
      visit(mapping::Cell{static_cast<int>(iy), static_cast<int>(ix)});
    }
  };
  emit();
  while (leftX > 0 || leftY > 0) {
    const bool stepInX = leftY == 0 || (leftX > 0 && tMaxX <= tMaxY);
    if (stepInX) {
      ix += stepX;
      --leftX;
      tMaxX = nextX(ix);
    } else {
      iy += stepY;
      --leftY;
      tMaxY = nextY(iy);
    }
    emit();
  }
}

template <typename Visit>
void traverseNE(const mapping::GridSpec& grid, double n0, double e0, double n1, double e1, Visit&& visit) {
  traverse(grid, (e0 - grid.westM) / grid.cellM, (n0 - grid.southM) / grid.cellM, (e1 - grid.westM) / grid.cellM,
           (n1 - grid.southM) / grid.cellM, std::forward<Visit>(visit));
}

std::vector<unsigned char> contourCells(const terrain::Tin& tin, const mapping::GridSpec& grid, double levelM) {
  std::vector<unsigned char> flags(grid.cellCount(), 0);
  const auto mark = [&](mapping::Cell c) { flags[static_cast<std::size_t>(grid.index(c))] = 1; };
  for (const terrain::Isoline& line : terrain::isolines(tin, {levelM})) {
    const auto& pts = line.points;
    if (pts.size() == 1) traverseNE(grid, pts[0].north, pts[0].east, pts[0].north, pts[0].east, mark);
    for (std::size_t i = 1; i < pts.size(); ++i) {
      traverseNE(grid, pts[i - 1].north, pts[i - 1].east, pts[i].north, pts[i].east, mark);
    }
  }
  return flags;
}

void addRegion(std::vector<unsigned char>& flags, const terrain::TinTerrain& terrain, const mapping::GridSpec& grid,
               double levelM, bool deeper) {
  terrain::TerrainHint hint;
  for (int r = 0; r < grid.rows; ++r) {
    // Serpentine order keeps consecutive centres adjacent, so the hint makes each query O(1).
    for (int k = 0; k < grid.cols; ++k) {
      const int c = r % 2 == 0 ? k : grid.cols - 1 - k;
      const mapping::Cell cell{r, c};
      const Point2 p = grid.centre(cell);
      const std::optional<double> d = terrain.depthAt(p.north, p.east, hint);
      if (!d) continue;
      if (deeper ? *d > levelM : *d < levelM) flags[static_cast<std::size_t>(grid.index(cell))] = 1;
    }
  }
}

}  // namespace

std::vector<mapping::Cell> segmentCells(const mapping::GridSpec& grid, double n0, double e0, double n1, double e1) {
  checkGrid(grid, "segmentCells");
  std::vector<mapping::Cell> cells;
  traverseNE(grid, n0, e0, n1, e1, [&](mapping::Cell c) { cells.push_back(c); });
  return cells;
}

std::vector<unsigned char> trueFeatureCells(const terrain::TinTerrain& terrain, const mapping::GridSpec& grid,
                                            double levelM, TruthMode mode) {
  checkGrid(grid, "trueFeatureCells");
  mapping::checkCellCount(grid);  // one byte a cell, no more cells than the maps afm makes
  std::vector<unsigned char> flags = contourCells(terrain.tin(), grid, levelM);
  if (mode != TruthMode::Contour) addRegion(flags, terrain, grid, levelM, mode == TruthMode::Region);
  return flags;
}

std::vector<unsigned char> trueFeatureCells(const terrain::Tin& tin, const mapping::GridSpec& grid, double levelM,
                                            TruthMode mode) {
  checkGrid(grid, "trueFeatureCells");
  mapping::checkCellCount(grid);  // one byte a cell, no more cells than the maps afm makes
  if (mode == TruthMode::Contour) return contourCells(tin, grid, levelM);
  const terrain::TinTerrain terrain(tin);
  return trueFeatureCells(terrain, grid, levelM, mode);
}

}  // namespace afm::analysis
