#pragma once
//! Products of a run directory (docs/formats.md, "Run directory") for `afm contour RUN_DIR`
//! and `afm export-vector`: the isobath the vehicle mapped, and the run's track, pings, edgels,
//! fixes and search zone as vector layers in the map CRS.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/analysis/ContourRecon.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/mapping/PingMapper.hpp"

namespace afm::analysis {

//! The level to contour and where it came from.
struct LevelChoice {
  double levelM = 0;
  //! option("level") (the level given), "summary.json metrics.feature.level_m" or
  //! "mission.msn trench_finder detect_thresh"
  std::string source;
};

//! `given` when set; otherwise the run's feature level (summary.json metrics.feature.level_m),
//! otherwise the detect_thresh of the trench_finder in mission.msn; nullopt when none is known.
std::optional<LevelChoice> runLevel(const io::RunDirectory& run, std::optional<double> given);

//! The pings of pings.csv with status `valid` and a finite filtered depth, at their navigated
//! positions, in file (time) order.
std::vector<PingSample> validPings(const io::RunDirectory& run);

//! Every ping of pings.csv as the mapper takes it (time, navigated position, the ping's own
//! depth and the filtered depth, NaN where missing), in file order.
std::vector<mapping::PingSample> mapperPings(const io::RunDirectory& run);

//! The detector of `behavior` (its detect_type, dead_band, follow_mode, detect_thresh2 and
//! slope_thresh, each at the mapper's default when not given), at `levelM`; the default
//! contour detector when `behavior` is null.
mapping::DetectParams runDetector(const io::RunBehavior* behavior, double levelM);

//! The map grid of summary.json `mapping` (io::runGrid); throws UsageError (saying the run
//! has no maps and that the edgel method works without them) when there is none, ParseError
//! for a bad key.
mapping::GridSpec gridForContours(const io::RunDirectory& run);

//! The cell size of the run's maps (m), nullopt for a run without maps: what
//! defaultEdgelLinkM() and defaultEdgelPairM() take.
std::optional<double> runCellM(const io::RunDirectory& run);

//! Mean depths of cells.csv on `grid`, row-major, NaN for unvisited cells. Throws ParseError
//! naming the line for a row or column outside the grid.
std::vector<double> runCellDepths(const io::RunDirectory& run, const mapping::GridSpec& grid);

enum class ReconMethod { Edgels, Grid, Both };
//! "edgels", "grid" or "both"; throws UsageError otherwise.
ReconMethod parseReconMethod(const std::string& name);

struct RunContourOptions {
  std::optional<double> levelM;  //!< required when runLevel() finds none
  ReconMethod method = ReconMethod::Edgels;
  //! The longest link between edgels and pair of pings of one (both, when given); default:
  //! defaultEdgelLinkM() and defaultEdgelPairM() of the run's cells.
  std::optional<double> maxGapM;
};

struct RunContour {
  LevelChoice level;
  ReconMethod method = ReconMethod::Edgels;
  double maxGapM = 0;      //!< the longest link between two edgels of a line
  double maxPairGapM = 0;  //!< the longest pair of pings an edgel lies between
  std::size_t validPings = 0;
  std::size_t edgels = 0;          //!< found (edgel method)
  std::size_t isolatedEdgels = 0;  //!< left out: no other edgel within maxGapM
  std::vector<ReconLine> edgelLines;
  std::vector<ReconLine> gridLines;
};

//! Reconstructs the mapped isobath. Throws UsageError when no level is given or known,
//! GeometryError when the level lies outside the depths of the valid pings (or, for the grid
//! method, of the visited cells), IoError/ParseError for missing or malformed files.
RunContour reconstructRunContour(const io::RunDirectory& run, const RunContourOptions& options);

//! Writes the lines as layer `isobaths` (fields level, method, length_m, edgels, closed) in map
//! coordinates of the run's frame, to .gpkg or .geojson, atomically. The layer's description
//! names the run and its terrain hash, so `afm contour-compare` can tell a wrong truth TIN.
void writeRunContour(const std::filesystem::path& path, const io::RunDirectory& run, const RunContour& contour);

//! The JSON report of a reconstruction (without input and output paths).
nlohmann::json describeRunContour(const RunContour& contour);

//! The search zone of a run in the local frame: the limits of the first behavior with
//! north_lim, south_lim, east_lim and west_lim in mission.msn, else the extent of the map grid.
struct RunZone {
  double south = 0, north = 0, west = 0, east = 0;
  std::string source;
};
std::optional<RunZone> runZone(const io::RunDirectory& run);

//! What `afm export-vector` writes: the edgels' level (default: the run's) and whether the
//! pings layer is written (nullopt: yes, except to a KML file, where a placemark a ping would
//! make a file of tens of MB that Google Earth struggles with).
struct RunVectorOptions {
  std::optional<double> levelM;
  std::optional<bool> pings;
};

//! The layers of `afm export-vector` for `output` (its extension decides the pings' default),
//! in map coordinates: track_true, track_nav (one line each, M = t), pings (see
//! RunVectorOptions), edgels (when a level is given or known), fixes, zone (when known), each
//! with its own style. `report` receives the feature count per layer and what was left out
//! and why.
std::vector<geo::VectorLayer> runVectorLayers(const io::RunDirectory& run, const std::filesystem::path& output,
                                              const RunVectorOptions& options, nlohmann::json& report);

}  // namespace afm::analysis
