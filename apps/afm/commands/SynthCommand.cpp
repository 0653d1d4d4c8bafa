#include "SynthCommand.hpp"

#include "afm/core/AtomicFile.hpp"
#include "afm/geo/Crs.hpp"

namespace afm::cli {

void SynthCommand::setup(CLI::App& app) {
  addOutputOption(app, "-o,--output", output_, "The XYZ file to write")->required();
  app.add_option("--kind", kind_, "The terrain: basin, trench, ridge, features, steep, rings or pit")
      ->capture_default_str();
  app.add_option("--roughness-m", options_.roughnessM, "Roughness of the kinds other than basin (m)")
      ->check(nonNegativeCheck())
      ->capture_default_str();
  app.add_option("--seed", options_.seed, "Seed of the basin's roughness and the survey tracks");
  app.add_option("--track-spacing-m", options_.trackSpacingM, "Mean spacing of the survey lines (m)")
      ->check(rangeCheck(2.0, 500.0));
  app.add_option("--ping-spacing-m", options_.pingSpacingM, "Mean spacing of soundings along a line (m)")
      ->check(rangeCheck(0.5, 100.0));
  addJsonOption(app);
}

int SynthCommand::run() {
  options_.kind = terrain::parseSynthKind(kind_);
  const terrain::SynthTerrain terrainOfKind(options_.kind, options_.seed, options_.roughnessM);
  const auto points = terrain::synthSoundings(options_);
  writeFileAtomically(output_, terrain::synthXyz(points, options_));
  emit({{"output", output_},
        {"kind", kind_},
        {"seed", options_.seed},
        {"soundings", points.size()},
        {"crs", crsReport(geo::Crs::fromUserText("EPSG:32619", "the synthetic basin"))},
        {"south_west_corner", {{"x", options_.originX}, {"y", options_.originY}}},
        {"extent_m", {{"north", terrainOfKind.northExtentM()}, {"east", terrainOfKind.eastExtentM()}}}});
  return 0;
}

}  // namespace afm::cli
