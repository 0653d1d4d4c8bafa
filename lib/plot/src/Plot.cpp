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
#include "afm/core/Option.hpp"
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
constexpr Rgb kNavTrack{0.90, 0.15, 0.10};
constexpr Rgb kIsobath{0.0, 0.35, 1.0};
constexpr Rgb kOtherIsobaths{0.78, 0.78, 0.78};
constexpr Rgb kVisited{0.70, 0.83, 0.95};
constexpr Rgb kFeature{0.93, 0.45, 0.05};
constexpr Rgb kFound{0.0, 0.62, 0.45};
constexpr Rgb kMissed{0.80, 0.47, 0.65};
constexpr Rgb kFalse{0.84, 0.30, 0.0};
constexpr Rgb kFeatureCurve{0.85, 0.15, 0.10};
constexpr Rgb kFoundCurve{0.10, 0.55, 0.20};
constexpr Rgb kNavError{0.45, 0.20, 0.60};
constexpr Rgb kBeforeTrack{0.95, 0.62, 0.10};  // the navigated track before correction

// Line widths (device units). The true track is a thin line over a wider, translucent band
// of the navigated one, so both show where they agree and each where they part; the
// isobath in colour is drawn last, thin, over a white casing in the track panel.
constexpr double kTrueTrackWidth = 1.5;
constexpr double kNavTrackWidth = 4.0;
constexpr double kNavTrackAlpha = 0.45;
constexpr double kIsobathWidth = 1.4;
constexpr double kIsobathCasingWidth = 3.4;
constexpr double kMapsCasingWidth = 2.6;  // narrower over the cells, which show beside it
constexpr double kOtherIsobathWidth = 0.8;
// The curves of counts: even widths on whole pixels, so two curves on the same steps show
// only their own colours (the dashes of the one on top and the other between them).
constexpr double kCountCurveWidth = 2.0;
constexpr double kDashPx = 8.0;

// Levels of the grey isobaths: every multiple of this depth inside the truth TIN.
constexpr double kOtherIsobathStepM = 2.0;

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
std::vector<Rect> panelBoxes(PlotKind kind, int w, int h) {
  const double font = fontSize(w, h);
  const double top = 2.4 * font;
  const Rect page{0, top, static_cast<double>(w), h - top};
  if (kind != PlotKind::All) return {page};
  const double hw = page.w / 2, hh = page.h / 2;
  return {{0, top, hw, hh}, {hw, top, hw, hh}, {0, top + hh, hw, hh}, {hw, top + hh, hw, hh}};
}

Rect unite(const Rect& a, const Rect& b) {
  if (a.w <= 0 && a.h <= 0) return b;
  const double x = std::min(a.x, b.x), y = std::min(a.y, b.y);
  return {x, y, std::max(a.right(), b.right()) - x, std::max(a.bottom(), b.bottom()) - y};
}

//! Fits `e` (east, north in m) into `area` with one scale on both axes, centred.
MapTransform fitMap(const Rect& area, const Extent& e) {
  const double dx = std::max(e.x1 - e.x0, 1e-6), dy = std::max(e.y1 - e.y0, 1e-6);
  MapTransform t;
  t.scale = std::min(area.w / dx, area.h / dy);
  t.x0 = area.x + (area.w - t.scale * dx) / 2 - t.scale * e.x0;
  t.y0 = area.y + area.h - (area.h - t.scale * dy) / 2 + t.scale * e.y0;
  return t;
}

//! The data box a map transform fills for `e`.
Rect mapBox(const MapTransform& t, const Extent& e) {
  return {t.px(e.x0), t.py(e.y1), (e.x1 - e.x0) * t.scale, (e.y1 - e.y0) * t.scale};
}

//! Pads an extent by 4 % of its larger side on every edge (at least 10 m of span).
Extent padded(Extent e) {
  const double span = std::max({e.x1 - e.x0, e.y1 - e.y0, 10.0});
  const double cx = (e.x0 + e.x1) / 2, cy = (e.y0 + e.y1) / 2;
  const double hx = std::max(e.x1 - e.x0, 10.0) / 2 + 0.04 * span;
  const double hy = std::max(e.y1 - e.y0, 10.0) / 2 + 0.04 * span;
  return {cx - hx, cx + hx, cy - hy, cy + hy};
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

// ---- Cairo text: the box a string takes, and drawing it there ----

void setColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  if (alpha < 1.0) {
    cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
  } else {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
  }
}

//! The baseline origin of `s` with its anchor (ax, ay ∈ {0, 0.5, 1}: left/centre/right,
//! top/middle/bottom of the ascent) at (x, y), and the box from its ascent to its descent.
struct Placed {
  double x = 0, baseline = 0;
  Rect box;
};
Placed place(cairo_t* cr, double x, double y, const std::string& s, double ax, double ay) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double h = fe.ascent;
  Placed p;
  p.x = x - te.x_advance * ax;
  p.baseline = y + h * (1 - ay) - h * 0.08;
  p.box = {p.x, p.baseline - fe.ascent, te.x_advance, fe.ascent + fe.descent};
  return p;
}

Rect text(cairo_t* cr, double x, double y, const std::string& s, double ax, double ay) {
  const Placed p = place(cr, x, y, s, ax, ay);
  cairo_move_to(cr, p.x, p.baseline);
  cairo_show_text(cr, s.c_str());
  return p.box;
}

// ---- axes ----

