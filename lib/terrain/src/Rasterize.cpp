#include "afm/terrain/Rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::terrain {

DepthGrid rasterizeTin(const TinTerrain& terrain, double cellM, std::size_t maxCells) {
  if (!std::isfinite(cellM) || !(cellM > 0)) {
    throw UsageError("the cell size is " + formatDouble(cellM) + " m, but should be a number greater than 0");
  }
  const Tin& tin = terrain.tin();
  double minN = std::numeric_limits<double>::infinity();
  double minE = minN;
  double maxN = -minN;
  double maxE = -minN;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    if (tin.mask[t] != 0) continue;
    for (const std::int32_t i : tin.triangles[t]) {
      const Vertex& v = tin.vertices[static_cast<std::size_t>(i)];
      minN = std::min(minN, v.north);
      maxN = std::max(maxN, v.north);
      minE = std::min(minE, v.east);
      maxE = std::max(maxE, v.east);
    }
  }
  if (!(minN <= maxN)) throw GeometryError("every triangle of the TIN is masked, so it has no depth to rasterise");

  // Edges on whole multiples of the cell size; a quotient within 1e-9 of an integer counts as it.
  const auto cellsOver = [](double lo, double hi, double cell) {
    const double q = (hi - std::floor(lo / cell) * cell) / cell;
    const double r = std::round(q);
    return std::max(1.0, std::abs(q - r) <= 1e-9 * std::max(1.0, q) ? r : std::ceil(q));
  };
  const auto cellsAt = [&](double cell) { return cellsOver(minN, maxN, cell) * cellsOver(minE, maxE, cell); };
  const double rows = cellsOver(minN, maxN, cellM);
  const double cols = cellsOver(minE, maxE, cellM);
  if (rows * cols > static_cast<double>(maxCells)) {
    // The smallest whole number of centimetres that fits, counted up from the area bound
    // (no smaller size can fit: a grid has at least area / cell² cells).
    auto cm = static_cast<long long>(
        std::ceil(std::sqrt((maxN - minN) * (maxE - minE) / static_cast<double>(maxCells)) * 100.0));
    cm = std::max(cm, 1LL);
    while (cellsAt(static_cast<double>(cm) / 100.0) > static_cast<double>(maxCells)) ++cm;
    const double fit = static_cast<double>(cm) / 100.0;
    throw UsageError("at a cell size of " + formatDouble(cellM) + " m the raster of the TIN would be " +
                     formatDouble(cols) + " × " + formatDouble(rows) + " cells, more than the limit of " +
                     std::to_string(maxCells) + "; use a cell size of at least " + formatDouble(fit) + " m");
  }
  DepthGrid g;
  g.cellM = cellM;
  g.southM = std::floor(minN / cellM) * cellM;
  g.westM = std::floor(minE / cellM) * cellM;
  g.rows = static_cast<int>(rows);
  g.cols = static_cast<int>(cols);
  g.depths.assign(g.cellCount(), std::numeric_limits<double>::quiet_NaN());

  TerrainHint hint;
  for (int r = 0; r < g.rows; ++r) {
    const double north = g.southM + (r + 0.5) * cellM;
    double* row = g.depths.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(g.cols);
    // Serpentine order: each row starts next to where the previous one ended, so the hint
    // never has to walk across the whole TIN.
    const bool eastward = r % 2 == 0;
    for (int k = 0; k < g.cols; ++k) {
      const int c = eastward ? k : g.cols - 1 - k;
      const double east = g.westM + (c + 0.5) * cellM;
      if (const auto d = terrain.depthAt(north, east, hint)) {
        row[c] = *d;
        ++g.validCells;
      }
    }
  }
  return g;
}

}  // namespace afm::terrain
