#include "ContourCommand.hpp"

#include <filesystem>

#include "afm/core/Error.hpp"
#include "afm/core/Version.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinFile.hpp"
#include "afm/terrain/TinReport.hpp"

namespace afm::cli {

void ContourCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "A TIN file (.afmtin)")->required();
  app.add_option("-o,--output", output_, "The isobaths to write (.gpkg or .geojson)")->required();
  app.add_option("--levels", levels_, "Depths of the isobaths (m), comma-separated")->delimiter(',');
  app.add_option("--interval", interval_, "Also every multiple of this depth interval (m) inside the data")
      ->check(CLI::PositiveNumber);
  addJsonOption(app);
}

int ContourCommand::run() {
  geo::vectorDriverFor(output_);  // reject an unsupported extension before any work
  if (std::filesystem::is_directory(input_)) {
    throw UsageError("'" + input_ +
                     "' is a directory; contouring a run directory is not yet supported, give a .afmtin");
  }
  const auto tin = terrain::readTin(input_);
  std::optional<double> interval;
  if (interval_ > 0) interval = interval_;
  const auto levels = terrain::contourLevels(tin, levels_, interval);
  const auto lines = terrain::isolines(tin, levels);
  terrain::writeIsolines(output_, tin.frame, lines);
  nlohmann::json report;
  report["afm_version"] = afm::version();
  report["input"] = input_;
  report["output"] = output_;
  report["crs"] = {{"name", tin.frame.crs.name()}};
  if (!tin.frame.crs.authorityCode().empty()) report["crs"]["code"] = tin.frame.crs.authorityCode();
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

}  // namespace afm::cli
