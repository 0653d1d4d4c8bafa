#include "ExportVectorCommand.hpp"

#include "afm/analysis/RunProducts.hpp"
#include "afm/geo/Gdal.hpp"

namespace afm::cli {

void ExportVectorCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "A run directory (afm simulate -o or afm import-log -o)")->required();
  addOutputOption(app, "-o,--output", output_, "The file to write: .gpkg, .geojson or .kml")->required();
  app.add_option("--level", level_, "Depth of the edgels (m); default: the run's feature level");
  auto* pings = app.add_flag("--pings", pings_, "Write the pings layer (default: yes, except to a .kml)");
  app.add_flag("--no-pings", noPings_, "Leave the pings layer out")->excludes(pings);
  addJsonOption(app);
}

int ExportVectorCommand::run() {
  geo::multiLayerDriverFor(output_);  // reject an unsupported extension before any work
  const auto run = io::openRunDirectory(input_);
  nlohmann::json report;
  report["input"] = input_;
  report["output"] = output_;
  report["crs"] = crsReport(run.frame.crs);
  const auto layers = analysis::runVectorLayers(run, output_,
                                                {level_, pings_     ? std::optional<bool>(true)
                                                         : noPings_ ? std::optional<bool>(false)
                                                                    : std::nullopt},
                                                report);
  geo::writeVectorLayers(output_, run.frame.crs, layers, "run");
  emit(report);
  return 0;
}

}  // namespace afm::cli