struct Axis {
  double lo, hi;
  std::string label;
  bool integers = false;
};

//! Where the ticks, tick labels and axis labels of a frame go.
struct AxesGeometry {
  std::vector<std::pair<Tick, double>> x, y;  //!< tick and its page coordinate
  double tick = 0;                            //!< tick mark length
  double yLabelX = 0;                         //!< centre of the rotated y label
  Rect xBand, yBand;
};

AxesGeometry axesGeometry(cairo_t* cr, const Rect& b, const Axis& x, const Axis& y, double font) {
  AxesGeometry g;
  g.tick = font * 0.4;
  cairo_set_font_size(cr, font * 0.85);
  const int xCount = std::max(2, static_cast<int>(b.w / (font * 7)));
  for (const Tick& t : axisTicks(x.lo, x.hi, xCount, x.integers)) {
    const double px = b.x + (t.value - x.lo) / (x.hi - x.lo) * b.w;
    g.x.emplace_back(t, px);
    g.xBand = unite(g.xBand, place(cr, px, b.bottom() + g.tick * 1.5, t.label, 0.5, 0).box);
  }
  const int yCount = std::max(2, static_cast<int>(b.h / (font * 3)));
  double labelsLeft = b.x - g.tick * 1.5;
  for (const Tick& t : axisTicks(y.lo, y.hi, yCount, y.integers)) {
    const double py = b.bottom() - (t.value - y.lo) / (y.hi - y.lo) * b.h;
    g.y.emplace_back(t, py);
    const Rect r = place(cr, b.x - g.tick * 1.5, py, t.label, 1, 0.5).box;
    g.yBand = unite(g.yBand, r);
    labelsLeft = std::min(labelsLeft, r.x);
  }
  cairo_set_font_size(cr, font * 0.9);
  g.xBand = unite(g.xBand, place(cr, b.x + b.w / 2, b.bottom() + g.tick * 1.5 + font * 1.2, x.label, 0.5, 0).box);
  // The y label turned a quarter left, clear of the widest tick label.
  const Rect yl = place(cr, 0, 0, y.label, 0.5, 0.5).box;
  g.yLabelX = std::min(b.x - font * 4.6, labelsLeft - font * 0.3 - yl.bottom());
  g.yBand = unite(g.yBand, {g.yLabelX + yl.y, b.y + b.h / 2 - yl.w / 2, yl.h, yl.w});
  return g;
}

void drawAxes(cairo_t* cr, const Rect& b, const Axis& x, const Axis& y, double font) {
  const AxesGeometry g = axesGeometry(cr, b, x, y, font);
  setColour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_stroke(cr);
  cairo_set_font_size(cr, font * 0.85);
  for (const auto& [t, px] : g.x) {
    cairo_move_to(cr, px, b.bottom());
    cairo_line_to(cr, px, b.bottom() + g.tick);
    cairo_stroke(cr);
    text(cr, px, b.bottom() + g.tick * 1.5, t.label, 0.5, 0);
  }
  for (const auto& [t, py] : g.y) {
    cairo_move_to(cr, b.x, py);
    cairo_line_to(cr, b.x - g.tick, py);
    cairo_stroke(cr);
    text(cr, b.x - g.tick * 1.5, py, t.label, 1, 0.5);
  }
  cairo_set_font_size(cr, font * 0.9);
  text(cr, b.x + b.w / 2, b.bottom() + g.tick * 1.5 + font * 1.2, x.label, 0.5, 0);
  cairo_save(cr);
  cairo_translate(cr, g.yLabelX, b.y + b.h / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, y.label, 0.5, 0.5);
  cairo_restore(cr);
}

// ---- legends ----

enum class Mark {
  Line,     //!< a solid line
  Dashed,   //!< a dashed line
  Band,     //!< a wide translucent line
  Isobath,  //!< a thin line over a white casing
  Swatch,   //!< a filled square
};

struct LegendItem {
  std::string label;
  Rgb colour;
  Mark mark = Mark::Line;
  double width = 2.0;
};

//! Where the items go: left to right from (x, y), wrapping before `right`.
struct LegendGeometry {
  std::vector<std::pair<double, double>> at;  //!< each item's left end and row middle
  Rect box;
};

LegendGeometry legendGeometry(cairo_t* cr, double x, double y, double right, const std::vector<LegendItem>& items,
                              double font) {
  cairo_set_font_size(cr, font * 0.85);
  LegendGeometry g;
  const double left = x;
  for (const auto& it : items) {
    const Placed label = place(cr, x + font * 2.0, y, it.label, 0, 0.5);
    const double width = font * 2.0 + label.box.w;
    if (x > left && x + width > right) {
      x = left;
      y += font * 1.3;
    }
    g.at.emplace_back(x, y);
    const Placed p = place(cr, x + font * 2.0, y, it.label, 0, 0.5);
    g.box = unite(g.box, {x, std::min(p.box.y, y - font * 0.35), width, std::max(p.box.h, font * 0.7)});
    x += width + font * 1.2;
  }
  return g;
}

