#include "ContourCommand.hpp"

#include <filesystem>

#include "afm/analysis/RunProducts.hpp"
#include "afm/core/Error.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinFile.hpp"
#include "afm/terrain/TinReport.hpp"

namespace afm::cli {

void ContourCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "A TIN file (.afmtin) or a run directory (afm simulate -o or afm import-log -o)")
      ->required();
  addOutputOption(app, "-o,--output", output_, "The isobaths to write (.gpkg or .geojson)")->required();
  app.add_option("--levels", levels_, "Depths of the isobaths (m), comma-separated")->delimiter(',');
  app.add_option("--interval", interval_, "Also every multiple of this depth interval (m) inside the data")
      ->check(positiveCheck());
  app.add_option(
      "--level", level_,
      "Run directory: the depth of the isobath (m); default: the run's feature level. TIN: added to --levels");
  app.add_option("--method", method_, "Run directory: edgels (default), grid or both");
  app.add_option("--max-gap-m", maxGapM_,
                 "Run directory: the longest link between edgels (m); default 40 m, or 3 cells when larger");
  addJsonOption(app);
}

int ContourCommand::run() {
  geo::vectorDriverFor(output_);  // reject an unsupported extension before any work
  if (std::filesystem::is_directory(input_)) return runDirectory();
  if (method_ != "edgels" || maxGapM_) {
    throw UsageError("--method and --max-gap-m apply to a run directory, and '" + input_ + "' is a TIN file");
  }
  std::vector<double> wanted = levels_;
  if (level_) wanted.push_back(*level_);
  const auto tin = terrain::readTin(input_);
  std::optional<double> interval;
  if (interval_ > 0) interval = interval_;
  const auto levels = terrain::contourLevels(tin, wanted, interval);
  const auto lines = terrain::isolines(tin, levels);
  terrain::writeIsolines(output_, tin.frame, lines);
  nlohmann::json report;
  report["input"] = input_;
  report["output"] = output_;
  report["crs"] = crsReport(tin.frame.crs);
  nlohmann::json per = nlohmann::json::array();
  for (double l : levels) {
    std::size_t n = 0, closed = 0;
    double len = 0;
    for (const auto& line : lines) {
      if (line.level != l) continue;
      ++n;
      closed += line.closed ? 1 : 0;
      len += line.lengthM;
    }
    per.push_back({{"level", l}, {"lines", n}, {"closed", closed}, {"length_m", len}});
  }
  report["levels"] = per;
  emit(report);
  return 0;
}

int ContourCommand::runDirectory() {
  if (!levels_.empty() || interval_ > 0) {
    throw UsageError("'" + input_ + "' is a run directory, which is contoured at one level: give --level, not " +
                     (levels_.empty() ? "--interval" : "--levels"));
  }
  analysis::RunContourOptions options;
  options.method = analysis::parseReconMethod(method_);
  options.levelM = level_;
  options.maxGapM = maxGapM_;
  const auto run = io::openRunDirectory(input_);
  const auto contour = analysis::reconstructRunContour(run, options);
  analysis::writeRunContour(output_, run, contour);
  nlohmann::json report = analysis::describeRunContour(contour);
  report["input"] = input_;
  report["output"] = output_;
  report["crs"] = crsReport(run.frame.crs);
  emit(report);
  return 0;
}

}  // namespace afm::cli
