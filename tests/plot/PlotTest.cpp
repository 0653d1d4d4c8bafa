// afm plot on a hand-made run: a straight true track and a navigated one 10 m north of it.
// The PNG is read back with Cairo: its size, the track colours where trackTransform()
// puts the tracks, white where nothing is drawn; same bytes on a rerun; SVG and PDF magic.
// On hand-made maps and hits: the found, missed and false cells' colours where the layout
// puts the cells, the isobath over the track and the cells, the hit curves' colours where
// they coincide, whole-number ticks, and the layout's boxes on tall and wide sites.
#include "afm/plot/Plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::plot {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
// True track: north = t/2, east = t from t = 0 to 200 s; navigated: 10 m further north.
constexpr double kNavOffsetN = 10.0;
io::RunDirectory straightRun(const test::ScratchDir& dir, const std::string& crsWkt = "") {
  nlohmann::json summary = {
      {"mission", {{"name", "straight line"}}},
      {"frame", {{"crs", ""}, {"crs_wkt", crsWkt}, {"origin", {{"x", 500000.0}, {"y", 4700000.0}}}}}};
  test::writeFile(dir / "summary.json", summary.dump());
  std::string track = "t,north,east,depth,heading_deg,nav_north,nav_east,nav_error_m,altitude_m,bottom_depth_m,state\n";
  for (int t = 0; t <= 200; ++t) {
    const double n = t / 2.0, e = t;
    track += std::to_string(t) + "," + std::to_string(n) + "," + std::to_string(e) + ",1.5,63.4," +
             std::to_string(n + kNavOffsetN) + "," + std::to_string(e) + ",10,5,6.5,waypoint\n";
  }
  test::writeFile(dir / "track.csv", track);
  return io::openRunDirectory(dir.path());
}

struct Pixel {
  int r, g, b;
};

class Png {
 public:
  explicit Png(const std::filesystem::path& p) : s_(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(s_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  [[nodiscard]] bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(s_); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(s_); }
  [[nodiscard]] Pixel at(double x, double y) const {
    cairo_surface_flush(s_);
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    const unsigned char* row = cairo_image_surface_get_data(s_) + j * cairo_image_surface_get_stride(s_);
    std::uint32_t v = 0;
    std::memcpy(&v, row + 4 * i, 4);
    return {static_cast<int>((v >> 16) & 0xff), static_cast<int>((v >> 8) & 0xff), static_cast<int>(v & 0xff)};
  }

 private:
  cairo_surface_t* s_;
};

TEST(Plot, TrackPngHasTheAskedSizeAndTheTracksWhereTheTransformPutsThem) {
  test::ScratchDir dir;
  const auto run = straightRun(dir);
  PlotOptions o;
  o.kind = PlotKind::Track;
  o.widthPx = 640;
  o.heightPx = 480;
  const auto out = dir / "track.png";
  const auto report = plotRun(run, out, o);
  EXPECT_EQ(report["kind"], "track");
  EXPECT_EQ(report["format"], "png");
  Png png(out);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 640);
  EXPECT_EQ(png.height(), 480);
  const MapTransform t = trackTransform(run, o);
  EXPECT_GT(t.scale, 0.5);  // 200 m across most of 640 px
  for (double tt = 20; tt <= 180; tt += 20) {
    // On the true track: black (drawn on top of the wider navigated track).
    const Pixel p = png.at(t.px(tt), t.py(tt / 2));
    EXPECT_LT(p.r, 90) << tt;
    EXPECT_LT(p.g, 90) << tt;
    EXPECT_LT(p.b, 90) << tt;
    // On the navigated track, 10 m north: its translucent red band, lighter than the true
    // track and clearly red, so the two never read as one dark line.
    const Pixel q = png.at(t.px(tt), t.py(tt / 2 + kNavOffsetN));
    EXPECT_GT(q.r, 220) << tt;
    EXPECT_LT(q.g, q.r - 60) << tt;
    EXPECT_LT(q.b, q.r - 60) << tt;
    EXPECT_GT(q.g, 100) << tt;
    // 30 m south of the true track, inside the map from t = 60 s on: nothing drawn, white.
    if (tt >= 60) {
      const Pixel w = png.at(t.px(tt), t.py(tt / 2 - 30));
      EXPECT_EQ(w.r + w.g + w.b, 3 * 255) << tt;
    }
  }
}

