#include "PlotCommand.hpp"

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "afm/analysis/TruthCells.hpp"
#include "afm/analysis/TruthCheck.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/io/RunRaster.hpp"
#include "afm/plot/Plot.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::cli {
namespace {

//! The true feature cells on the run's grid, judged as afm metrics judges them (at the
//! level drawn, in the run's own mode), so the maps panel can tell found, missed and false
//! cells apart. Judged here because afm::plot does not depend on afm::analysis. Empty for
//! a run without maps or a level.
std::vector<unsigned char> truthCells(const io::RunDirectory& run, const terrain::Tin& tin,
                                      std::optional<double> level) {
  if (!run.hasMaps() || !level) return {};
  mapping::GridSpec grid = io::runGrid(run);
  grid.westM -= tin.frame.originX - run.frame.originX;  // the same cells in the TIN's local frame
  grid.southM -= tin.frame.originY - run.frame.originY;
  const auto& feature =
      run.summary.value("metrics", nlohmann::json::object()).value("feature", nlohmann::json::object());
  const std::string mode = feature.value("mode", std::string("contour"));
  const analysis::TruthMode truthMode = mode == "region"           ? analysis::TruthMode::Region
                                        : mode == "region_outside" ? analysis::TruthMode::RegionOutside
                                                                   : analysis::TruthMode::Contour;
  return analysis::trueFeatureCells(tin, grid, *level, truthMode);
}

}  // namespace

void PlotCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "A run directory (afm simulate -o or afm import-log -o)")->required();
  addOutputOption(app, "-o,--output", output_, "The figure to write: .png, .svg or .pdf")->required();
  app.add_option("--truth", truth_, "The TIN the run flew over (.afmtin), for the isobaths");
  app.add_flag("--allow-other-truth", allowOtherTruth_,
               "Only warn when --truth is not the TIN the run was simulated over (hash, CRS or origin differ)");
  app.add_option("--kind", kind_,
                 "track, maps, hits, nav-error, correction (a run of afm correct-nav: the track before and after) or "
                 "all (default all, four panels)");
  levelOption_ =
      app.add_option("--level", level_, "The isobath drawn in colour (m); default the run's detect threshold");
  app.add_option("--width-px", widthPx_, "Page width: pixels for PNG, points for SVG and PDF (default 1200)");
  app.add_option("--height-px", heightPx_, "Page height, likewise (default 900)");
  addJsonOption(app);
}

int PlotCommand::run() {
  plot::PlotOptions opts;
  (void)plot::imageFormatFor(output_);  // reject an unknown extension before any work
  opts.kind = plot::parsePlotKind(kind_);
  opts.widthPx = widthPx_;
  opts.heightPx = heightPx_;
  if (levelOption_->count() > 0) opts.levelM = level_;
  if (!std::filesystem::is_directory(input_)) {
    throw UsageError("'" + input_ +
                     "' is not a directory; afm plot draws a run directory written by afm simulate or afm import-log");
  }
  const io::RunDirectory run = io::openRunDirectory(input_);
  std::optional<terrain::Tin> truth;
  std::string warning;
  if (!truth_.empty()) {
    truth = terrain::readTin(truth_);
    opts.truth = &*truth;
    warning =
        analysis::refuseOtherTruth(analysis::truthMismatch(run, truth_, *truth), truth_, input_, allowOtherTruth_);
    if (!warning.empty()) warn(warning);
    opts.truthCells = truthCells(run, *truth, plot::isobathLevel(run, opts));
  }
  nlohmann::json report;
  if (!warning.empty()) report["warnings"].push_back(warning);
  report["input"] = input_;
  report["output"] = output_;
  if (!truth_.empty()) report["truth"] = truth_;
  report.update(plot::plotRun(run, output_, opts));
  emit(report);
  return 0;
}

}  // namespace afm::cli
