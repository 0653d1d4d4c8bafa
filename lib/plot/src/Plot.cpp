#include "afm/plot/Plot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Version.hpp"
#include "afm/io/RunRaster.hpp"
#include "afm/terrain/Isolines.hpp"

namespace afm::plot {
namespace {

struct Rgb {
  double r, g, b;
};
// The colours of the figure; docs/formats.md ("Plots") names them.
constexpr Rgb kBackground{1, 1, 1};
constexpr Rgb kInk{0.15, 0.15, 0.15};
constexpr Rgb kTrueTrack{0, 0, 0};
constexpr Rgb kNavTrack{0.85, 0.15, 0.10};
constexpr Rgb kIsobath{0.10, 0.35, 0.85};
constexpr Rgb kOtherIsobaths{0.78, 0.78, 0.78};
constexpr Rgb kVisited{0.70, 0.83, 0.95};
constexpr Rgb kFeature{0.93, 0.45, 0.05};
constexpr Rgb kFeatureCurve{0.85, 0.15, 0.10};
constexpr Rgb kFoundCurve{0.10, 0.55, 0.20};
constexpr Rgb kNavError{0.45, 0.20, 0.60};

// Levels of the grey isobaths: every multiple of this depth inside the truth TIN.
constexpr double kOtherIsobathStepM = 2.0;

struct Box {
  double x = 0, y = 0, w = 0, h = 0;
};

//! A rectangle of data coordinates.
struct Extent {
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  [[nodiscard]] bool empty() const { return !(x0 <= x1 && y0 <= y1); }
};

//! Font size (device units) for a page: readable on a small page, not huge on a big one.
double fontSize(int w, int h) {
  return std::clamp(std::min(w, h) / 55.0, 9.0, 28.0);
}

//! The panels of a page below its title band.
std::vector<Box> panelBoxes(PlotKind kind, int w, int h) {
  const double font = fontSize(w, h);
  const double top = 2.4 * font;
  const Box page{0, top, static_cast<double>(w), h - top};
  if (kind != PlotKind::All) return {page};
  const double hw = page.w / 2, hh = page.h / 2;
  return {{0, top, hw, hh}, {hw, top, hw, hh}, {0, top + hh, hw, hh}, {hw, top + hh, hw, hh}};
}

//! The data area of a panel: room for a subtitle above, tick labels and the axis label on
//! the left, and tick labels, the axis label and a legend row below.
Box plotArea(const Box& panel, double font) {
  const double left = 5.5 * font, right = 1.5 * font, top = 2.0 * font, bottom = 6.4 * font;
  return {panel.x + left, panel.y + top, std::max(10.0, panel.w - left - right),
          std::max(10.0, panel.h - top - bottom)};
}

//! Fits `e` (east, north in m) into `area` with one scale on both axes, centred.
MapTransform fitMap(const Box& area, const Extent& e) {
  const double dx = std::max(e.x1 - e.x0, 1e-6), dy = std::max(e.y1 - e.y0, 1e-6);
  MapTransform t;
  t.scale = std::min(area.w / dx, area.h / dy);
  t.x0 = area.x + (area.w - t.scale * dx) / 2 - t.scale * e.x0;
  t.y0 = area.y + area.h - (area.h - t.scale * dy) / 2 + t.scale * e.y0;
  return t;
}

//! Pads an extent by 4 % of its larger side on every edge (at least 10 m of span).
Extent padded(Extent e) {
  const double span = std::max({e.x1 - e.x0, e.y1 - e.y0, 10.0});
  const double cx = (e.x0 + e.x1) / 2, cy = (e.y0 + e.y1) / 2;
  const double hx = std::max(e.x1 - e.x0, 10.0) / 2 + 0.04 * span;
  const double hy = std::max(e.y1 - e.y0, 10.0) / 2 + 0.04 * span;
  return {cx - hx, cx + hx, cy - hy, cy + hy};
}

std::optional<mapping::GridSpec> gridOf(const io::RunDirectory& run) {
  if (!run.hasMaps()) return std::nullopt;
  return io::runGrid(run);
}

//! The track panel's extent: both tracks and the run's grid.
Extent trackExtent(const io::RunDirectory& run, const io::CsvTable& track) {
  Extent e;
  const auto& n = track.numbers("north");
  const auto& ea = track.numbers("east");
  const auto& nn = track.numbers("nav_north");
  const auto& ne = track.numbers("nav_east");
  for (std::size_t i = 0; i < track.rows(); ++i) {
    e.add(ea[i], n[i]);
    e.add(ne[i], nn[i]);
  }
  if (const auto g = gridOf(run)) {
    e.add(g->westM, g->southM);
    e.add(g->eastM(), g->northM());
  }
  if (e.empty()) e = {0, 0, 0, 0};
  return padded(e);
}

// ---- Cairo helpers ----

void setColour(cairo_t* cr, const Rgb& c) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

//! Draws `s` with its anchor (ax, ay ∈ {0, 0.5, 1}: left/centre/right, top/middle/bottom) at (x, y).
void text(cairo_t* cr, double x, double y, const std::string& s, double ax, double ay) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double h = fe.ascent;
  cairo_move_to(cr, x - te.x_advance * ax, y + h * (1 - ay) - h * 0.08);
  cairo_show_text(cr, s.c_str());
}

//! Round steps 1, 2, 5 × 10^k giving about `count` intervals over [lo, hi].
double niceStep(double lo, double hi, int count) {
  const double raw = std::max((hi - lo) / count, 1e-9);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

std::string tickLabel(double v, double step) {
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6)
    ++decimals;
  if (std::abs(v) < step * 1e-6) v = 0;
  return formatFixed(v, decimals);
}

struct Axis {
  double lo, hi;
  std::string label;
};

//! The frame of a data box, ticks and labels on the left and bottom edges. `x`, `y` map
//! the data ranges to the box's sides.
void drawAxes(cairo_t* cr, const Box& b, const Axis& x, const Axis& y, double font) {
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_stroke(cr);
  cairo_set_font_size(cr, font * 0.85);
  const double tick = font * 0.4;
  const int xCount = std::max(2, static_cast<int>(b.w / (font * 7)));
  const double xs = niceStep(x.lo, x.hi, xCount);
  for (double v = std::ceil(x.lo / xs - 1e-9) * xs; v <= x.hi + xs * 1e-9; v += xs) {
    const double px = b.x + (v - x.lo) / (x.hi - x.lo) * b.w;
    cairo_move_to(cr, px, b.y + b.h);
    cairo_line_to(cr, px, b.y + b.h + tick);
    cairo_stroke(cr);
    text(cr, px, b.y + b.h + tick * 1.5, tickLabel(v, xs), 0.5, 0);
  }
  const int yCount = std::max(2, static_cast<int>(b.h / (font * 3)));
  const double ys = niceStep(y.lo, y.hi, yCount);
  for (double v = std::ceil(y.lo / ys - 1e-9) * ys; v <= y.hi + ys * 1e-9; v += ys) {
    const double py = b.y + b.h - (v - y.lo) / (y.hi - y.lo) * b.h;
    cairo_move_to(cr, b.x, py);
    cairo_line_to(cr, b.x - tick, py);
    cairo_stroke(cr);
    text(cr, b.x - tick * 1.5, py, tickLabel(v, ys), 1, 0.5);
  }
  cairo_set_font_size(cr, font * 0.9);
  text(cr, b.x + b.w / 2, b.y + b.h + tick * 1.5 + font * 1.2, x.label, 0.5, 0);
  cairo_save(cr);
  cairo_translate(cr, b.x - font * 4.6, b.y + b.h / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, y.label, 0.5, 0.5);
  cairo_restore(cr);
}

struct LegendItem {
  std::string label;
  Rgb colour;
  bool swatch = false;  //!< a filled square instead of a line
};

//! Legend entries from (x, y), left to right, wrapping onto a second row below before `right`.
void drawLegend(cairo_t* cr, double x, double y, double right, const std::vector<LegendItem>& items, double font) {
  cairo_set_font_size(cr, font * 0.85);
  const double left = x;
  for (const auto& it : items) {
    cairo_text_extents_t te;
    cairo_text_extents(cr, it.label.c_str(), &te);
    const double width = font * 2.0 + te.x_advance;
    if (x > left && x + width > right) {
      x = left;
      y += font * 1.3;
    }
    setColour(cr, it.colour);
    if (it.swatch) {
      cairo_rectangle(cr, x, y - font * 0.35, font * 1.2, font * 0.7);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + font * 1.6, y);
      cairo_stroke(cr);
    }
    setColour(cr, kInk);
    text(cr, x + font * 2.0, y, it.label, 0, 0.5);
    x += width + font * 1.2;
  }
}