TEST(Plot, SameRunGivesTheSameBytesInEveryFormat) {
  test::ScratchDir dir;
  const auto run = straightRun(dir);
  PlotOptions o;
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    const auto a = dir / (std::string("a") + ext);
    const auto b = dir / (std::string("b") + ext);
    (void)plotRun(run, a, o);
    (void)plotRun(run, b, o);
    const std::string sa = slurp(a);
    EXPECT_EQ(sa, slurp(b)) << ext;
    const std::string magic = std::string(ext) == ".png"   ? std::string("\x89PNG\r\n\x1a\n")
                              : std::string(ext) == ".svg" ? std::string("<?xml")
                                                           : std::string("%PDF-");
    EXPECT_EQ(sa.substr(0, magic.size()), magic) << ext;
  }
  EXPECT_NE(slurp(dir / "a.svg").find("<svg"), std::string::npos);
  // Cairo 1.16 writes the fixed date without the "D:" prefix.
  EXPECT_NE(slurp(dir / "a.pdf").find("/CreationDate ("), std::string::npos);
  EXPECT_NE(slurp(dir / "a.pdf").find("20000101000000"), std::string::npos);
}

TEST(Plot, BadRequestsAreRefusedAndLeaveNoFile) {
  test::ScratchDir dir;
  const auto run = straightRun(dir);
  const auto before = dir.files();
  PlotOptions o;
  EXPECT_EQ(
      test::messageOf([&] { (void)plotRun(run, dir / "x.jpg", o); }),
      "output '" + (dir / "x.jpg").string() + "' does not end in .png, .svg or .pdf; the format follows the extension");
  o.widthPx = 50;
  EXPECT_EQ(test::messageOf([&] { (void)plotRun(run, dir / "x.png", o); }),
            "width_px is 50, but should be from 200 to 8000");
  o.widthPx = 800;
  o.kind = PlotKind::Maps;
  EXPECT_THROW((void)plotRun(run, dir / "x.png", o), IoError);  // no mapping in the summary
  o.kind = PlotKind::Hits;
  EXPECT_THROW((void)plotRun(run, dir / "x.png", o), IoError);  // no hits.csv
  o.kind = PlotKind::Correction;
  EXPECT_THROW((void)plotRun(run, dir / "x.png", o), UsageError);  // not written by afm correct-nav
  EXPECT_EQ(parsePlotKind("correction"), PlotKind::Correction);
  EXPECT_STREQ(plotKindName(PlotKind::Correction), "correction");
  EXPECT_EQ(test::messageOf([] { (void)parsePlotKind("map"); }),
            "kind 'map' is not a kind of plot; use track, maps, hits, nav-error, correction or all");
  EXPECT_EQ(dir.files(), before);
}

// A truth TIN whose depth is 0.1 m per metre east (TIN frame) over east, north ∈ [−20, 220]
// × [−20, 120], its origin 50 m east of the run's: the 10 m isobath lies at run east 150.
terrain::Tin rampTin(const char* crs) {
  std::vector<terrain::Vertex> pts;
  for (double n = -20; n <= 120; n += 10) {
    for (double e = -20; e <= 220; e += 10) pts.push_back({n, e, 0.1 * e});
  }
  terrain::Tin tin = terrain::triangulate(pts, terrain::DuplicateRule::Shoalest);
  tin.frame.crs = geo::Crs::fromUserText(crs, "test");
  tin.frame.originX = 500050.0;
  tin.frame.originY = 4700000.0;
  return tin;
}

TEST(Plot, TheTruthIsobathIsShiftedIntoTheRunsFrameAndFollowsLevel) {
  test::ScratchDir dir;
  const auto run = straightRun(dir, geo::Crs::fromUserText("EPSG:32619", "test").wkt());
  const terrain::Tin tin = rampTin("EPSG:32619");
  PlotOptions o;
  o.kind = PlotKind::Track;
  o.widthPx = 800;
  o.heightPx = 600;
  o.truth = &tin;
  o.levelM = 10.0;
  const auto report = plotRun(run, dir / "ramp.png", o);
  EXPECT_EQ(report["level_m"], 10.0);
  const MapTransform t = trackTransform(run, o);
  Png png(dir / "ramp.png");
  ASSERT_TRUE(png.ok());
  for (double north : {10.0, 20.0, 30.0}) {
    const Pixel on = png.at(t.px(150), t.py(north));  // the isobath, in the run's frame
    EXPECT_GT(on.b, on.r + 50) << north;
    const Pixel off = png.at(t.px(100), t.py(north));  // where it would be without the shift
    EXPECT_EQ(off.r + off.g + off.b, 3 * 255) << north;
    const Pixel grey = png.at(t.px(130), t.py(north));  // the 8 m isobath, light grey
    EXPECT_LT(std::abs(grey.r - grey.b), 20) << north;
    EXPECT_LT(grey.r, 250) << north;
  }
}

