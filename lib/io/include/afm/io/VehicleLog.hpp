#pragma once
//! A vehicle's own log as a CSV (docs/formats.md, "Vehicle log"): one row per altimeter
//! ping, with the time, the navigated position, the compass heading, the speed-log speed, the
//! vehicle's depth and its altitude above the bottom. `afm import-log` reads it into a run
//! directory; `afm export-log` writes a run directory's pings as one.

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace afm::io {

//! How a log gives its positions: local north and east (m), longitude and latitude (degrees,
//! in a geographic CRS), or X and Y (m, in a projected CRS).
enum class LogPosition { Local, Geographic, Projected };

//! The header names of the position columns ("north,east", "lon,lat", "x,y").
const char* logPositionColumns(LogPosition p);

//! One row of a vehicle log.
struct VehicleLogRow {
  double t = 0;  //!< s since the log's start (any origin; it must not go backwards)
  //! The navigated position as logged: east and north (Local), longitude and latitude
  //! (Geographic, degrees) or X and Y (Projected, m).
  double x = 0, y = 0;
  double headingDeg = 0;                                        //!< the compass heading, clockwise from north (degrees)
  double speedMps = 0;                                          //!< the speed log's speed through the water (m/s)
  double depthM = 0;                                            //!< the vehicle's depth (m, positive down)
  double altitudeM = std::numeric_limits<double>::quiet_NaN();  //!< above the bottom (m); NaN: no return
  //! The vehicle's own filtered bottom depth (m); NaN when the log has none, or before any return.
  double filteredDepthM = std::numeric_limits<double>::quiet_NaN();
  double pitchDeg = 0;  //!< nose up positive (degrees); 0 when the log has none
};

struct VehicleLog {
  LogPosition position = LogPosition::Local;
  bool hasFilteredDepth = false;  //!< the log has a filtered_depth_m column
  bool hasPitch = false;          //!< the log has a pitch_deg column
  std::vector<VehicleLogRow> rows;
};

//! Reads a vehicle log. Columns are found by their header names, in any order, case ignored:
//! `t`, the position (`north`+`east`, `lon`+`lat` or `x`+`y`), `heading_deg`, `speed_mps`,
//! `depth_m`, `altitude_m`, and the optional `filtered_depth_m` and `pitch_deg`; other columns
//! are ignored. Throws IoError when the file cannot be read; ParseError naming the file (and the
//! line and column) for an empty file, a missing or repeated column, a line with another number
//! of fields, a field that is not a finite number (only altitude_m and filtered_depth_m may be
//! empty: no return), a negative altitude, or a time earlier than the line before.
VehicleLog readVehicleLog(const std::filesystem::path& path);

//! Writes `log` as a CSV that readVehicleLog reads back, atomically: times to the millisecond,
//! local and projected positions to the millimetre, longitudes and latitudes to 1e-9°.
void writeVehicleLog(const std::filesystem::path& path, const VehicleLog& log);

}  // namespace afm::io