//! A scale bar of a round length about a fifth of the box's width, its label ending at `right`,
//! on the row whose middle is `y`.
void drawScaleBar(cairo_t* cr, double right, double y, const MapTransform& t, double boxWidthPx, double font) {
  const double target = boxWidthPx / 5 / t.scale;  // metres
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  double len = p;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p <= target) len = m * p;
  }
  const double w = len * t.scale;
  const std::string label = formatDouble(len) + " m";
  cairo_set_font_size(cr, font * 0.85);
  cairo_text_extents_t te;
  cairo_text_extents(cr, label.c_str(), &te);
  const double x = right - te.x_advance - font * 0.5 - w;
  setColour(cr, kInk);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x, y - font * 0.3);
  cairo_line_to(cr, x, y + font * 0.1);
  cairo_line_to(cr, x + w, y + font * 0.1);
  cairo_line_to(cr, x + w, y - font * 0.3);
  cairo_stroke(cr);
  text(cr, x + w + font * 0.5, y, label, 0, 0.5);
}

void subtitle(cairo_t* cr, const Box& area, const std::string& s, double font) {
  setColour(cr, kInk);
  cairo_set_font_size(cr, font);
  text(cr, area.x, area.y - font * 1.6, s, 0, 0);
}

void note(cairo_t* cr, const Box& area, const std::string& s, double font) {
  setColour(cr, kInk);
  cairo_set_font_size(cr, font);
  text(cr, area.x + area.w / 2, area.y + area.h / 2, s, 0.5, 0.5);
}

