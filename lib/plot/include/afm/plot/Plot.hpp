#pragma once
//! Figures of a run directory (`afm plot`): the true and navigated tracks over the truth
//! isobaths, the feature and visitation maps, the feature-hits curve and the navigation
//! error over time, drawn with Cairo (kept out of this header) to PNG, SVG or PDF.
//!
//! Map panels are in the run's local frame: east and north in metres from the origin in
//! summary.json, north up, one metre the same length on both axes.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "afm/io/RunDirectory.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::plot {

//! What to draw. All = the four panels on one page, 2 × 2.
enum class PlotKind { Track, Maps, Hits, NavError, All };

//! "track", "maps", "hits", "nav-error", "all"; throws UsageError naming the value otherwise.
PlotKind parsePlotKind(std::string_view name);
const char* plotKindName(PlotKind kind);

enum class ImageFormat { Png, Svg, Pdf };
//! From the extension (.png, .svg, .pdf, any case); throws UsageError naming the path otherwise.
ImageFormat imageFormatFor(const std::filesystem::path& path);

//! The smallest and largest page side accepted (pixels; points for SVG and PDF).
constexpr int kMinSidePx = 200;
constexpr int kMaxSidePx = 8000;

struct PlotOptions {
  PlotKind kind = PlotKind::All;
  int widthPx = 1200;                   //!< page width: pixels for PNG, points (1/72 in) for SVG and PDF
  int heightPx = 900;                   //!< page height, likewise
  std::optional<double> levelM;         //!< the isobath drawn in colour; default the run's detect threshold
  const terrain::Tin* truth = nullptr;  //!< the truth TIN for the isobaths (none drawn without it)
};

//! Where a map panel puts the local frame on the page: pixel x = x0 + scale·east,
//! pixel y = y0 − scale·north (y down the page, from its top-left corner).
struct MapTransform {
  double x0 = 0;
  double y0 = 0;
  double scale = 1;  //!< pixels per metre
  [[nodiscard]] double px(double east) const { return x0 + scale * east; }
  [[nodiscard]] double py(double north) const { return y0 - scale * north; }
};

//! The transform of the track panel (PlotKind::Track, or the first panel of All) for `run`
//! and `options`: the same numbers plotRun() draws with.
MapTransform trackTransform(const io::RunDirectory& run, const PlotOptions& options);

//! Draws the figure and writes it atomically to `path` (format from its extension). The
//! same inputs give the same bytes (PDF: a fixed creation date). Returns a JSON report:
//! kind, format, size, the level drawn and the panels. Throws UsageError for a bad
//! extension, size or kind, IoError naming the run directory when a file the kind needs is
//! missing (the maps and hits of a run without them; in All their panels say so instead),
//! CrsError when the truth TIN's CRS is not the run's, afm::Error when Cairo fails.
nlohmann::json plotRun(const io::RunDirectory& run, const std::filesystem::path& path, const PlotOptions& options);

}  // namespace afm::plot
