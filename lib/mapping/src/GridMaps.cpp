#include "afm/mapping/GridMaps.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::mapping {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! Cells across a span: ceil(span / cellM), a quotient within 1e-9 relative of an integer
//! counting as that integer, at least 1. A double, so that no span overflows it.
double cellsAcross(double span, double cellM) {
  const double q = span / cellM;
  const double nearest = std::round(q);
  const double n = std::abs(q - nearest) <= 1e-9 * std::max(1.0, q) ? nearest : std::ceil(q);
  return std::max(1.0, n);
}

double cellsOver(double height, double width, double cellM) {
  return cellsAcross(height, cellM) * cellsAcross(width, cellM);
}

//! The smallest cell size of two significant digits at which the zone has at most
//! kMaxGridCells cells: the height × width zone, or the one `zoneAt` gives at that size.
double smallestFittingCell(double height, double width, const std::function<Zone(double)>& zoneAt) {
  const auto most = static_cast<double>(kMaxGridCells);
  const auto fits = [&](double cellM) {
    if (!zoneAt) return cellsOver(height, width, cellM) <= most;
    const Zone z = zoneAt(cellM);
    return cellsOver(z.north - z.south, z.east - z.west, cellM) <= most;
  };
  // No smaller size fits: the grid covers the zone's area, and each axis has at least one cell.
  const double lower = std::max(std::sqrt(height) * std::sqrt(width / most), std::max(height, width) / most);
  double fit = roundUpTwoDigits(lower);
  // Each step grows by 1 % at least; a few dozen reach any zone (at 4 × `lower` it fits).
  for (int i = 0; i < 1000 && !fits(fit); ++i) fit = roundUpTwoDigits(fit * 1.01);
  return fit;
}

}  // namespace

void checkCellCount(const GridSpec& spec) {
  if (spec.cellCount() > kMaxGridCells) {
    throw UsageError("the map grid would have too many cells: " + std::to_string(spec.rows) + " rows by " +
                     std::to_string(spec.cols) + " columns, " + std::to_string(spec.cellCount()) +
                     " cells, more than the limit of " + std::to_string(kMaxGridCells));
  }
}

GridSpec GridSpec::forZone(double south, double north, double west, double east, double cellM, const GridNames& names) {
  if (!std::isfinite(south) || !std::isfinite(north) || !std::isfinite(west) || !std::isfinite(east) ||
      !std::isfinite(cellM)) {
    throw UsageError("the map zone and cell size must be finite numbers");
  }
  if (!(cellM > 0)) throw UsageError("the map cell size must be positive, not " + formatDouble(cellM) + " m");
  if (!(north > south)) {
    throw UsageError("the map zone's north limit (" + formatDouble(north) + " m) must exceed its south limit (" +
                     formatDouble(south) + " m)");
  }
  if (!(east > west)) {
    throw UsageError("the map zone's east limit (" + formatDouble(east) + " m) must exceed its west limit (" +
                     formatDouble(west) + " m)");
  }
  // Checked before any layer is allocated: a zone far larger than the survey (an outlier
  // position, a limit mistyped by a few zeros) or a tiny cell would take the memory.
  const double rows = cellsAcross(north - south, cellM);
  const double cols = cellsAcross(east - west, cellM);
  if (rows * cols > static_cast<double>(kMaxGridCells)) {
    const double fit = smallestFittingCell(north - south, east - west, names.zoneAt);
    throw UsageError("the map grid would have too many cells: " + names.zone + " (north " + formatDouble(south) +
                     " to " + formatDouble(north) + " m, east " + formatDouble(west) + " to " + formatDouble(east) +
                     " m) at a cell size of " + formatDouble(cellM) + " m would be " + formatCount(rows) +
                     (rows == 1 ? " row" : " rows") + " by " + formatCount(cols) +
                     (cols == 1 ? " column, " : " columns, ") + formatCount(rows * cols) +
                     " cells, more than the limit of " + std::to_string(kMaxGridCells) + "; give " +
                     (names.zoneFix.empty() ? std::string() : names.zoneFix + ", or ") + "a " + names.cellSize +
                     " of at least " + formatDouble(fit) + " m");
  }
  GridSpec s;
  s.southM = south;
  s.westM = west;
  s.cellM = cellM;
  s.rows = static_cast<int>(rows);
  s.cols = static_cast<int>(cols);
  return s;
}

Cell GridSpec::cellAtUnbounded(double north, double east) const {
  return {static_cast<int>(std::floor((north - southM) / cellM)), static_cast<int>(std::floor((east - westM) / cellM))};
}

std::optional<Cell> GridSpec::cellAt(double north, double east) const {
  if (!std::isfinite(north) || !std::isfinite(east)) return std::nullopt;
  if (north < southM || north > northM() || east < westM || east > eastM()) return std::nullopt;
  const double r = std::floor((north - southM) / cellM);
  const double c = std::floor((east - westM) / cellM);
  Cell cell{static_cast<int>(std::clamp(r, 0.0, static_cast<double>(rows - 1))),
            static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cols - 1)))};
  return cell;
}

Layer::Layer(std::string name, const GridSpec& spec, double fill)
    : name_(std::move(name)), cols_(spec.cols), values_(spec.cellCount(), fill) {}