//! The data box a map transform fills inside `area` for `e`.
Box mapBox(const MapTransform& t, const Extent& e) {
  return {t.px(e.x0), t.py(e.y1), (e.x1 - e.x0) * t.scale, (e.y1 - e.y0) * t.scale};
}

void polyline(cairo_t* cr, const std::vector<double>& xs, const std::vector<double>& ys) {
  bool pen = false;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      pen = false;
      continue;
    }
    if (pen) {
      cairo_line_to(cr, xs[i], ys[i]);
    } else {
      cairo_move_to(cr, xs[i], ys[i]);
      pen = true;
    }
  }
  cairo_stroke(cr);
}

// ---- what the panels draw ----

struct Isobaths {
  double dEast = 0, dNorth = 0;  // TIN local frame → run local frame
  std::optional<double> level;
  std::vector<terrain::Isoline> main, others;
};

void drawIsobaths(cairo_t* cr, const MapTransform& t, const Isobaths& iso) {
  const auto draw = [&](const std::vector<terrain::Isoline>& lines, const Rgb& c, double width) {
    setColour(cr, c);
    cairo_set_line_width(cr, width);
    for (const auto& l : lines) {
      std::vector<double> xs, ys;
      for (const auto& p : l.points) {
        xs.push_back(t.px(p.east + iso.dEast));
        ys.push_back(t.py(p.north + iso.dNorth));
      }
      polyline(cr, xs, ys);
    }
  };
  draw(iso.others, kOtherIsobaths, 0.8);
  draw(iso.main, kIsobath, 1.6);
}