void strokeMark(cairo_t* cr, const LegendItem& it, double x0, double x1, double y) {
  const auto line = [&](const Rgb& c, double width, double alpha) {
    setColour(cr, c, alpha);
    cairo_set_line_width(cr, width);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
  };
  switch (it.mark) {
    case Mark::Line:
      line(it.colour, it.width, 1.0);
      break;
    case Mark::Dashed: {
      const double dash[] = {kDashPx * 0.75, kDashPx * 0.75};
      cairo_set_dash(cr, dash, 2, 0);
      line(it.colour, it.width, 1.0);
      cairo_set_dash(cr, nullptr, 0, 0);
      break;
    }
    case Mark::Band:
      line(it.colour, it.width, kNavTrackAlpha);
      break;
    case Mark::Isobath:
      line(kBackground, kIsobathCasingWidth, 1.0);
      line(it.colour, kIsobathWidth, 1.0);
      break;
    case Mark::Swatch:
      break;
  }
}

void drawLegend(cairo_t* cr, const LegendGeometry& g, const std::vector<LegendItem>& items, double font) {
  cairo_set_font_size(cr, font * 0.85);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& it = items[i];
    const auto [x, y] = g.at[i];
    if (it.mark == Mark::Swatch) {
      setColour(cr, it.colour);
      cairo_rectangle(cr, x, y - font * 0.35, font * 1.2, font * 0.7);
      cairo_fill(cr);
    } else {
      strokeMark(cr, it, x, x + font * 1.6, y);
    }
    setColour(cr, kInk);
    text(cr, x + font * 2.0, y, it.label, 0, 0.5);
  }
}

// ---- scale bar ----

struct ScaleBar {
  double x = 0, y = 0, w = 0;  //!< bar's left end, row middle, bar length (px)
  std::string label;
  Rect box;
};

//! A scale bar of a round length about a fifth of the frame's width, its label ending at
//! `right`, on the row whose middle is `y`.
ScaleBar scaleBar(cairo_t* cr, double right, double y, const MapTransform& t, double frameWidthPx, double font) {
  const double target = frameWidthPx / 5 / t.scale;  // metres
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  double len = p;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p <= target) len = m * p;
  }
  ScaleBar s;
  s.w = len * t.scale;
  s.y = y;
  s.label = formatDouble(len) + " m";
  cairo_set_font_size(cr, font * 0.85);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.label.c_str(), &te);
  s.x = right - te.x_advance - font * 0.5 - s.w;
  const Rect label = place(cr, s.x + s.w + font * 0.5, y, s.label, 0, 0.5).box;
  s.box = unite({s.x - 1, y - font * 0.3 - 1, s.w + 2, font * 0.4 + 2}, label);
  return s;
}

void drawScaleBar(cairo_t* cr, const ScaleBar& s, double font) {
  setColour(cr, kInk);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, s.x, s.y - font * 0.3);
  cairo_line_to(cr, s.x, s.y + font * 0.1);
  cairo_line_to(cr, s.x + s.w, s.y + font * 0.1);
  cairo_line_to(cr, s.x + s.w, s.y - font * 0.3);
  cairo_stroke(cr);
  cairo_set_font_size(cr, font * 0.85);
  text(cr, s.x + s.w + font * 0.5, s.y, s.label, 0, 0.5);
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

// ---- what the figure shows, read once ----

struct Isobaths {
  double dEast = 0, dNorth = 0;  // TIN local frame → run local frame
  std::optional<double> level;
  std::vector<terrain::Isoline> main, others;
};

//! What a feature-map cell is, judged against the truth cells when there are any.
enum class CellClass : unsigned char { None, Visited, Feature, Found, Missed, False };

struct Curve {
  std::vector<double> t, v;
  LegendItem legend;
  bool steps = false;  //!< hold each value until the next time (a count), on whole pixels
};

struct Figure {
  std::optional<io::CsvTable> track;
  Isobaths iso;
  std::optional<mapping::GridSpec> grid;  //!< the run's maps, when the page shows them
  std::vector<CellClass> cells;
  bool judged = false;  //!< cells judged against truth cells
  std::size_t found = 0, missed = 0, falseCells = 0;
  std::optional<io::CsvTable> hits;
  double tEnd = 0;
  std::optional<io::CsvTable> before;  //!< correction: the track of the run it was corrected from
  bool noTruth = false;                //!< a run imported from a vehicle log: no true track
};

void addIsobath(cairo_t* cr, const MapTransform& t, const Isobaths& iso, const std::vector<terrain::Isoline>& lines,
                const Rgb& c, double width) {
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
}

std::vector<LegendItem> isobathLegend(const Isobaths& iso, bool others) {
  std::vector<LegendItem> items;
  if (iso.level && !iso.main.empty())
    items.push_back({formatDouble(*iso.level) + " m isobath", kIsobath, Mark::Isobath, kIsobathWidth});
  if (others && !iso.others.empty())
    items.push_back(
        {"isobaths every " + formatDouble(kOtherIsobathStepM) + " m", kOtherIsobaths, Mark::Line, kOtherIsobathWidth});
  return items;
}

//! The track panel's extent: both tracks and the run's grid.
Extent trackExtent(const Figure& fig) {
  Extent e;
  const io::CsvTable& track = *fig.track;
  const auto& n = track.numbers("north");
  const auto& ea = track.numbers("east");
  const auto& nn = track.numbers("nav_north");
  const auto& ne = track.numbers("nav_east");
  for (std::size_t i = 0; i < track.rows(); ++i) {
    e.add(ea[i], n[i]);
    e.add(ne[i], nn[i]);
  }
  if (fig.before) {
    const auto& bn = fig.before->numbers("nav_north");
    const auto& be = fig.before->numbers("nav_east");
    for (std::size_t i = 0; i < fig.before->rows(); ++i) e.add(be[i], bn[i]);
  }
  if (fig.grid) {
    e.add(fig.grid->westM, fig.grid->southM);
    e.add(fig.grid->eastM(), fig.grid->northM());
  }
  if (e.empty()) e = {0, 0, 0, 0};
  return padded(e);
}