TEST(Plot, ATruthTinInAnotherCrsIsRefused) {
  test::ScratchDir dir;
  const auto run = straightRun(dir, geo::Crs::fromUserText("EPSG:32619", "test").wkt());
  const terrain::Tin tin = rampTin("EPSG:32618");
  PlotOptions o;
  o.truth = &tin;
  EXPECT_THROW((void)plotRun(run, dir / "x.png", o), CrsError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(Plot, AllOnARunWithoutMapsSaysSoInsteadOfFailing) {
  test::ScratchDir dir;
  const auto run = straightRun(dir);
  PlotOptions o;
  o.kind = PlotKind::All;
  const auto report = plotRun(run, dir / "all.png", o);
  EXPECT_EQ(report["kind"], "all");
  Png png(dir / "all.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 1200);
  EXPECT_EQ(png.height(), 900);
  // The track panel is the top-left quarter: its tracks are where the transform says.
  const MapTransform t = trackTransform(run, o);
  EXPECT_LT(t.px(200), 600);
  const Pixel p = png.at(t.px(100), t.py(50));
  EXPECT_LT(p.r + p.g + p.b, 3 * 90);
}

// ---- maps, hits and layout on hand-made runs ----

//! A cell of a hand-made run's cells.csv.
struct CellRow {
  int row, col, visits, features;
};

//! A run with a straight track from (0, 0) to `to` (east, north; navigated 1 m north of
//! it) and maps on a grid of `cellM` cells over the same rectangle, holding `cells`; with a
//! hits.csv when `hits` is non-empty (t, mapped, found per row).
io::RunDirectory mappedRun(const test::ScratchDir& dir, double cellM, const std::vector<CellRow>& cells,
                           const std::vector<std::vector<double>>& hits = {}, std::pair<double, double> to = {200, 100},
                           const std::string& crsWkt = "") {
  const int cols = static_cast<int>(std::ceil(to.first / cellM)), rows = static_cast<int>(std::ceil(to.second / cellM));
  nlohmann::json summary = {
      {"mission", {{"name", "mapped line"}}},
      {"frame", {{"crs", ""}, {"crs_wkt", crsWkt}, {"origin", {{"x", 500000.0}, {"y", 4700000.0}}}}},
      {"mapping", {{"cell_size_m", cellM}, {"rows", rows}, {"cols", cols}, {"south_m", 0.0}, {"west_m", 0.0}}}};
  test::writeFile(dir / "summary.json", summary.dump());
  std::string track = "t,north,east,depth,heading_deg,nav_north,nav_east,nav_error_m,altitude_m,bottom_depth_m,state\n";
  for (int i = 0; i <= 200; ++i) {
    const double n = to.second * i / 200.0, e = to.first * i / 200.0;
    track += std::to_string(i) + "," + std::to_string(n) + "," + std::to_string(e) + ",1.5,63.4," +
             std::to_string(n + 1) + "," + std::to_string(e) + ",1,5,6.5,waypoint\n";
  }
  test::writeFile(dir / "track.csv", track);
  std::string csv =
      "row,col,north,east,visits,first_visit_s,feature_count,feature_mean_depth_m,first_feature_s,mean_depth_m\n";
  for (const CellRow& c : cells) {
    csv += std::to_string(c.row) + "," + std::to_string(c.col) + "," + std::to_string((c.row + 0.5) * cellM) + "," +
           std::to_string((c.col + 0.5) * cellM) + "," + std::to_string(c.visits) + ",10," +
           std::to_string(c.features) + "," + (c.features > 0 ? "7.0,10," : ",,") + "6.5\n";
  }
  test::writeFile(dir / "cells.csv", csv);
  if (!hits.empty()) {
    std::string h = "t,feature_cells,true_cells_found\n";
    for (const auto& r : hits)
      h += std::to_string(r[0]) + "," + std::to_string(r[1]) + "," + std::to_string(r[2]) + "\n";
    test::writeFile(dir / "hits.csv", h);
  }
  return io::openRunDirectory(dir.path());
}

// The colours docs/formats.md gives the cells, told apart by their channels.
bool isFound(const Pixel& p) {  // bluish green
  return p.g > p.r + 80 && p.g > p.b + 20;
}
bool isMissed(const Pixel& p) {  // pink
  return p.r > 180 && p.b > p.g + 20 && p.g < 160;
}
bool isFalse(const Pixel& p) {  // vermillion
  return p.r > 180 && p.g < 110 && p.b < 40;
}
bool isVisited(const Pixel& p) {  // light blue
  return p.b > 220 && p.r < 200 && p.g > p.r;
}
bool isIsobath(const Pixel& p) {  // blue
  return p.b > 200 && p.r < 90 && p.g < 140;
}

const PanelLayout& panelOf(const PageLayout& page, PlotKind kind) {
  for (const auto& p : page.panels) {
    if (p.kind == kind) return p;
  }
  throw Error("no such panel");
}

TEST(Plot, MapsTellFoundMissedAndFalseCellsApartWithTheTruth) {
  test::ScratchDir dir;
  // Found: mapped and true; false: mapped, not true; missed: true, never mapped; one only visited.
  const auto run = mappedRun(dir, 10, {{2, 5, 30, 4}, {7, 3, 20, 2}, {5, 12, 25, 0}, {1, 1, 10, 0}});
  PlotOptions o;
  o.kind = PlotKind::Maps;
  o.widthPx = 800;
  o.heightPx = 600;
  o.truthCells.assign(10 * 20, 0);
  o.truthCells[2 * 20 + 5] = 1;
  o.truthCells[5 * 20 + 12] = 1;
  o.truthCells[9 * 20 + 19] = 1;  // true, never visited: missed too
  const auto report = plotRun(run, dir / "maps.png", o);
  EXPECT_EQ(report["cells"]["found"], 1);
  EXPECT_EQ(report["cells"]["missed"], 2);
  EXPECT_EQ(report["cells"]["false"], 1);
  const MapTransform t = *panelOf(pageLayout(run, o), PlotKind::Maps).map;
  Png png(dir / "maps.png");
  ASSERT_TRUE(png.ok());
  const auto at = [&](int row, int col) { return png.at(t.px((col + 0.5) * 10), t.py((row + 0.5) * 10)); };
  EXPECT_TRUE(isFound(at(2, 5)));
  EXPECT_TRUE(isFalse(at(7, 3)));
  EXPECT_TRUE(isMissed(at(5, 12)));
  EXPECT_TRUE(isMissed(at(9, 19)));
  EXPECT_TRUE(isVisited(at(1, 1)));
  const Pixel empty = at(4, 8);
  EXPECT_EQ(empty.r + empty.g + empty.b, 3 * 255);
  // The kinds are told apart: no pixel passes for two of them.
  for (const auto& [row, col] : {std::pair{2, 5}, {7, 3}, {5, 12}, {1, 1}}) {
    const Pixel p = at(row, col);
    EXPECT_EQ(isFound(p) + isFalse(p) + isMissed(p) + isVisited(p), 1) << row << ", " << col;
  }

  // Without truth cells every feature cell has one colour, and a wrong-sized truth is refused.
  o.truthCells.clear();
  EXPECT_FALSE(plotRun(run, dir / "plain.png", o).contains("cells"));
  Png plain(dir / "plain.png");
  const auto plainAt = [&](int row, int col) { return plain.at(t.px((col + 0.5) * 10), t.py((row + 0.5) * 10)); };
  const Pixel a = plainAt(2, 5), b = plainAt(7, 3);
  EXPECT_EQ(std::tie(a.r, a.g, a.b), std::tie(b.r, b.g, b.b));
  o.truthCells.assign(7, 0);
  EXPECT_THROW((void)plotRun(run, dir / "bad.png", o), UsageError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

TEST(Plot, ALoneSmallFeatureCellIsDrawnLargeEnoughToSee) {
  test::ScratchDir dir;
  // 0.5 m cells over 200 m: under 2 px each on an 800 px page.
  const auto run = mappedRun(dir, 0.5, {{100, 200, 5, 3}});
  PlotOptions o;
  o.kind = PlotKind::Maps;
  o.widthPx = 800;
  o.heightPx = 600;
  (void)plotRun(run, dir / "small.png", o);
  const MapTransform t = *panelOf(pageLayout(run, o), PlotKind::Maps).map;
  ASSERT_LT(t.scale * 0.5, 2.0);
  Png png(dir / "small.png");
  const double cx = t.px(100.25), cy = t.py(50.25);
  // Coloured a pixel and a half from its centre on every side, outside the true cell...
  for (const auto& [dx, dy] : {std::pair{-1.5, 0.0}, {1.5, 0.0}, {0.0, -1.5}, {0.0, 1.5}}) {
    const Pixel p = png.at(cx + dx, cy + dy);
    EXPECT_GT(p.r, p.b + 100) << dx << ", " << dy;  // the orange of a feature cell
  }
  // ...and outlined in dark ink around that.
  bool dark = false;
  for (double dx = 1.5; dx < 5; dx += 1) {
    const Pixel p = png.at(cx + dx, cy);
    dark = dark || p.r + p.g + p.b < 3 * 90;
  }
  EXPECT_TRUE(dark);
}

TEST(Plot, TheTargetIsobathIsDrawnOverTheTracksAndTheCells) {
  test::ScratchDir dir;
  const std::string wkt = geo::Crs::fromUserText("EPSG:32619", "test").wkt();
  // A found cell under the 10.5 m isobath (run east 155), a visited cell beside it.
  const auto run = mappedRun(dir, 10, {{5, 15, 30, 4}, {7, 15, 30, 0}}, {}, {200, 100}, wkt);
  const terrain::Tin tin = rampTin("EPSG:32619");
  PlotOptions o;
  o.kind = PlotKind::All;
  o.truth = &tin;
  o.levelM = 10.5;
  o.truthCells.assign(10 * 20, 0);
  o.truthCells[5 * 20 + 15] = 1;
  (void)plotRun(run, dir / "all.png", o);
  Png png(dir / "all.png");
  const PageLayout page = pageLayout(run, o);
  // The track panel: the true track crosses the isobath at north 77.5, the navigated one at 78.5.
  const MapTransform tt = *panelOf(page, PlotKind::Track).map;
  const Pixel overTrue = png.at(tt.px(155), tt.py(77.5));
  EXPECT_TRUE(isIsobath(overTrue)) << overTrue.r << " " << overTrue.g << " " << overTrue.b;
  const Pixel overNav = png.at(tt.px(155), tt.py(78.5));
  EXPECT_TRUE(isIsobath(overNav)) << overNav.r << " " << overNav.g << " " << overNav.b;
  const double e2 = 155 + 6 / tt.scale;  // 6 px east along the true track: dark there
  const Pixel besideTrue = png.at(tt.px(e2), tt.py(e2 / 2));
  EXPECT_LT(besideTrue.r + besideTrue.g + besideTrue.b, 3 * 120);
  // The maps panel: over the found cell and the visited one, the isobath; beside it, the cells.
  const MapTransform tm = *panelOf(page, PlotKind::Maps).map;
  for (double north : {55.0, 75.0}) {
    const Pixel on = png.at(tm.px(155), tm.py(north));
    EXPECT_TRUE(isIsobath(on)) << north << ": " << on.r << " " << on.g << " " << on.b;
  }
  EXPECT_TRUE(isFound(png.at(tm.px(151), tm.py(55))));
  EXPECT_TRUE(isVisited(png.at(tm.px(151), tm.py(75))));
}

TEST(Plot, HitCurvesThatCoincideShowOnlyTheirLegendColours) {
  test::ScratchDir dir;
  // Every mapped cell a true one from 40 s to 200 s: the two curves lie on the same steps.
  const auto run = mappedRun(dir, 10, {{2, 5, 30, 4}}, {{20, 1, 1}, {40, 2, 2}, {200, 3, 2}});
  PlotOptions o;
  o.kind = PlotKind::Hits;
  o.widthPx = 800;
  o.heightPx = 600;
  (void)plotRun(run, dir / "hits.png", o);
  Png png(dir / "hits.png");
  const Rect f = panelOf(pageLayout(run, o), PlotKind::Hits).frame;
  const double x0 = f.x + f.w * 0.25, x1 = f.x + f.w * 0.95;  // 50 s to 190 s: the plateau at 2
  const auto isRed = [](const Pixel& p) { return p.r > 200 && p.g < 60 && p.b < 60; };
  const auto isGreen = [](const Pixel& p) { return p.r < 50 && p.g > 120 && p.b < 80; };
  // The rows the plateau covers: every pixel of them along it is red or green, and both show.
  std::vector<int> rows;
  for (int y = static_cast<int>(f.y) + 2; y < static_cast<int>(f.bottom()) - 2; ++y) {
    const Pixel p = png.at((x0 + x1) / 2, y + 0.5);
    if (p.r + p.g + p.b < 3 * 250) rows.push_back(y);
  }
  ASSERT_EQ(rows.size(), 2U);
  int red = 0, green = 0;
  for (int y : rows) {
    for (double x = x0; x < x1; x += 1) {
      const Pixel p = png.at(x, y + 0.5);
      EXPECT_TRUE(isRed(p) || isGreen(p)) << x << ", " << y << ": " << p.r << " " << p.g << " " << p.b;
      red += isRed(p);
      green += isGreen(p);
    }
  }
  EXPECT_GT(red, 20);
  EXPECT_GT(green, 20);
}

TEST(Plot, CountAxesTickAtWholeNumbers) {
  // Two cells over a tall axis: a free step would be 0.5; a count axis ticks 0, 1, 2.
  const auto free = axisTicks(0, 2.16, 5, false);
  ASSERT_GE(free.size(), 2U);
  EXPECT_LT(free[1].value - free[0].value, 1.0);
  const auto counts = axisTicks(0, 2.16, 5, true);
  ASSERT_EQ(counts.size(), 3U);
  for (std::size_t i = 0; i < counts.size(); ++i) {
    EXPECT_EQ(counts[i].value, static_cast<double>(i));
    EXPECT_EQ(counts[i].label, std::to_string(i));
  }
  // Large counts keep round steps; labels never carry a decimal point.
  for (const Tick& t : axisTicks(0, 540, 8, true)) {
    EXPECT_EQ(t.label.find('.'), std::string::npos) << t.label;
    EXPECT_EQ(std::fmod(t.value, 50.0), 0.0) << t.label;
  }
  EXPECT_TRUE(axisTicks(1, 1, 5, true).empty());
}

TEST(Plot, TallAndWideSitesGetTitlesScaleBarsAndLegendsThatDoNotOverlap) {
  bool ownRow = false;
  for (const std::pair<double, double>& site : {std::pair{100.0, 2000.0}, {2000.0, 60.0}, {360.0, 585.0}}) {
    test::ScratchDir dir;
    const auto run = mappedRun(dir, 10, {{1, 1, 10, 2}}, {{20, 1, 1}}, site);
    for (const auto& [w, h] : {std::pair{1200, 900}, {600, 900}, {900, 500}, {400, 1000}}) {
      for (PlotKind kind : {PlotKind::All, PlotKind::Track, PlotKind::Maps}) {
        PlotOptions o;
        o.kind = kind;
        o.widthPx = w;
        o.heightPx = h;
        const PageLayout page = pageLayout(run, o);
        const std::string where = std::to_string(site.first) + " x " + std::to_string(site.second) + " m on " +
                                  std::to_string(w) + " x " + std::to_string(h) + ", " + plotKindName(kind);
        const Rect sheet{0, 0, static_cast<double>(w), static_cast<double>(h)};
        for (const PanelLayout& p : page.panels) {
          const std::string in = where + ", panel " + plotKindName(p.kind);
          EXPECT_FALSE(page.title.overlaps(p.title)) << in;
          std::vector<std::pair<const char*, Rect>> boxes = {
              {"title", p.title}, {"frame", p.frame}, {"x axis", p.xAxis}, {"y axis", p.yAxis}, {"legend", p.legend}};
          if (p.scaleBar) boxes.emplace_back("scale bar", *p.scaleBar);
          for (std::size_t i = 0; i < boxes.size(); ++i) {
            EXPECT_TRUE(boxes[i].second.inside(p.panel)) << in << ": " << boxes[i].first;
            EXPECT_GT(boxes[i].second.w, 0) << in << ": " << boxes[i].first;
            for (std::size_t j = i + 1; j < boxes.size(); ++j) {
              // The two axes' bands meet at the frame's corner, where their end labels sit.
              if (std::string(boxes[i].first) == "x axis" && std::string(boxes[j].first) == "y axis") continue;
              EXPECT_FALSE(boxes[i].second.overlaps(boxes[j].second))
                  << in << ": " << boxes[i].first << " and " << boxes[j].first;
            }
          }
          EXPECT_TRUE(p.panel.inside(sheet)) << in;
          if (p.scaleBar) {
            ASSERT_TRUE(p.map.has_value()) << in;
            // The scale bar ends at the map's right edge, above it.
            EXPECT_NEAR(p.scaleBar->right(), p.frame.right(), 1.5) << in;
            EXPECT_LE(p.scaleBar->bottom(), p.frame.y) << in;
            ownRow = ownRow || p.scaleBar->y >= p.title.bottom();
          }
        }
      }
    }
  }
  EXPECT_TRUE(ownRow);  // some narrow map put its scale bar on a row of its own
}

}  // namespace
}  // namespace afm::plot
