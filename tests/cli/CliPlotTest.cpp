// afm plot as a user runs it, on a 900 s trench_finder run over the basin: a PNG of the
// asked size with the isobath and the track where the library's transform puts them,
// byte-identical reruns, SVG and PDF, and one-line errors that leave no file behind.
#include <cairo.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/plot/Plot.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::test {
namespace {

struct Rgb {
  int r, g, b;
};

//! The colour of the pixel holding (x, y) in a PNG read back with Cairo.
Rgb pixelAt(cairo_surface_t* s, double x, double y) {
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const unsigned char* row = cairo_image_surface_get_data(s) + j * cairo_image_surface_get_stride(s);
  std::uint32_t v = 0;
  std::memcpy(&v, row + 4 * i, 4);
  return {static_cast<int>((v >> 16) & 0xff), static_cast<int>((v >> 8) & 0xff), static_cast<int>(v & 0xff)};
}

class CliPlot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-plot");
    auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    std::string script = slurp(dataDir().parent_path() / "examples" / "thesis_appendix_a.msn");
    const std::string from = "time(s) 24000.0";
    for (auto p = script.find(from); p != std::string::npos; p = script.find(from))
      script.replace(p, from.size(), "time(s) 900");
    writeText(dir_ / "tf.msn", script);
    r = runAfm(dir_, "sim", "simulate tf.msn --terrain basin.afmtin -o run", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  static RunResult plotExpectingFailure(const std::string& tag, const std::string& args, int code) {
    const auto before = filesIn(dir_);
    auto r = runAfm(dir_, tag, "plot " + args, dir_);
    EXPECT_EQ(r.code, code) << tag << ": " << r.err;
    EXPECT_EQ(r.errLines().size(), 1U) << tag << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << tag;
    EXPECT_EQ(filesIn(dir_), before) << tag;
    return r;
  }
  static std::filesystem::path dir_;
};
std::filesystem::path CliPlot::dir_;

TEST_F(CliPlot, TrackPngShowsTheIsobathAndTheTrackWhereTheyLie) {
  const auto r =
      runAfm(dir_, "track", "plot run --truth basin.afmtin --kind track --width-px 900 --height-px 700 -o t.png", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["kind"], "track");
  EXPECT_EQ(report["level_m"], 7.0);  // the run's detect threshold
  cairo_surface_t* png = cairo_image_surface_create_from_png((dir_ / "t.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 900);
  EXPECT_EQ(cairo_image_surface_get_height(png), 700);

  const io::RunDirectory run = io::openRunDirectory(dir_ / "run");
  plot::PlotOptions o;
  o.kind = plot::PlotKind::Track;
  o.widthPx = 900;
  o.heightPx = 700;
  const plot::MapTransform t = plot::trackTransform(run, o);
  const auto track = run.track();
  const terrain::Tin tin = terrain::readTin(dir_ / "basin.afmtin");
  // Pixels from (x, y) to the 7 m isobath, which is drawn over the track.
  const auto isobaths = terrain::isolines(tin, {7.0});
  const auto pixelsToIsobath = [&](double x, double y) {
    double best = 1e9;
    for (const auto& line : isobaths) {
      for (std::size_t k = 1; k < line.points.size(); ++k) {
        const double ax = t.px(line.points[k - 1].east), ay = t.py(line.points[k - 1].north);
        const double bx = t.px(line.points[k].east), by = t.py(line.points[k].north);
        const double len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
        const double u = len2 > 0 ? std::clamp(((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, std::hypot(x - ax - u * (bx - ax), y - ay - u * (by - ay)));
      }
    }
    return best;
  };
  // On the true track (every 30th second), away from the isobath over it: near black.
  std::size_t onTrack = 0;
  for (std::size_t i = 0; i < track.rows(); i += 30) {
    const double x = t.px(track.numbers("east")[i]), y = t.py(track.numbers("north")[i]);
    if (pixelsToIsobath(x, y) < 4) continue;
    const Rgb p = pixelAt(png, x, y);
    EXPECT_LT(p.r + p.g + p.b, 3 * 90) << "t = " << track.numbers("t")[i];
    ++onTrack;
  }
  EXPECT_GT(onTrack, 5U);
  // On the 7 m isobath of the truth, away from the track: blue.
  std::size_t checked = 0;
  for (const auto& line : isobaths) {
    for (std::size_t k = 0; k < line.points.size(); k += 25) {
      const auto& p = line.points[k];
      bool nearTrack = false;
      for (std::size_t i = 0; i < track.rows() && !nearTrack; ++i) {
        nearTrack = std::hypot(track.numbers("east")[i] - p.east, track.numbers("north")[i] - p.north) < 40;
      }
      if (nearTrack) continue;
      const Rgb c = pixelAt(png, t.px(p.east), t.py(p.north));
      EXPECT_GT(c.b, c.r + 50) << p.east << ", " << p.north;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20U);
  cairo_surface_destroy(png);
}

TEST_F(CliPlot, WithTheTruthTheMapsCountFoundMissedAndFalseCellsAsTheRunJudgedThem) {
  const auto r = runAfm(dir_, "cells", "plot run --truth basin.afmtin --kind maps -o cells.png", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cells = nlohmann::json::parse(r.out)["cells"];
  const auto feature = nlohmann::json::parse(slurp(dir_ / "run" / "summary.json"))["metrics"]["feature"];
  EXPECT_EQ(cells["found"], feature["found"]);
  EXPECT_EQ(cells["missed"], feature["missed"]);
  EXPECT_EQ(cells["false"], feature["false_positives"]);
  EXPECT_GT(cells["found"].get<int>(), 0);
  // Without the truth there is nothing to judge against.
  const auto plain = runAfm(dir_, "plain", "plot run --kind maps -o plain.png", dir_);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("cells"));
}

TEST_F(CliPlot, EveryFormatIsWrittenAndRepeatsByteForByte) {
  for (const char* ext : {"png", "svg", "pdf"}) {
    const std::string a = std::string("all_a.") + ext, b = std::string("all_b.") + ext;
    ASSERT_EQ(runAfm(dir_, "a", "plot run --truth basin.afmtin -o " + a, dir_).code, 0) << ext;
    ASSERT_EQ(runAfm(dir_, "b", "plot run --truth basin.afmtin -o " + b, dir_).code, 0) << ext;
    const std::string bytes = slurp(dir_ / a);
    EXPECT_EQ(bytes, slurp(dir_ / b)) << ext;
    const std::string magic = std::string(ext) == "png"   ? std::string("\x89PNG\r\n\x1a\n")
                              : std::string(ext) == "svg" ? std::string("<?xml")
                                                          : std::string("%PDF-");
    EXPECT_EQ(bytes.substr(0, magic.size()), magic) << ext;
  }
  for (const char* kind : {"maps", "hits", "nav-error"}) {
    const auto r = runAfm(dir_, kind, std::string("plot run --kind ") + kind + " -o " + kind + ".png", dir_);
    EXPECT_EQ(r.code, 0) << kind << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["kind"], kind);
  }
}

TEST_F(CliPlot, BadInputsGiveOneLineAndNoFile) {
  std::filesystem::copy(dir_ / "run", dir_ / "run_notrack", std::filesystem::copy_options::recursive);
  std::filesystem::remove(dir_ / "run_notrack" / "track.csv");
  std::filesystem::copy(dir_ / "run", dir_ / "run_nomaps", std::filesystem::copy_options::recursive);
  auto summary = nlohmann::json::parse(slurp(dir_ / "run" / "summary.json"));
  summary.erase("mapping");
  writeText(dir_ / "run_nomaps" / "summary.json", summary.dump(2));
  writeText(dir_ / "corrupt.afmtin", slurp(dir_ / "basin.afmtin").substr(0, 200));

  auto r = plotExpectingFailure("ext", "run -o fig.jpg", 2);
  EXPECT_EQ(r.errLines().at(0),
            "afm plot: error: --output 'fig.jpg' does not end in .png, .svg or .pdf; the format follows the extension");
  r = plotExpectingFailure("kind", "run --kind map -o fig.png", 2);
  EXPECT_EQ(r.errLines().at(0),
            "afm plot: error: --kind 'map' is not a kind of plot; use track, maps, hits, nav-error, correction or all");
  r = plotExpectingFailure("size", "run --width-px 10 -o fig.png", 2);
  EXPECT_EQ(r.errLines().at(0), "afm plot: error: --width-px is 10, but should be from 200 to 8000");
  r = plotExpectingFailure("notrack", "run_notrack -o fig.png", 3);
  EXPECT_EQ(r.errLines().at(0),
            "afm plot: error: the run directory run_notrack has no track.csv; give a complete run directory written by "
            "afm simulate or afm import-log");
  r = plotExpectingFailure("nomaps", "run_nomaps --kind maps -o fig.png", 3);
  EXPECT_NE(r.err.find("the run directory run_nomaps has no maps"), std::string::npos) << r.err;
  (void)plotExpectingFailure("corrupt", "run --truth corrupt.afmtin -o fig.png", 4);
  (void)plotExpectingFailure("notdir", "basin.afmtin -o fig.png", 2);
  // A missing directory is created; a file in its way is an I/O error.
  writeText(dir_ / "blocker", "a file\n");
  (void)plotExpectingFailure("blocked", "run -o blocker/fig.png", 3);
  // `all` on a run without maps draws a note in their panel instead of failing.
  EXPECT_EQ(runAfm(dir_, "allnomaps", "plot run_nomaps -o nomaps.png", dir_).code, 0);
}

}  // namespace
}  // namespace afm::test