std::vector<LegendItem> isobathLegend(const Isobaths& iso) {
  std::vector<LegendItem> items;
  if (iso.level && !iso.main.empty()) items.push_back({formatDouble(*iso.level) + " m isobath", kIsobath});
  if (!iso.others.empty())
    items.push_back({"isobaths every " + formatDouble(kOtherIsobathStepM) + " m", kOtherIsobaths});
  return items;
}

void trackPanel(cairo_t* cr, const Box& panel, double font, const io::RunDirectory& run, const io::CsvTable& track,
                const Isobaths& iso) {
  const Box area = plotArea(panel, font);
  const Extent e = trackExtent(run, track);
  const MapTransform t = fitMap(area, e);
  const Box b = mapBox(t, e);
  subtitle(cr, b, "true and navigated tracks", font);
  cairo_save(cr);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_clip(cr);
  drawIsobaths(cr, t, iso);
  const auto line = [&](const char* n, const char* ea, const Rgb& c, double width) {
    std::vector<double> xs, ys;
    for (double v : track.numbers(ea)) xs.push_back(t.px(v));
    for (double v : track.numbers(n)) ys.push_back(t.py(v));
    setColour(cr, c);
    cairo_set_line_width(cr, width);
    polyline(cr, xs, ys);
  };
  // The navigated track underneath and wider, so it shows as a red edge where the two agree.
  line("nav_north", "nav_east", kNavTrack, 3.5);
  line("north", "east", kTrueTrack, 2.0);
  cairo_restore(cr);
  drawAxes(cr, b, {e.x0, e.x1, "east (m)"}, {e.y0, e.y1, "north (m)"}, font);
  std::vector<LegendItem> items = {{"true track", kTrueTrack}, {"navigated track", kNavTrack}};
  for (auto& i : isobathLegend(iso)) items.push_back(i);
  drawLegend(cr, b.x, b.y + b.h + font * 4.0, panel.x + panel.w - font, items, font);
  drawScaleBar(cr, b.x + b.w, b.y - font * 1.0, t, b.w, font);
}

void mapsPanel(cairo_t* cr, const Box& panel, double font, const io::RunDirectory& run, const Isobaths& iso) {
  const Box area = plotArea(panel, font);
  if (!run.hasMaps()) {
    subtitle(cr, area, "feature and visitation maps", font);
    note(cr, area, "this run has no maps", font);
    return;
  }
  const io::RunGrid visits = io::runLayerGrid(run, io::RunLayer::Count);
  const io::RunGrid feature = io::runLayerGrid(run, io::RunLayer::Feature);
  const mapping::GridSpec& g = visits.grid;
  Extent raw;
  raw.add(g.westM, g.southM);
  raw.add(g.eastM(), g.northM());
  const Extent e = raw;
  const MapTransform t = fitMap(area, e);
  const Box b = mapBox(t, e);
  subtitle(cr, b, "feature and visitation maps", font);
  cairo_save(cr);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_clip(cr);
  // The true isobath under the cells, so a cell on it stays visible at any scale.
  Isobaths mainOnly = iso;
  mainOnly.others.clear();
  drawIsobaths(cr, t, mainOnly);
  // One path per colour, filled once: adjacent cells join without antialiased seams.
  for (const bool featurePass : {false, true}) {
    for (int r = 0; r < g.rows; ++r) {
      for (int c = 0; c < g.cols; ++c) {
        const auto k = static_cast<std::size_t>(g.index({r, c}));
        const bool isFeature = feature.values[k] > 0;
        if (featurePass ? !isFeature : (isFeature || !(visits.values[k] > 0))) continue;
        const double x0 = t.px(g.westM + c * g.cellM), x1 = t.px(g.westM + (c + 1) * g.cellM);
        const double y0 = t.py(g.southM + (r + 1) * g.cellM), y1 = t.py(g.southM + r * g.cellM);
        cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
      }
    }
    setColour(cr, featurePass ? kFeature : kVisited);
    cairo_fill(cr);
  }
  cairo_restore(cr);
  drawAxes(cr, b, {e.x0, e.x1, "east (m)"}, {e.y0, e.y1, "north (m)"}, font);
  std::vector<LegendItem> items = {{"feature cell", kFeature, true},
                                   {"visited cell (" + formatDouble(g.cellM) + " m)", kVisited, true}};
  for (auto& i : isobathLegend(mainOnly)) items.push_back(i);
  drawLegend(cr, b.x, b.y + b.h + font * 4.0, panel.x + panel.w - font, items, font);
  drawScaleBar(cr, b.x + b.w, b.y - font * 1.0, t, b.w, font);
}

