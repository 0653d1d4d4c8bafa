#include "ImportCommand.hpp"

#include <iostream>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::cli {

void ImportCommand::setup(CLI::App& app) {
  app.add_option("inputs", options_.inputs, "XYZ/CSV text, GDAL rasters, OGR vector files (FILE or FILE:LAYER)")
      ->required();
  addOutputOption(app, "-o,--output", output_, "The TIN file to write (.afmtin)")->required();
  app.add_option("--columns", options_.columns, "Text inputs: the x,y,z columns, by header name or 1-based index");
  app.add_flag("--skip-bad-lines", options_.skipBadLines, "Text inputs: skip and count malformed lines");
  app.add_option("--z-positive", zPositive_, "up: values are elevations (depth = -z); down: depths; auto: up for BAG")
      ->check(oneOfCheck({"auto", "up", "down"}));
  app.add_option("--s-srs", options_.sourceSrs,
                 "CRS of the inputs (e.g. EPSG:32619); overrides, with a warning, a CRS a file names itself");
  app.add_option("--t-srs", options_.targetSrs, "Projected working CRS (default: the input's, or its UTM zone)");
  app.add_option("--band", options_.band, "Raster band to read (1-based)")->check(positiveCheck());
  app.add_option("--layer", options_.layers, "Vector layers to read (default: every layer with depths)")
      ->allow_extra_args(false);
  app.add_option("--depth-field", options_.depthField, "Vector attribute holding the depth (default: DEPTH, VALDCO)");
  app.add_option("--origin", origin_, "Local origin X,Y in the working CRS (default: the data's centre, rounded)");
  app.add_option("--max-edge-m", maxEdge_, "Mask triangles with an edge longer than this (m)")->check(positiveCheck());
  app.add_option("--clip", options_.clip, "Keep only triangles inside these polygons (FILE[:LAYER], e.g. DEPARE)")
      ->allow_extra_args(false);
  app.add_option("--exclude", options_.exclude, "Mask triangles inside these polygons (FILE[:LAYER], e.g. LNDARE)")
      ->allow_extra_args(false);
  app.add_option("--duplicates", duplicates_, "Rule for soundings at the same position: shoalest, mean or first")
      ->check(oneOfCheck({"shoalest", "mean", "first"}));
  addJsonOption(app);
}

int ImportCommand::run() {
  options_.zPositive = terrain::parseZPositive(zPositive_);
  options_.duplicates = terrain::parseDuplicateRule(duplicates_);
  if (maxEdge_ > 0) options_.maxEdgeM = maxEdge_;
  if (!origin_.empty()) {
    auto comma = origin_.find(',');
    auto x = comma == std::string::npos ? std::nullopt : parseDouble(origin_.substr(0, comma));
    auto y = comma == std::string::npos ? std::nullopt : parseDouble(origin_.substr(comma + 1));
    if (!x || !y) throw UsageError("value of --origin is '" + origin_ + "', but should be X,Y in metres");
    options_.origin = std::make_pair(*x, *y);
  }
  auto result = terrain::importTin(options_);
  if (result.report.contains("warnings")) {
    for (const auto& w : result.report["warnings"]) warn(w.get<std::string>());
  }
  terrain::writeTin(output_, result.tin);
  result.report["output"] = output_;
  emit(result.report);
  return 0;
}

}  // namespace afm::cli
