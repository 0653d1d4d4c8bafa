#include "PlotCommand.hpp"

#include <filesystem>
#include <optional>

#include "afm/core/Error.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/plot/Plot.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::cli {

void PlotCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "A run directory (afm simulate -o)")->required();
  addOutputOption(app, "-o,--output", output_, "The figure to write: .png, .svg or .pdf")->required();
  app.add_option("--truth", truth_, "The TIN the run flew over (.afmtin), for the isobaths");
  app.add_option("--kind", kind_, "track, maps, hits, nav-error or all (default all, four panels)");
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
    throw UsageError("'" + input_ + "' is not a directory; afm plot draws a run directory written by afm simulate");
  }
  const io::RunDirectory run = io::openRunDirectory(input_);
  std::optional<terrain::Tin> truth;
  if (!truth_.empty()) {
    truth = terrain::readTin(truth_);
    opts.truth = &*truth;
  }
  nlohmann::json report;
  report["input"] = input_;
  report["output"] = output_;
  if (!truth_.empty()) report["truth"] = truth_;
  report.update(plot::plotRun(run, output_, opts));
  emit(report);
  return 0;
}

}  // namespace afm::cli
