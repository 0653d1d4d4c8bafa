#include "SynthCommand.hpp"

#include "afm/core/AtomicFile.hpp"
#include "afm/geo/Crs.hpp"

namespace afm::cli {

void SynthCommand::setup(CLI::App& app) {
  addOutputOption(app, "-o,--output", output_, "The XYZ file to write")->required();
  app.add_option("--seed", options_.seed, "Seed of the basin's roughness and the survey tracks");
  app.add_option("--track-spacing-m", options_.trackSpacingM, "Mean spacing of the survey lines (m)")
      ->check(rangeCheck(2.0, 500.0));
  app.add_option("--ping-spacing-m", options_.pingSpacingM, "Mean spacing of soundings along a line (m)")
      ->check(rangeCheck(0.5, 100.0));
  addJsonOption(app);
}

int SynthCommand::run() {
  const auto points = terrain::synthSoundings(options_);
  writeFileAtomically(output_, terrain::synthXyz(points, options_));
  emit({{"output", output_},
        {"seed", options_.seed},
        {"soundings", points.size()},
        {"crs", crsReport(geo::Crs::fromUserText("EPSG:32619", "the synthetic basin"))},
        {"south_west_corner", {{"x", options_.originX}, {"y", options_.originY}}},
        {"extent_m", {{"north", terrain::SynthBasin::kNorthExtentM}, {"east", terrain::SynthBasin::kEastExtentM}}}});
  return 0;
}

}  // namespace afm::cli