double endTime(const io::CsvTable& track) {
  double t = 0;
  for (double v : track.numbers("t")) {
    if (std::isfinite(v)) t = std::max(t, v);
  }
  return t;
}

//! One panel's content, before it is laid out.
struct PanelSpec {
  PlotKind kind = PlotKind::Track;
  std::string title;
  std::string note;  //!< non-empty: the panel has nothing to draw but this
  bool isMap = false;
  Extent extent;  //!< map panels
  Axis x{0, 1, ""}, y{0, 1, ""};
  std::vector<Curve> curves;
  std::vector<LegendItem> legend;
};

PanelSpec trackSpec(const Figure& fig) {
  PanelSpec s;
  s.kind = PlotKind::Track;
  s.title = fig.noTruth ? "navigated track (imported log: no truth)" : "true and navigated tracks";
  s.isMap = true;
  s.extent = trackExtent(fig);
  if (!fig.noTruth) s.legend.push_back({"true track", kTrueTrack, Mark::Line, kTrueTrackWidth});
  s.legend.push_back({"navigated track", kNavTrack, Mark::Band, kNavTrackWidth});
  for (auto& i : isobathLegend(fig.iso, true)) s.legend.push_back(i);
  return s;
}

PanelSpec correctionSpec(const Figure& fig) {
  PanelSpec s;
  s.kind = PlotKind::Correction;
  s.title = "navigated track before and after correction";
  s.isMap = true;
  s.extent = trackExtent(fig);
  if (!fig.noTruth) s.legend.push_back({"true track", kTrueTrack, Mark::Line, kTrueTrackWidth});
  s.legend.push_back({"navigated, before correction", kBeforeTrack, Mark::Band, kNavTrackWidth});
  s.legend.push_back({"navigated, corrected", kNavTrack, Mark::Band, kNavTrackWidth});
  for (auto& i : isobathLegend(fig.iso, true)) s.legend.push_back(i);
  return s;
}

PanelSpec mapsSpec(const Figure& fig) {
  PanelSpec s;
  s.kind = PlotKind::Maps;
  s.title = "feature and visitation maps";
  if (!fig.grid) {
    s.note = "this run has no maps";
    return s;
  }
  s.isMap = true;
  const mapping::GridSpec& g = *fig.grid;
  s.extent.add(g.westM, g.southM);
  s.extent.add(g.eastM(), g.northM());
  if (fig.judged) {
    s.legend = {{"found (" + std::to_string(fig.found) + ")", kFound, Mark::Swatch},
                {"missed (" + std::to_string(fig.missed) + ")", kMissed, Mark::Swatch},
                {"false (" + std::to_string(fig.falseCells) + ")", kFalse, Mark::Swatch}};
  } else {
    s.legend = {{"feature cell", kFeature, Mark::Swatch}};
  }
  s.legend.push_back({"visited cell (" + formatDouble(g.cellM) + " m)", kVisited, Mark::Swatch});
  for (auto& i : isobathLegend(fig.iso, false)) s.legend.push_back(i);
  return s;
}

void finishCurveSpec(PanelSpec& s, double tEnd) {
  double yMax = 0;
  for (const auto& c : s.curves) {
    for (double v : c.v) {
      if (std::isfinite(v)) yMax = std::max(yMax, v);
    }
  }
  s.x = {0, tEnd > 0 ? tEnd : 1.0, "time since launch (s)"};
  s.y.lo = 0;
  s.y.hi = yMax > 0 ? yMax * 1.08 : 1.0;
  for (const auto& c : s.curves) s.legend.push_back(c.legend);
}

PanelSpec hitsSpec(const Figure& fig) {
  PanelSpec s;
  s.kind = PlotKind::Hits;
  s.title = "feature hits";
  if (!fig.hits) {
    s.note = "this run has no hits.csv";
    return s;
  }
  const io::CsvTable& hits = *fig.hits;
  // Both on whole pixels at the same width; found dashed on top, so where every mapped cell
  // is a true one the curve alternates the two colours.
  s.curves.push_back({hits.numbers("t"),
                      hits.numbers("feature_cells"),
                      {"feature cells mapped", kFeatureCurve, Mark::Line, kCountCurveWidth},
                      true});
  if (!fig.noTruth) {
    s.curves.push_back({hits.numbers("t"),
                        hits.numbers("true_cells_found"),
                        {"true feature cells found", kFoundCurve, Mark::Dashed, kCountCurveWidth},
                        true});
  }
  double tEnd = fig.tEnd;
  for (double t : hits.numbers("t")) tEnd = std::max(tEnd, t);
  finishCurveSpec(s, tEnd);
  s.y.label = "cells";
  s.y.integers = true;
  return s;
}

PanelSpec navErrorSpec(const Figure& fig) {
  PanelSpec s;
  s.kind = PlotKind::NavError;
  s.title = "navigation error";
  if (fig.noTruth) {
    s.note = "an imported log has no truth, so no navigation error";
    return s;
  }
  const io::CsvTable& track = *fig.track;
  s.curves.push_back(
      {track.numbers("t"), track.numbers("nav_error_m"), {"|true - navigated| (m)", kNavError, Mark::Line, 1.8}});
  finishCurveSpec(s, endTime(track));
  s.y.label = "error (m)";
  return s;
}

