#pragma once
//! The run directory as typed records (docs/formats.md, "Run directory"): one struct per row
//! of track.csv, pings.csv, fixes.csv, events.jsonl, hits.csv and cells.csv, and the
//! summary. The writer (RunWriter.hpp) and the reader (RunDirectory.hpp) speak these; the
//! simulator's own records are converted to them by whoever records a run to disk.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/geo/Crs.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::io {

//! One row of track.csv: the true and navigated pose at one instant, in the file's units.
struct TrackRecord {
  double t = 0, north = 0, east = 0, depth = 0;
  double headingDeg = 0, pitchDeg = 0, speedMps = 0;
  double navNorth = 0, navEast = 0, navHeadingDeg = 0;
  double navErrorM = 0;     //!< horizontal distance between the true and the navigated position
  double altitudeM = 0;     //!< NaN off the terrain
  double bottomDepthM = 0;  //!< NaN off the terrain
  bool grounded = false;
  std::string state;  //!< "behavior:state" in control of the heading, or "none"
  //! What the sensors read at this instant: the compass heading and the speed-log speed the
  //! navigator dead-reckoned with, and the depth sensor (each with its bias and noise).
  double compassDeg = 0, speedLogMps = 0, depthSensorM = 0;
};

//! One row of pings.csv.
struct PingRecord {
  double t = 0, north = 0, east = 0, navNorth = 0, navEast = 0, depthM = 0, pitchDeg = 0;
  std::string status;         //!< "valid", "no_return", …
  double slantRangeM = 0;     //!< NaN without a return
  double bottomDepthM = 0;    //!< NaN without a return
  double filteredDepthM = 0;  //!< NaN before any return
};

//! One row of fixes.csv.
struct FixRecord {
  double t = 0;
  std::string kind;    //!< "lbl", "gps_launch", "gps_surface", "gps_recovery"
  std::string status;  //!< "ok" or why the fix was refused
  double north = 0, east = 0, trueNorth = 0, trueEast = 0, priorNorth = 0, priorEast = 0;
  double errorM = 0, priorErrorM = 0, residualM = 0;
  int beacons = 0;
  double sigmaM = 0;  //!< 1σ per axis of the fix's position (NaN when unknown)
};

//! One line of events.jsonl.
struct EventRecord {
  double t = 0;
  std::string source;  //!< "sim" or a behavior's name
  std::string kind;
  std::string detail;
};

//! One row of hits.csv: the feature-hits curve, one point per newly mapped feature cell.
struct HitRecord {
  double t = 0;
  long long featureCells = 0;    //!< feature cells mapped so far
  long long trueCellsFound = 0;  //!< true feature cells among them so far
};

//! One row of cells.csv: a visited or feature cell of the run's maps (row 0 = south).
struct CellRecord {
  int row = 0, col = 0;
  double north = 0, east = 0;  //!< the cell's centre
  int visits = 0;
  double firstVisitS = 0;
  int featureCount = 0;
  double featureMeanDepthM = 0;  //!< NaN outside feature cells
  double firstFeatureS = 0;      //!< NaN outside feature cells
  double meanDepthM = 0;         //!< NaN without a depth
};

//! A behavior of mission.msn as afm simulate wrote it (every value in its key's canonical
//! unit): its type, priority, numeric arguments and the others (choices such as
//! detect_type, as written).
struct RunBehavior {
  std::string type;
  int priority = 0;
  std::map<std::string, double, std::less<>> numbers;
  std::map<std::string, std::string, std::less<>> choices;
  [[nodiscard]] bool has(std::string_view name) const { return numbers.find(name) != numbers.end(); }
  //! The argument, NaN when the script does not give it.
  [[nodiscard]] double number(std::string_view name) const;
  //! The non-numeric argument, nullopt when the script does not give it.
  [[nodiscard]] std::optional<std::string> choice(std::string_view name) const;
};

//! The behaviors of a mission script in afm's canonical form ("behavior: TYPE PRIORITY",
//! "b_arg: NAME(UNIT) VALUE"): a value that is a number goes to `numbers`, any other to
//! `choices`.
std::vector<RunBehavior> readRunBehaviors(std::string_view script);

//! summary.json `mapping`: the grid of the maps and who kept them.
struct MappingSummary {
  std::string behavior;
  mapping::GridSpec grid;
  std::size_t cellsVisited = 0;
  std::size_t featureCells = 0;
};

//! A behavior of the mission, as summary.json lists it.
struct BehaviorEntry {
  std::string type;
  int priority = 0;
};

//! summary.json `imported`: a run made from a vehicle's log by `afm import-log` rather than
//! flown by `afm simulate`. Such a run has no truth (no true track, no terrain).
struct ImportedLog {
  std::string logPath, logHash;  //!< the log as given, and its FNV-1a 64 hash
  std::string positions;         //!< how the log gave its positions: "north,east", "lon,lat" or "x,y"
  std::string fixesPath;         //!< the fixes file, "" when none
  std::string tidePath;          //!< the tide file the depths were reduced with, "" when none
  std::size_t rows = 0;          //!< rows of the log
  double timeOffsetS = 0;        //!< the log's time at the run's t = 0
  std::string filter;            //!< "log" (the log's filtered_depth_m) or "moving window of N pings"
};

//! summary.json: what was run, on what, and what came out.
struct RunSummary {
  std::string missionName, missionPath, missionHash;
  std::string terrainPath, terrainHash;
  geo::LocalFrame frame;
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;
  std::vector<std::string> unmodelledKeys;
  std::vector<BehaviorEntry> behaviors;
  //! The run's metrics: the simulator's (duration_s, path_length_m, navigation_error_m, pings,
  //! lbl, …) and, for a run with maps, `feature`, the map judged against the truth. An open
  //! set of figures that grows with the analyses, hence JSON.
  nlohmann::json metrics = nlohmann::json::object();
  std::optional<MappingSummary> mapping;
  std::optional<ImportedLog> imported;  //!< set for a run made by afm import-log
};

//! The summary as summary.json holds it (afm_version, mission, terrain, frame, seed,
//! overrides, unmodelled_keys, behaviors, metrics, files, mapping, and imported when set).
nlohmann::json summaryJson(const RunSummary& summary);

//! summary.json `imported` read back; nullopt for a simulated run.
std::optional<ImportedLog> importedLog(const nlohmann::json& summary);

//! GeoTiff.hpp's depthBandDescription for a run's depth layer, but for a run made by afm import-log from a
//! vehicle's log (`imported`): without a tide file its depths are below the water surface when
//! each was sounded, "WHAT below the water surface when sounded (not reduced to a datum), metres,
//! positive down"; with one they are below the datum the tide heights refer to, `crs`'s vertical
//! datum when it names one, else "WHAT below the chart datum of the tide heights, metres,
//! positive down".
std::string runDepthBandDescription(const std::string& what, const geo::Crs& crs,
                                    const std::optional<ImportedLog>& imported);

//! The feature level of a summary.json (metrics.feature.level_m), when it has one.
std::optional<double> featureLevel(const nlohmann::json& summary);
//! The feature mode of a summary.json (metrics.feature.mode), when it has one.
std::optional<std::string> featureMode(const nlohmann::json& summary);

}  // namespace afm::io
