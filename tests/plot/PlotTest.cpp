// afm plot on a hand-made run: a straight true track and a navigated one 10 m north of it.
// The PNG is read back with Cairo: its size, the track colours where trackTransform()
// puts the tracks, white where nothing is drawn; same bytes on a rerun; SVG and PDF magic.
#include "afm/plot/Plot.hpp"

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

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
  EXPECT_EQ(test::messageOf([&] { (void)plotRun(run, dir / "x.jpg", o); }),
            "--output '" + (dir / "x.jpg").string() +
                "' does not end in .png, .svg or .pdf; the format follows the extension");
  o.widthPx = 50;
  EXPECT_EQ(test::messageOf([&] { (void)plotRun(run, dir / "x.png", o); }),
            "--width-px is 50, but should be from 200 to 8000");
  o.widthPx = 800;
  o.kind = PlotKind::Maps;
  EXPECT_THROW((void)plotRun(run, dir / "x.png", o), IoError);  // no mapping in the summary
  o.kind = PlotKind::Hits;
  EXPECT_THROW((void)plotRun(run, dir / "x.png", o), IoError);  // no hits.csv
  EXPECT_EQ(test::messageOf([] { (void)parsePlotKind("map"); }),
            "--kind 'map' is not a kind of plot; use track, maps, hits, nav-error or all");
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

}  // namespace
}  // namespace afm::plot