std::vector<PanelSpec> panelSpecs(PlotKind kind, const Figure& fig) {
  switch (kind) {
    case PlotKind::Track:
      return {trackSpec(fig)};
    case PlotKind::Maps:
      return {mapsSpec(fig)};
    case PlotKind::Hits:
      return {hitsSpec(fig)};
    case PlotKind::NavError:
      return {navErrorSpec(fig)};
    case PlotKind::Correction:
      return {correctionSpec(fig)};
    case PlotKind::All:
      break;
  }
  return {trackSpec(fig), mapsSpec(fig), hitsSpec(fig), navErrorSpec(fig)};
}

// ---- layout ----

constexpr double kLeftMargin = 5.5;   // fonts: tick labels and the axis label
constexpr double kRightMargin = 1.0;  // fonts
constexpr double kLegendRow = 1.3;    // fonts between legend rows
constexpr double kLegendTop = 4.0;    // fonts from the frame's bottom to the first legend row's middle

struct Laid {
  PanelLayout layout;
  LegendGeometry legend;
  std::optional<ScaleBar> bar;
};

//! Lays out one panel: the legend's rows first (they wrap to the panel's width), then the
//! frame in what is left, its axes, and the title and the scale bar in the row above the
//! frame and its top tick label. When the title and the scale bar would meet, the scale bar
//! gets a row of its own under the title; when the tick labels would leave the panel, the
//! frame is narrowed. Each change fits the frame again.
Laid layoutPanel(cairo_t* cr, const Rect& panel, const PanelSpec& spec, double font) {
  Laid out;
  PanelLayout& pl = out.layout;
  pl.kind = spec.kind;
  pl.panel = panel;
  const double areaX = panel.x + kLeftMargin * font;
  const double legendRight = panel.right() - kRightMargin * font;
  const LegendGeometry probe = legendGeometry(cr, areaX, 0, legendRight, spec.legend, font);
  const int rows =
      probe.at.empty() ? 0 : static_cast<int>(std::lround(probe.at.back().second / (kLegendRow * font))) + 1;
  const double bottom = rows == 0 ? 3.2 * font : (kLegendTop + (rows - 1) * kLegendRow + 0.8) * font;
  const Axis xAxis = spec.isMap ? Axis{spec.extent.x0, spec.extent.x1, "east (m)"} : spec.x;
  const Axis yAxis = spec.isMap ? Axis{spec.extent.y0, spec.extent.y1, "north (m)"} : spec.y;
  double left = kLeftMargin * font, right = kRightMargin * font;
  int headerRows = 1;
  for (int pass = 0; pass < 8; ++pass) {
    const double top = headerRows == 1 ? 2.4 * font : 3.8 * font;
    const Rect area{panel.x + left, panel.y + top, std::max(10.0, panel.w - left - right),
                    std::max(10.0, panel.h - top - bottom)};
    pl.frame = area;
    if (spec.isMap) {
      pl.map = fitMap(area, spec.extent);
      pl.frame = mapBox(*pl.map, spec.extent);
    }
    double rowBottom = pl.frame.y - 0.15 * font;
    if (spec.note.empty()) {
      const AxesGeometry g = axesGeometry(cr, pl.frame, xAxis, yAxis, font);
      pl.xAxis = g.xBand;
      pl.yAxis = g.yBand;
      rowBottom = std::min(pl.frame.y, g.yBand.y) - 0.15 * font;
    }
    // A text box put so that its bottom is at `y`.
    const auto above = [](Rect box, double y) {
      box.y += y - box.bottom();
      return box;
    };
    cairo_set_font_size(cr, font);
    const Rect title = place(cr, areaX, 0, spec.title, 0, 0).box;
    pl.title = above(title, rowBottom);
    if (spec.isMap) {
      ScaleBar bar = scaleBar(cr, pl.frame.right(), 0, *pl.map, pl.frame.w, font);
      const double dy = rowBottom - bar.box.bottom();
      bar.y += dy;
      bar.box.y += dy;
      out.bar = bar;
      pl.scaleBar = bar.box;
      const bool meet = bar.box.overlaps({pl.title.x, pl.title.y, pl.title.w + font, pl.title.h});
      if (headerRows == 1 && meet) {
        headerRows = 2;
        continue;
      }
      if (headerRows == 2) pl.title = above(title, bar.box.y - 0.2 * font);
    }
    if (spec.note.empty()) {
      const double overRight = pl.xAxis.right() - (panel.right() - 0.2 * font);
      const double overLeft = (panel.x + 0.2 * font) - std::min(pl.yAxis.x, pl.xAxis.x);
      if (overRight > 0.25 || overLeft > 0.25) {
        right += std::max(0.0, overRight) + 1;
        left += std::max(0.0, overLeft) + 1;
        continue;
      }
    }
    break;
  }
  out.legend = legendGeometry(cr, areaX, pl.frame.bottom() + kLegendTop * font, legendRight, spec.legend, font);
  pl.legend = out.legend.box;
  return out;
}