//! A panel of curves over time: x from 0 to tEnd, y from 0 to the curves' maximum.
struct Curve {
  std::vector<double> t, v;
  LegendItem legend;
  bool steps = false;  //!< hold each value until the next time (a count)
  double width = 1.8;
};

void curvePanel(cairo_t* cr, const Box& panel, double font, const std::string& title, const std::string& yLabel,
                double tEnd, const std::vector<Curve>& curves) {
  const Box b = plotArea(panel, font);
  subtitle(cr, b, title, font);
  double yMax = 0;
  for (const auto& c : curves) {
    for (double v : c.v) {
      if (std::isfinite(v)) yMax = std::max(yMax, v);
    }
  }
  yMax = yMax > 0 ? yMax * 1.08 : 1.0;
  const double xMax = tEnd > 0 ? tEnd : 1.0;
  const auto px = [&](double x) { return b.x + x / xMax * b.w; };
  const auto py = [&](double y) { return b.y + b.h - y / yMax * b.h; };
  cairo_save(cr);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_clip(cr);
  for (const auto& c : curves) {
    std::vector<double> xs, ys;
    double last = 0;
    if (c.steps) {
      xs.push_back(px(0));
      ys.push_back(py(0));
    }
    for (std::size_t i = 0; i < c.t.size(); ++i) {
      if (c.steps) {
        xs.push_back(px(c.t[i]));
        ys.push_back(py(last));
      }
      xs.push_back(px(c.t[i]));
      ys.push_back(py(c.v[i]));
      last = c.v[i];
    }
    if (c.steps) {
      xs.push_back(px(xMax));
      ys.push_back(py(last));
    }
    setColour(cr, c.legend.colour);
    cairo_set_line_width(cr, c.width);
    polyline(cr, xs, ys);
  }
  cairo_restore(cr);
  drawAxes(cr, b, {0, xMax, "time since launch (s)"}, {0, yMax, yLabel}, font);
  std::vector<LegendItem> items;
  items.reserve(curves.size());
  for (const auto& c : curves) items.push_back(c.legend);
  drawLegend(cr, b.x, b.y + b.h + font * 4.0, panel.x + panel.w - font, items, font);
}

double endTime(const io::CsvTable& track) {
  double t = 0;
  for (double v : track.numbers("t")) {
    if (std::isfinite(v)) t = std::max(t, v);
  }
  return t;
}

void hitsPanel(cairo_t* cr, const Box& panel, double font, const io::RunDirectory& run, double tEnd, bool required) {
  const std::string title = "feature hits";
  if (!required && !std::filesystem::is_regular_file(run.dir / "hits.csv")) {
    const Box area = plotArea(panel, font);
    subtitle(cr, area, title, font);
    note(cr, area, "this run has no hits.csv", font);
    return;
  }
  const io::CsvTable hits = io::readCsvTable(run.file("hits.csv"), {}, {"t", "feature_cells", "true_cells_found"});
  // Mapped under found and wider: where every mapped cell is a true one, it shows as an edge.
  Curve mapped{hits.numbers("t"), hits.numbers("feature_cells"), {"feature cells mapped", kFeatureCurve}, true, 4.0};
  Curve found{hits.numbers("t"), hits.numbers("true_cells_found"), {"true feature cells found", kFoundCurve}, true};
  for (double t : hits.numbers("t")) tEnd = std::max(tEnd, t);
  curvePanel(cr, panel, font, title, "cells", tEnd, {mapped, found});
}