GridMaps::GridMaps(GridSpec spec) : spec_(spec) {
  if (spec_.rows <= 0 || spec_.cols <= 0 || !(spec_.cellM > 0) || !std::isfinite(spec_.cellM)) {
    throw UsageError("a map grid needs at least one row and one column and a positive cell size");
  }
  checkCellCount(spec_);
  const std::size_t n = spec_.cellCount();
  visitCounts_.assign(n, 0);
  firstVisit_.assign(n, kNaN);
  lastVisit_.assign(n, kNaN);
  featureCounts_.assign(n, 0);
  featureMean_.assign(n, kNaN);
  featureFirst_.assign(n, kNaN);
  depthCounts_.assign(n, 0);
  depthMean_.assign(n, kNaN);
}

std::size_t GridMaps::checkedIndex(Cell c, const char* what) const {
  if (!spec_.contains(c)) {
    throw Error(std::string("GridMaps::") + what + ": cell (" + std::to_string(c.row) + ", " + std::to_string(c.col) +
                ") lies outside the " + std::to_string(spec_.rows) + "×" + std::to_string(spec_.cols) + " grid");
  }
  return static_cast<std::size_t>(spec_.index(c));
}

std::optional<std::size_t> GridMaps::queryIndex(Cell c) const {
  if (!spec_.contains(c)) return std::nullopt;
  return static_cast<std::size_t>(spec_.index(c));
}

void GridMaps::visit(Cell c, double t) {
  const std::size_t i = checkedIndex(c, "visit");
  if (visitCounts_[i]++ == 0) {
    firstVisit_[i] = t;
    ++visitedCount_;
    ++version_;
  }
  lastVisit_[i] = t;
}

int GridMaps::visits(Cell c) const {
  const auto i = queryIndex(c);
  return i ? visitCounts_[*i] : 0;
}

double GridMaps::firstVisitS(Cell c) const {
  const auto i = queryIndex(c);
  return i ? firstVisit_[*i] : kNaN;
}

double GridMaps::lastVisitS(Cell c) const {
  const auto i = queryIndex(c);
  return i ? lastVisit_[*i] : kNaN;
}

void GridMaps::addFeature(Cell c, double depthM, double t) {
  const std::size_t i = checkedIndex(c, "addFeature");
  const int n = ++featureCounts_[i];
  if (n == 1) {
    featureMean_[i] = depthM;
    featureFirst_[i] = t;
    ++featureCellCount_;
    ++version_;
  } else {
    featureMean_[i] += (depthM - featureMean_[i]) / n;
  }
}

int GridMaps::featureCount(Cell c) const {
  const auto i = queryIndex(c);
  return i ? featureCounts_[*i] : 0;
}

double GridMaps::featureMeanDepth(Cell c) const {
  const auto i = queryIndex(c);
  return i ? featureMean_[*i] : kNaN;
}

double GridMaps::firstFeatureS(Cell c) const {
  const auto i = queryIndex(c);
  return i ? featureFirst_[*i] : kNaN;
}

void GridMaps::addDepth(Cell c, double depthM) {
  const std::size_t i = checkedIndex(c, "addDepth");
  const int n = ++depthCounts_[i];
  if (n == 1) {
    depthMean_[i] = depthM;
  } else {
    depthMean_[i] += (depthM - depthMean_[i]) / n;
  }
}

int GridMaps::depthCount(Cell c) const {
  const auto i = queryIndex(c);
  return i ? depthCounts_[*i] : 0;
}

double GridMaps::meanDepth(Cell c) const {
  const auto i = queryIndex(c);
  return i ? depthMean_[*i] : kNaN;
}

const std::vector<std::string>& GridMaps::builtinLayerNames() {
  static const std::vector<std::string> kNames{"visits",      "first_visit_s",        "last_visit_s",
                                               "features",    "feature_mean_depth_m", "first_feature_s",
                                               "depth_count", "mean_depth_m"};
  return kNames;
}

Layer& GridMaps::layer(std::string_view name, double fill) {
  if (name.empty()) throw UsageError("a map layer needs a name");
  const auto& builtin = builtinLayerNames();
  if (std::find(builtin.begin(), builtin.end(), name) != builtin.end()) {
    throw UsageError("map layer '" + std::string(name) + "' is built in and cannot be replaced");
  }
  auto it = extra_.find(name);
  if (it == extra_.end()) it = extra_.emplace(std::string(name), Layer(std::string(name), spec_, fill)).first;
  return it->second;
}

const Layer* GridMaps::findLayer(std::string_view name) const {
  const auto it = extra_.find(name);
  return it == extra_.end() ? nullptr : &it->second;
}

std::vector<std::string> GridMaps::layerNames() const {
  std::vector<std::string> names = builtinLayerNames();
  for (const auto& [name, layer] : extra_) names.push_back(name);
  return names;
}

std::vector<double> GridMaps::layerValues(std::string_view name) const {
  const auto ints = [](const std::vector<int>& v) { return std::vector<double>(v.begin(), v.end()); };
  if (name == "visits") return ints(visitCounts_);
  if (name == "first_visit_s") return firstVisit_;
  if (name == "last_visit_s") return lastVisit_;
  if (name == "features") return ints(featureCounts_);
  if (name == "feature_mean_depth_m") return featureMean_;
  if (name == "first_feature_s") return featureFirst_;
  if (name == "depth_count") return ints(depthCounts_);
  if (name == "mean_depth_m") return depthMean_;
  if (const Layer* l = findLayer(name)) return l->values();
  throw UsageError("unknown map layer '" + std::string(name) + "'");
}

}  // namespace afm::mapping