struct SurfaceCloser {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextCloser {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

void selectFont(cairo_t* cr) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

std::string pageTitle(const io::RunDirectory& run) {
  return run.missionName.empty() ? run.dir.filename().string() : run.missionName;
}

struct Page {
  PageLayout layout;
  std::vector<PanelSpec> specs;
  std::vector<Laid> laid;
};

Page layoutPage(cairo_t* cr, const io::RunDirectory& run, const Figure& fig, const PlotOptions& o) {
  Page p;
  const double font = fontSize(o.widthPx, o.heightPx);
  cairo_set_font_size(cr, font * 1.3);
  p.layout.title = place(cr, o.widthPx / 2.0, font * 0.6, pageTitle(run), 0.5, 0).box;
  p.specs = panelSpecs(o.kind, fig);
  const auto boxes = panelBoxes(o.kind, o.widthPx, o.heightPx);
  for (std::size_t i = 0; i < p.specs.size(); ++i) {
    p.laid.push_back(layoutPanel(cr, boxes[i], p.specs[i], font));
    p.layout.panels.push_back(p.laid.back().layout);
  }
  return p;
}

// ---- drawing the panels ----

void title(cairo_t* cr, const PanelLayout& pl, const PanelSpec& s, double font) {
  setColour(cr, kInk);
  cairo_set_font_size(cr, font);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_move_to(cr, pl.title.x, pl.title.y + fe.ascent);
  cairo_show_text(cr, s.title.c_str());
}

void clipTo(cairo_t* cr, const Rect& b) {
  cairo_save(cr);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_clip(cr);
}

void drawTrack(cairo_t* cr, const Laid& laid, const Figure& fig) {
  const MapTransform& t = *laid.layout.map;
  const io::CsvTable& track = *fig.track;
  clipTo(cr, laid.layout.frame);
  addIsobath(cr, t, fig.iso, fig.iso.others, kOtherIsobaths, kOtherIsobathWidth);
  const auto line = [&](const char* n, const char* ea, const Rgb& c, double width, double alpha,
                        const io::CsvTable* from = nullptr) {
    const io::CsvTable& tab = from != nullptr ? *from : track;
    std::vector<double> xs, ys;
    for (double v : tab.numbers(ea)) xs.push_back(t.px(v));
    for (double v : tab.numbers(n)) ys.push_back(t.py(v));
    setColour(cr, c, alpha);
    cairo_set_line_width(cr, width);
    polyline(cr, xs, ys);  // one stroke: where the path crosses itself the band is no darker
  };
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);  // the launch point is on the line, not at its edge
  if (fig.before) line("nav_north", "nav_east", kBeforeTrack, kNavTrackWidth, kNavTrackAlpha, &*fig.before);
  line("nav_north", "nav_east", kNavTrack, kNavTrackWidth, kNavTrackAlpha);
  if (!fig.noTruth) line("north", "east", kTrueTrack, kTrueTrackWidth, 1.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  addIsobath(cr, t, fig.iso, fig.iso.main, kBackground, kIsobathCasingWidth);
  addIsobath(cr, t, fig.iso, fig.iso.main, kIsobath, kIsobathWidth);
  cairo_restore(cr);
}

void drawMaps(cairo_t* cr, const Laid& laid, const Figure& fig, double font) {
  const MapTransform& t = *laid.layout.map;
  const mapping::GridSpec& g = *fig.grid;
  clipTo(cr, laid.layout.frame);
  // Feature cells are drawn at least this big, centred on their cell, so a lone one shows;
  // mapped ones (found, false, feature) get an ink outline around them.
  const double minPx = std::max(3.0, 0.35 * font);
  const auto fill = [&](CellClass which, const Rgb& colour, double grow) {
    bool any = false;
    for (int r = 0; r < g.rows; ++r) {
      for (int c = 0; c < g.cols; ++c) {
        if (fig.cells[static_cast<std::size_t>(g.index({r, c}))] != which) continue;
        double x0 = t.px(g.westM + c * g.cellM), x1 = t.px(g.westM + (c + 1) * g.cellM);
        double y0 = t.py(g.southM + (r + 1) * g.cellM), y1 = t.py(g.southM + r * g.cellM);
        if (which != CellClass::Visited && x1 - x0 < minPx) {
          const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
          x0 = cx - minPx / 2;
          x1 = cx + minPx / 2;
          y0 = cy - minPx / 2;
          y1 = cy + minPx / 2;
        }
        cairo_rectangle(cr, x0 - grow, y0 - grow, x1 - x0 + 2 * grow, y1 - y0 + 2 * grow);
        any = true;
      }
    }
    if (!any) return;
    setColour(cr, colour);
    cairo_fill(cr);  // one path per colour, filled once: adjacent cells join without seams
  };
  fill(CellClass::Visited, kVisited, 0);
  // The most numerous kind first and the rarest last, so that where enlarged cells overlap
  // the few (a lone false cell among many found ones, two found among many missed) show.
  std::vector<std::pair<std::size_t, CellClass>> order;
  if (fig.judged) {
    order = {{fig.found, CellClass::Found}, {fig.missed, CellClass::Missed}, {fig.falseCells, CellClass::False}};
  } else {
    order = {{0, CellClass::Feature}};
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [count, which] : order) {
    const Rgb colour = which == CellClass::Missed  ? kMissed
                       : which == CellClass::False ? kFalse
                       : which == CellClass::Found ? kFound
                                                   : kFeature;
    if (which != CellClass::Missed) fill(which, kInk, 1.0);
    fill(which, colour, 0);
  }
  // The true isobath last and thin, over the cells, on a narrow white casing.
  addIsobath(cr, t, fig.iso, fig.iso.main, kBackground, kMapsCasingWidth);
  addIsobath(cr, t, fig.iso, fig.iso.main, kIsobath, kIsobathWidth);
  cairo_restore(cr);
}

void drawCurves(cairo_t* cr, const PanelLayout& pl, const PanelSpec& s) {
  const Rect& b = pl.frame;
  const auto px = [&](double x) { return b.x + (x - s.x.lo) / (s.x.hi - s.x.lo) * b.w; };
  const auto py = [&](double y) { return b.bottom() - (y - s.y.lo) / (s.y.hi - s.y.lo) * b.h; };
  clipTo(cr, b);
  for (const auto& c : s.curves) {
    std::vector<double> xs, ys;
    double last = 0;
    const auto add = [&](double x, double y) {
      xs.push_back(c.steps ? std::round(px(x)) : px(x));
      ys.push_back(c.steps ? std::round(py(y)) : py(y));
    };
    if (c.steps) add(0, 0);
    for (std::size_t i = 0; i < c.t.size(); ++i) {
      if (c.steps) add(c.t[i], last);
      add(c.t[i], c.v[i]);
      last = c.v[i];
    }
    if (c.steps) add(s.x.hi, last);
    setColour(cr, c.legend.colour);
    cairo_set_line_width(cr, c.legend.width);
    if (c.legend.mark == Mark::Dashed) {
      const double dash[] = {kDashPx, kDashPx};
      cairo_set_dash(cr, dash, 2, 0);
    }
    polyline(cr, xs, ys);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  cairo_restore(cr);
}

void drawPanel(cairo_t* cr, const Laid& laid, const PanelSpec& s, const Figure& fig, double font) {
  const PanelLayout& pl = laid.layout;
  title(cr, pl, s, font);
  if (!s.note.empty()) {
    setColour(cr, kInk);
    cairo_set_font_size(cr, font);
    text(cr, pl.frame.x + pl.frame.w / 2, pl.frame.y + pl.frame.h / 2, s.note, 0.5, 0.5);
    return;
  }
  switch (s.kind) {
    case PlotKind::Track:
    case PlotKind::Correction:
      drawTrack(cr, laid, fig);
      break;
    case PlotKind::Maps:
      drawMaps(cr, laid, fig, font);
      break;
    default:
      drawCurves(cr, pl, s);
      break;
  }
  if (s.isMap) {
    drawAxes(cr, pl.frame, {s.extent.x0, s.extent.x1, "east (m)"}, {s.extent.y0, s.extent.y1, "north (m)"}, font);
    drawScaleBar(cr, *laid.bar, font);
  } else {
    drawAxes(cr, pl.frame, s.x, s.y, font);
  }
  drawLegend(cr, laid.legend, s.legend, font);
}

void checkCairo(cairo_status_t status, const std::filesystem::path& path) {
  if (status == CAIRO_STATUS_SUCCESS) return;
  const std::string why = cairo_status_to_string(status);
  if (status == CAIRO_STATUS_WRITE_ERROR || status == CAIRO_STATUS_FILE_NOT_FOUND) {
    throw IoError("cannot write '" + path.string() + "': " + why);
  }
  throw Error("cannot draw '" + path.string() + "': Cairo reports " + why);
}

void checkSize(const PlotOptions& options) {
  for (const auto& [what, v] :
       {std::pair{option("width_px"), options.widthPx}, {option("height_px"), options.heightPx}}) {
    if (v < kMinSidePx || v > kMaxSidePx) {
      throw UsageError(std::string(what) + " is " + std::to_string(v) + ", but should be from " +
                       std::to_string(kMinSidePx) + " to " + std::to_string(kMaxSidePx));
    }
  }
}

//! Reads everything the kind needs first, so that a missing file fails before anything is drawn.
Figure loadFigure(const io::RunDirectory& run, const PlotOptions& options) {
  Figure fig;
  const PlotKind kind = options.kind;
  fig.noTruth = run.isImportedLog();
  if (fig.noTruth && kind == PlotKind::NavError) {
    throw UsageError("the run " + run.dir.string() +
                     " was imported from a vehicle log (afm import-log) and has no truth, so it has no "
                     "navigation error to draw; use " +
                     option("kind") + " track, maps or hits");
  }
  if (kind != PlotKind::Maps && kind != PlotKind::Hits) {
    fig.track = run.track();
    fig.tEnd = endTime(*fig.track);
  }
  if (kind == PlotKind::Correction) {
    const auto& m = run.summary.contains("metrics") ? run.summary["metrics"] : nlohmann::json();
    if (!m.is_object() || !m.contains("navigation_correction") || !m["navigation_correction"].is_object() ||
        !m["navigation_correction"].contains("from") || !m["navigation_correction"]["from"].is_string()) {
      throw UsageError("the run directory " + run.dir.string() +
                       " was not written by afm correct-nav (summary.json has no metrics.navigation_correction), so " +
                       option("kind") + " correction cannot be drawn; use " + option("kind") + " track");
    }
    const std::string from = m["navigation_correction"]["from"].get<std::string>();
    if (!std::filesystem::is_directory(from)) {
      throw IoError("the run directory " + run.dir.string() + " was corrected from '" + from +
                    "', which is not a directory here; run afm plot where that path leads to the run");
    }
    fig.before = io::openRunDirectory(from).track();
  }
  if (run.hasMaps() && kind != PlotKind::Hits && kind != PlotKind::NavError) fig.grid = io::runGrid(run);
  if (kind == PlotKind::Maps || (kind == PlotKind::All && fig.grid)) {
    const io::RunGrid visits = io::runLayerGrid(run, io::RunLayer::Count);  // IoError for a run without maps
    const io::RunGrid feature = io::runLayerGrid(run, io::RunLayer::Feature);
    fig.grid = visits.grid;
    const std::size_t n = visits.values.size();
    const auto& truth = options.truthCells;
    fig.judged = !truth.empty();
    if (fig.judged && truth.size() != n) {
      throw UsageError("the truth cells given for " + run.dir.string() + " number " + std::to_string(truth.size()) +
                       ", but its grid has " + std::to_string(n) + " cells; judge the truth on the run's own grid");
    }
    fig.cells.assign(n, CellClass::None);
    for (std::size_t k = 0; k < n; ++k) {
      const bool isFeature = feature.values[k] > 0;
      const bool isTrue = fig.judged && truth[k] != 0;
      CellClass& c = fig.cells[k];
      if (visits.values[k] > 0) c = CellClass::Visited;
      if (!fig.judged) {
        if (isFeature) c = CellClass::Feature;
      } else if (isFeature && isTrue) {
        c = CellClass::Found;
        ++fig.found;
      } else if (isFeature) {
        c = CellClass::False;
        ++fig.falseCells;
      } else if (isTrue) {
        c = CellClass::Missed;
        ++fig.missed;
      }
    }
  }
  const bool hitsThere = std::filesystem::is_regular_file(run.dir / "hits.csv");
  if (kind == PlotKind::Hits || (kind == PlotKind::All && hitsThere)) {
    fig.hits = io::readCsvTable(run.file("hits.csv"), {}, {"t", "feature_cells", "true_cells_found"});
  }

  Isobaths& iso = fig.iso;
  iso.level = isobathLevel(run, options);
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
  return fig;
}

}  // namespace

std::vector<Tick> axisTicks(double lo, double hi, int count, bool integers) {
  std::vector<Tick> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  double step = niceStep(lo, hi, std::max(1, count));
  if (integers) step = std::max(step, 1.0);
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) {
    ticks.push_back({k * step, tickLabel(k * step, step)});
  }
  return ticks;
}

std::optional<double> isobathLevel(const io::RunDirectory& run, const PlotOptions& options) {
  if (options.levelM) return options.levelM;
  return run.featureLevelM();
}

PlotKind parsePlotKind(std::string_view name) {
  for (PlotKind k :
       {PlotKind::Track, PlotKind::Maps, PlotKind::Hits, PlotKind::NavError, PlotKind::Correction, PlotKind::All}) {
    if (name == plotKindName(k)) return k;
  }
  throw UsageError(option("kind") + " '" + std::string(name) +
                   "' is not a kind of plot; use track, maps, hits, nav-error, correction or all");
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
    case PlotKind::Correction:
      return "correction";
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
  throw UsageError(option("output") + " '" + path.string() +
                   "' does not end in .png, .svg or .pdf; the format follows the extension");
}

namespace {

//! The page's layout measured on a scratch image surface with the figure's font.
Page measurePage(const io::RunDirectory& run, const Figure& fig, const PlotOptions& options) {
  std::unique_ptr<cairo_surface_t, SurfaceCloser> surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
  std::unique_ptr<cairo_t, ContextCloser> ctx(cairo_create(surface.get()));
  checkCairo(cairo_status(ctx.get()), run.dir);
  selectFont(ctx.get());
  return layoutPage(ctx.get(), run, fig, options);
}

}  // namespace

PageLayout pageLayout(const io::RunDirectory& run, const PlotOptions& options) {
  checkSize(options);
  const Figure fig = loadFigure(run, options);
  return measurePage(run, fig, options).layout;
}

MapTransform trackTransform(const io::RunDirectory& run, const PlotOptions& options) {
  if (options.kind != PlotKind::Track && options.kind != PlotKind::Correction && options.kind != PlotKind::All) {
    throw UsageError(std::string("a '") + plotKindName(options.kind) + "' plot has no track panel");
  }
  for (const PanelLayout& p : pageLayout(run, options).panels) {
    if ((p.kind == PlotKind::Track || p.kind == PlotKind::Correction) && p.map) return *p.map;
  }
  throw Error("the track panel of " + run.dir.string() + " has no map");
}

nlohmann::json plotRun(const io::RunDirectory& run, const std::filesystem::path& path, const PlotOptions& options) {
  const ImageFormat format = imageFormatFor(path);
  checkSize(options);
  const Figure fig = loadFigure(run, options);
  const Isobaths& iso = fig.iso;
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
    selectFont(cr);
    const double font = fontSize(w, h);
    // Laid out on the surface it is drawn on, so every text box is measured as it is drawn.
    const Page page = layoutPage(cr, run, fig, options);
    setColour(cr, kInk);
    cairo_set_font_size(cr, font * 1.3);
    text(cr, w / 2.0, font * 0.6, pageTitle(run), 0.5, 0);
    for (std::size_t i = 0; i < page.specs.size(); ++i) drawPanel(cr, page.laid[i], page.specs[i], fig, font);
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
  if (fig.judged) report["cells"] = {{"found", fig.found}, {"missed", fig.missed}, {"false", fig.falseCells}};
  return report;
}

}  // namespace afm::plot