void navErrorPanel(cairo_t* cr, const Box& panel, double font, const io::CsvTable& track) {
  Curve c{track.numbers("t"), track.numbers("nav_error_m"), {"|true - navigated| (m)", kNavError}, false};
  curvePanel(cr, panel, font, "navigation error", "error (m)", endTime(track), {c});
}

struct SurfaceCloser {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextCloser {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void checkCairo(cairo_status_t status, const std::filesystem::path& path) {
  if (status == CAIRO_STATUS_SUCCESS) return;
  const std::string why = cairo_status_to_string(status);
  if (status == CAIRO_STATUS_WRITE_ERROR || status == CAIRO_STATUS_FILE_NOT_FOUND) {
    throw IoError("cannot write '" + path.string() + "': " + why);
  }
  throw Error("cannot draw '" + path.string() + "': Cairo reports " + why);
}

}  // namespace

PlotKind parsePlotKind(std::string_view name) {
  for (PlotKind k : {PlotKind::Track, PlotKind::Maps, PlotKind::Hits, PlotKind::NavError, PlotKind::All}) {
    if (name == plotKindName(k)) return k;
  }
  throw UsageError("--kind '" + std::string(name) + "' is not a kind of plot; use track, maps, hits, nav-error or all");
}

const char* plotKindName(PlotKind kind) {
  switch (kind) {
    case PlotKind::Track:
      return "track";
    case PlotKind::Maps:
      return "maps";
    case PlotKind::Hits:
      return "hits";
    case PlotKind::NavError:
      return "nav-error";
    case PlotKind::All:
      return "all";
  }
  return "all";
}

ImageFormat imageFormatFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".svg") return ImageFormat::Svg;
  if (ext == ".pdf") return ImageFormat::Pdf;
  throw UsageError("--output '" + path.string() +
                   "' does not end in .png, .svg or .pdf; the format follows the extension");
}

MapTransform trackTransform(const io::RunDirectory& run, const PlotOptions& options) {
  const io::CsvTable track = run.track();
  const Box panel = panelBoxes(options.kind, options.widthPx, options.heightPx).front();
  return fitMap(plotArea(panel, fontSize(options.widthPx, options.heightPx)), trackExtent(run, track));
}

