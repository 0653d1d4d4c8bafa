#pragma once
//! `afm import-log` and `afm export-log`: a vehicle's own log (io/VehicleLog.hpp) turned into a
//! run directory that the product commands read (contour, correct-nav, export-geotiff,
//! export-vector, plot), with its maps built from its pings with trench_finder's detector and
//! cells; and a run directory's pings written back as such a log.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "afm/io/RunDirectory.hpp"
#include "afm/io/VehicleLog.hpp"
#include "afm/mapping/PingMapper.hpp"

namespace afm::analysis {

struct LogImportOptions {
  //! The CRS of the log's positions: required for x,y; default EPSG:4326 for lon,lat; for a
  //! north,east log the projected CRS of its local frame (none when not given).
  std::optional<std::string> crs;
  //! The projected working CRS of the run (lon,lat and x,y logs); default the CRS of x,y, or the
  //! WGS 84 / UTM zone of the median longitude and latitude.
  std::optional<std::string> targetCrs;
  //! The local origin (X, Y) in the working CRS. Default: (0, 0) for a north,east log, else the
  //! centre of the track's bounding box rounded to 100 m.
  std::optional<std::pair<double, double>> origin;
  //! An optional fixes CSV: t (the log's clock), the position as the log gives it (north,east,
  //! lon,lat or x,y, in the same CRS) and sigma_m; an optional text column kind.
  std::optional<std::filesystem::path> fixesPath;
  //! An optional tide CSV: t (the log's clock) and height_m, the water surface above the chart
  //! datum. Every bottom depth is reduced to the datum by the height at its time (linear
  //! between rows); the heights must span the log.
  std::optional<std::filesystem::path> tidePath;
  double levelM = std::numeric_limits<double>::quiet_NaN();  //!< the feature's depth (m), required
  double cellM = 10;                                         //!< map cell size (m)
  std::optional<Zone> zone;            //!< local frame; default: the track's bounding box in whole cells
  std::string detectType = "contour";  //!< trench_finder's detect_type
  std::string followMode = "contour";  //!< trench_finder's follow_mode
  double deadBandM = 0.02;             //!< trench_finder's dead_band (m)
  //! Pings in the moving-window filter of the bottom depth (afm simulate's sonar_filter_window),
  //! used when the log has no filtered_depth_m.
  int filterWindow = 5;
};

//! The moving-window filter of the bottom depth over a log's pings: after each ping the mean of
//! the last `window` bottom depths (depth_m + altitude_m, less `reduceM` of that row when given:
//! the tide's height) of pings with a return, NaN before the first; as afm simulate filters.
//! Throws UsageError for a window below 1.
std::vector<double> filteredBottomDepths(const io::VehicleLog& log, int window,
                                         const std::vector<double>& reduceM = {});

//! Reads the log at `logPath` and writes the run directory `out` (io::checkRunOutput rules):
//! track.csv (one row per log row, the logged position as the navigated one, no truth),
//! pings.csv (status `valid` with an altitude, `no_return` without), fixes.csv (the fixes
//! file's, status ok), an empty events.jsonl, a mission.msn holding the mapping as a
//! trench_finder (zone, cells, detector) under a mission_timer of the log's length, the maps,
//! cells.csv and hits.csv, and summary.json with `imported`. Times become seconds since the
//! log's first row; with a tide file, every bottom depth (track.csv, pings.csv, the maps) is
//! below the chart datum. Returns the report (rows, pings, returns, duration, CRS, origin and
//! where it came from, zone and where it came from, tide, mapping). Throws what readVehicleLog throws;
//! UsageError for bad options (no or non-finite level, a cell size ≤ 0, an empty zone, a
//! geographic working CRS, an unknown detect type or follow mode); CrsError for a CRS that
//! cannot be read or applied; ParseError for a malformed fixes or tide file; GeometryError for
//! a fix outside the log's time span, tide heights that do not span it, or a track of one
//! point and no zone. Nothing is written unless
//! everything succeeds.
nlohmann::json importVehicleLog(const std::filesystem::path& logPath, const std::filesystem::path& out,
                                const LogImportOptions& options);

struct LogExportOptions {
  io::LogPosition position = io::LogPosition::Local;  //!< Local or Geographic (WGS 84 lon,lat)
  bool filteredDepth = true;                          //!< write the pings' filtered_depth_m
};

//! The pings of `run` as a vehicle log: t, the navigated position (local, or WGS 84 longitude and
//! latitude from the run's CRS), the compass heading and speed-log speed of track.csv
//! interpolated to the ping, depth_m, altitude_m (bottom_depth_m − depth where the ping has a
//! bottom depth), pitch_deg and, with `filteredDepth`, filtered_depth_m.
//! The pings of a run imported with a tide file hold depths below the chart datum, so the log
//! written is reduced already: imported again without a tide file, it gives the same maps.
//! Throws UsageError for Geographic on a run without a CRS, IoError/ParseError for missing or
//! malformed files.
io::VehicleLog runVehicleLog(const io::RunDirectory& run, const LogExportOptions& options);

//! runVehicleLog written to `out` atomically; returns the report (rows, returns, positions).
nlohmann::json exportVehicleLog(const io::RunDirectory& run, const std::filesystem::path& out,
                                const LogExportOptions& options);

//! Refuses a run made from a vehicle log where `what` needs the truth: throws UsageError "the run
//! DIR was imported from a vehicle log (afm import-log) and has no truth (true track, terrain),
//! which WHAT needs; ADVICE". Does nothing for a simulated run.
void requireSimulatedRun(const io::RunDirectory& run, const std::string& what, const std::string& advice);

}  // namespace afm::analysis
