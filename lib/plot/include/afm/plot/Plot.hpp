#pragma once
//! Figures of a run directory (`afm plot`): the true and navigated tracks over the truth
//! isobaths, the feature and visitation maps, the feature-hits curve and the navigation
//! error over time, drawn with Cairo (kept out of this header) to PNG, SVG or PDF.
//! The colours, line styles and the layout are in docs/formats.md ("Plots").
//!
//! Map panels are in the run's local frame: east and north in metres from the origin in
//! summary.json, north up, one metre the same length on both axes.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/io/RunDirectory.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::plot {

//! What to draw. All = the four panels on one page, 2 × 2.
//! Correction: a run written by `afm correct-nav`, its true track with the navigated track
//! before correction (from the run it was corrected from) and after.
enum class PlotKind { Track, Maps, Hits, NavError, Correction, All };

//! "track", "maps", "hits", "nav-error", "correction", "all"; throws UsageError naming the value otherwise.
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
  //! The true feature cells on the run's grid (row-major, row 0 south, 1 = true; for example
  //! analysis::trueFeatureCells). With them the maps panel colours found, missed and false
  //! cells apart; empty: every feature cell in one colour.
  std::vector<unsigned char> truthCells;
};

//! The isobath the figure draws in colour: options.levelM, else the run's detect threshold
//! (summary.json metrics.feature.level_m), else none.
std::optional<double> isobathLevel(const io::RunDirectory& run, const PlotOptions& options);

//! A rectangle on the page: x, y of its top-left corner, y down the page.
struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  [[nodiscard]] double right() const { return x + w; }
  [[nodiscard]] double bottom() const { return y + h; }
  //! True when the two share some area (touching edges do not count).
  [[nodiscard]] bool overlaps(const Rect& o) const {
    return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
  }
  [[nodiscard]] bool inside(const Rect& o) const {
    return x >= o.x && y >= o.y && right() <= o.right() && bottom() <= o.bottom();
  }
};

//! One tick of an axis: its value and the label printed under or beside it.
struct Tick {
  double value = 0;
  std::string label;
};

//! Ticks over [lo, hi] at a round step (1, 2 or 5 × 10^k) giving about `count` intervals;
//! `integers` (an axis of counts) makes the step at least 1, so every label is a whole number.
std::vector<Tick> axisTicks(double lo, double hi, int count, bool integers);

//! Where a map panel puts the local frame on the page: pixel x = x0 + scale·east,
//! pixel y = y0 − scale·north (y down the page, from its top-left corner).
struct MapTransform {
  double x0 = 0;
  double y0 = 0;
  double scale = 1;  //!< pixels per metre
  [[nodiscard]] double px(double east) const { return x0 + scale * east; }
  [[nodiscard]] double py(double north) const { return y0 - scale * north; }
};

//! Where one panel's parts lie on the page; every text box is measured with the figure's font.
struct PanelLayout {
  PlotKind kind = PlotKind::Track;  //!< Track, Maps, Hits or NavError
  Rect panel;                       //!< its share of the page
  Rect frame;                       //!< the data box (the map, or the axes of a time panel)
  Rect title;                       //!< the panel's title
  std::optional<Rect> scaleBar;     //!< map panels: the bar and its label
  Rect xAxis;                       //!< the tick labels and the axis label below the frame
  Rect yAxis;                       //!< the tick labels and the axis label left of the frame
  Rect legend;                      //!< every legend row
  std::optional<MapTransform> map;  //!< map panels: local frame → page
};

//! The page of `run` drawn with `options`: its title and its panels, the same rectangles
//! plotRun() draws into. A map panel is fitted into its panel whatever the site's aspect
//! ratio; its title and scale bar share the row above the map when both fit beside each
//! other, else the scale bar takes a row of its own below the title. Throws as plotRun().
struct PageLayout {
  Rect title;
  std::vector<PanelLayout> panels;
};
PageLayout pageLayout(const io::RunDirectory& run, const PlotOptions& options);

//! The transform of the track panel (PlotKind::Track, or the first panel of All) for `run`
//! and `options`: the same numbers plotRun() draws with. Throws UsageError for a kind
//! without a track panel.
MapTransform trackTransform(const io::RunDirectory& run, const PlotOptions& options);

//! Draws the figure and writes it atomically to `path` (format from its extension). The
//! same inputs give the same bytes (PDF: a fixed creation date). Returns a JSON report:
//! kind, format, size, the level drawn, the isobath lines and, with truth cells, how many
//! cells were found, missed and false. Throws UsageError when `truthCells` does not match
//! the run's grid; also UsageError for a bad
//! extension, size or kind, IoError naming the run directory when a file the kind needs is
//! missing (the maps and hits of a run without them; in All their panels say so instead),
//! CrsError when the truth TIN's CRS is not the run's, afm::Error when Cairo fails.
nlohmann::json plotRun(const io::RunDirectory& run, const std::filesystem::path& path, const PlotOptions& options);

}  // namespace afm::plot