nlohmann::json plotRun(const io::RunDirectory& run, const std::filesystem::path& path, const PlotOptions& options) {
  const ImageFormat format = imageFormatFor(path);
  for (const auto& [what, v] : {std::pair{"--width-px", options.widthPx}, {"--height-px", options.heightPx}}) {
    if (v < kMinSidePx || v > kMaxSidePx) {
      throw UsageError(std::string(what) + " is " + std::to_string(v) + ", but should be from " +
                       std::to_string(kMinSidePx) + " to " + std::to_string(kMaxSidePx));
    }
  }
  // Read everything first, so that a missing file fails before anything is drawn.
  const bool needsTrack = options.kind != PlotKind::Maps && options.kind != PlotKind::Hits;
  std::optional<io::CsvTable> track;
  if (needsTrack) track = run.track();
  if (options.kind == PlotKind::Maps) (void)io::runLayerGrid(run, io::RunLayer::Count);
  if (options.kind == PlotKind::Hits) (void)run.file("hits.csv");

  Isobaths iso;
  iso.level = options.levelM;
  if (!iso.level) iso.level = run.featureLevelM();
  if (options.truth != nullptr) {
    const terrain::Tin& tin = *options.truth;
    if (!tin.frame.crs.empty() && !run.frame.crs.empty() && !tin.frame.crs.equivalentTo(run.frame.crs)) {
      throw CrsError("the truth TIN is in " + tin.frame.crs.name() + ", but the run " + run.dir.string() + " is in " +
                     run.frame.crs.name() + "; give the TIN the run was simulated over");
    }
    iso.dEast = tin.frame.originX - run.frame.originX;
    iso.dNorth = tin.frame.originY - run.frame.originY;
    if (iso.level) iso.main = terrain::isolines(tin, {*iso.level});
    std::vector<double> others = terrain::contourLevels(tin, {}, kOtherIsobathStepM, false);
    others.erase(std::remove_if(others.begin(), others.end(),
                                [&](double l) { return iso.level && std::abs(l - *iso.level) < 1e-9; }),
                 others.end());
    iso.others = terrain::isolines(tin, others);
  }

  // Vector output goes to memory first: the SVG's surface id is fixed below, and the file
  // is then written atomically like every other output.
  std::string bytes;
  const cairo_write_func_t append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const int w = options.widthPx, h = options.heightPx;
  std::unique_ptr<cairo_surface_t, SurfaceCloser> surface;
  switch (format) {
    case ImageFormat::Png:
      surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
      break;
    case ImageFormat::Svg:
      surface.reset(cairo_svg_surface_create_for_stream(append, &bytes, w, h));
      cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
      break;
    case ImageFormat::Pdf:
      surface.reset(cairo_pdf_surface_create_for_stream(append, &bytes, w, h));
      // A fixed date instead of the time of writing, so the same run gives the same bytes.
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, run.missionName.c_str());
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR,
                                     (std::string("afm ") + version()).c_str());
      break;
  }
  checkCairo(cairo_surface_status(surface.get()), path);
  {
    std::unique_ptr<cairo_t, ContextCloser> ctx(cairo_create(surface.get()));
    cairo_t* cr = ctx.get();
    checkCairo(cairo_status(cr), path);
    setColour(cr, kBackground);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    const double font = fontSize(w, h);
    const std::string name = run.missionName.empty() ? run.dir.filename().string() : run.missionName;
    setColour(cr, kInk);
    cairo_set_font_size(cr, font * 1.3);
    text(cr, w / 2.0, font * 0.6, name, 0.5, 0);

    const auto boxes = panelBoxes(options.kind, w, h);
    switch (options.kind) {
      case PlotKind::Track:
        trackPanel(cr, boxes[0], font, run, *track, iso);
        break;
      case PlotKind::Maps:
        mapsPanel(cr, boxes[0], font, run, iso);
        break;
      case PlotKind::Hits:
        hitsPanel(cr, boxes[0], font, run, 0, true);
        break;
      case PlotKind::NavError:
        navErrorPanel(cr, boxes[0], font, *track);
        break;
      case PlotKind::All:
        trackPanel(cr, boxes[0], font, run, *track, iso);
        mapsPanel(cr, boxes[1], font, run, iso);
        hitsPanel(cr, boxes[2], font, run, endTime(*track), false);
        navErrorPanel(cr, boxes[3], font, *track);
        break;
    }
    checkCairo(cairo_status(cr), path);
  }
  if (format == ImageFormat::Png) {
    checkCairo(cairo_surface_write_to_png_stream(surface.get(), append, &bytes), path);
  } else {
    cairo_surface_finish(surface.get());
    checkCairo(cairo_surface_status(surface.get()), path);
  }
  surface.reset();
  if (format == ImageFormat::Svg) {
    // Cairo numbers its surfaces process-wide ("surface226"); the figure's own is always the first.
    const std::string key = "<g id=\"surface";
    if (const auto at = bytes.find(key); at != std::string::npos) {
      const auto end = bytes.find('"', at + key.size());
      if (end != std::string::npos) bytes.replace(at, end - at, key + "1");
    }
  }
  writeFileAtomically(path, bytes);

  nlohmann::json report;
  report["kind"] = plotKindName(options.kind);
  report["format"] = format == ImageFormat::Png ? "png" : format == ImageFormat::Svg ? "svg" : "pdf";
  report["width"] = w;
  report["height"] = h;
  report["level_m"] = iso.level ? nlohmann::json(*iso.level) : nlohmann::json(nullptr);
  report["isobaths"] = {{"main", iso.main.size()}, {"others", iso.others.size()}};
  return report;
}

}  // namespace afm::plot
