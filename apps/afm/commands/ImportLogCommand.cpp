#include "ImportLogCommand.hpp"

#include "afm/analysis/ContourCompare.hpp"
#include "afm/analysis/LogImport.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/io/RunDirectory.hpp"

namespace afm::cli {

void ImportLogCommand::setup(CLI::App& app) {
  app.add_option("log", log_, "The vehicle log: a CSV of t, position, heading_deg, speed_mps, depth_m, altitude_m")
      ->required();
  addOutputOption(app, "-o,--output", output_, "The run directory to write")->required();
  app.add_option("--level", levelM_, "Depth of the feature to map (m), trench_finder's detect_thresh")->required();
  app.add_option("--cell-size-m", cellM_, "Map cell size (m)")->check(positiveCheck())->capture_default_str();
  app.add_option("--zone", zone_, "The mapped zone N,S,E,W in the local frame (m); default: the track's bounding box");
  app.add_option("--crs", crs_,
                 "CRS of the positions: required for x,y; default EPSG:4326 for lon,lat; for north,east the "
                 "projected CRS of the local frame");
  app.add_option("--t-srs", targetCrs_,
                 "Projected working CRS for lon,lat or x,y (default: that of x,y, or the UTM zone)");
  app.add_option("--origin", origin_, "Local origin X,Y in the working CRS (default: the track's centre, rounded)");
  app.add_option("--fixes", fixes_, "Absolute fixes: a CSV of t, the position as the log gives it, sigma_m");
  app.add_option(
      "--tide", tide_,
      "Tide heights: a CSV of t and height_m (m above the chart datum); the depths are reduced to the datum");
  app.add_option("--detect-type", detectType_, "What counts as a feature (trench_finder's detect_type)")
      ->check(oneOfCheck({"contour", "depth", "slope", "contour_or_slope", "depth_and_slope"}))
      ->capture_default_str();
  app.add_option("--follow-mode", followMode_, "contour, region or region_outside (trench_finder's follow_mode)")
      ->check(oneOfCheck({"contour", "region", "region_outside"}))
      ->capture_default_str();
  app.add_option("--dead-band-m", deadBandM_, "Contour dead band (m)")
      ->check(nonNegativeCheck())
      ->capture_default_str();
  app.add_option("--filter-window", filterWindow_,
                 "Pings in the moving-window filter of the bottom depth, for a log without filtered_depth_m")
      ->check(rangeCheck(1, 200))
      ->capture_default_str();
  addJsonOption(app);
}

int ImportLogCommand::run() {
  analysis::LogImportOptions o;
  o.levelM = levelM_;
  o.cellM = cellM_;
  o.crs = crs_;
  o.targetCrs = targetCrs_;
  if (fixes_) o.fixesPath = *fixes_;
  if (tide_) o.tidePath = *tide_;
  o.detectType = detectType_;
  o.followMode = followMode_;
  o.deadBandM = deadBandM_;
  o.filterWindow = filterWindow_;
  if (!origin_.empty()) {
    const auto comma = origin_.find(',');
    const auto x = comma == std::string::npos ? std::nullopt : parseDouble(origin_.substr(0, comma));
    const auto y = comma == std::string::npos ? std::nullopt : parseDouble(origin_.substr(comma + 1));
    if (!x || !y) throw UsageError("--origin is '" + origin_ + "', but should be X,Y in metres");
    o.origin = std::make_pair(*x, *y);
  }
  if (!zone_.empty()) {
    const auto z = analysis::parseZoneSpec(zone_);
    if (!z.runDir.empty()) throw UsageError("--zone is '" + zone_ + "', but should be N,S,E,W: four limits in metres");
    o.zone = z.zone;
  }
  emit(analysis::importVehicleLog(log_, output_, o));
  return 0;
}

void ExportLogCommand::setup(CLI::App& app) {
  app.add_option("run", runDir_, "The run directory (afm simulate -o or afm import-log -o)")->required();
  addOutputOption(app, "-o,--output", output_, "The vehicle log to write (CSV)")->required();
  app.add_option("--positions", positions_, "north,east (the local frame) or lon,lat (WGS 84)")
      ->check(oneOfCheck({"north,east", "lon,lat"}))
      ->capture_default_str();
  app.add_flag("--no-filtered-depth", noFiltered_,
               "Leave out filtered_depth_m, so that afm import-log filters the bottom depths itself");
  addJsonOption(app);
}

int ExportLogCommand::run() {
  analysis::LogExportOptions o;
  o.position = positions_ == "lon,lat" ? io::LogPosition::Geographic : io::LogPosition::Local;
  o.filteredDepth = !noFiltered_;
  const auto run = io::openRunDirectory(runDir_);
  emit(analysis::exportVehicleLog(run, output_, o));
  return 0;
}

}  // namespace afm::cli
