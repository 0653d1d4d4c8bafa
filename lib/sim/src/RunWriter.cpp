// The run directory: every post-processing command reads only these files (docs/formats.md).
#include <charconv>
#include <cmath>
#include <fstream>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/ReportRounding.hpp"
#include "afm/core/Units.hpp"
#include "afm/core/Version.hpp"
#include "afm/io/GeoTiff.hpp"
#include "afm/sim/Simulation.hpp"

namespace afm::sim {
namespace {
namespace fs = std::filesystem;

//! A CSV writer appending fixed-point numbers to a buffer (NaN → empty field).
class Csv {
 public:
  explicit Csv(const char* header) : buf_(header) { buf_ += '\n'; }
  Csv& num(double v, int decimals) {
    sep();
    if (std::isfinite(v)) {
      if (v == 0.0) v = 0.0;
      char tmp[64];
      auto [ptr, ec] = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::fixed, decimals);
      if (ec == std::errc()) {
        std::string_view s(tmp, static_cast<std::size_t>(ptr - tmp));
        if (s.front() == '-' && s.find_first_not_of("-0.") == std::string_view::npos) s.remove_prefix(1);
        buf_.append(s);
      }
    }
    return *this;
  }
  Csv& integer(long long v) {
    sep();
    buf_ += std::to_string(v);
    return *this;
  }
  Csv& text(std::string_view s) {
    sep();
    buf_.append(s);
    return *this;
  }
  void end() {
    buf_ += '\n';
    first_ = true;
  }
  [[nodiscard]] const std::string& str() const { return buf_; }
  void reserve(std::size_t n) { buf_.reserve(n); }

 private:
  void sep() {
    if (!first_) buf_ += ',';
    first_ = false;
  }
  std::string buf_;
  bool first_ = true;
};

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  if (!f) throw IoError("cannot create '" + p.string() + "'");
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
  if (!f) throw IoError("cannot write '" + p.string() + "': the disk may be full");
}

}  // namespace

nlohmann::json writeRunDirectory(const fs::path& dir, const mission::Mission& mission, const RunResult& run,
                                 const RunInputs& inputs, const terrain::TinTerrain& terrain) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    const bool isRun = fs::is_directory(dir, ec) && fs::exists(dir / "summary.json", ec);
    const bool isEmptyDir = fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
    if (!isRun && !isEmptyDir) {
      throw UsageError("'" + dir.string() +
                       "' exists and is not an afm run directory; give a new path, or remove it first");
    }
  }
  AtomicOutput out(dir);
  fs::create_directories(out.tempPath(), ec);
  if (ec) throw IoError("cannot create the run directory '" + dir.string() + "': " + ec.message());
  const fs::path tmp = out.tempPath();

  writeText(tmp / "mission.msn", mission.toScript());

  Csv track(
      "t,north,east,depth,heading_deg,pitch_deg,speed_mps,nav_north,nav_east,nav_heading_deg,nav_error_m,altitude_m,"
      "bottom_depth_m,grounded,state");
  track.reserve(run.track.size() * 120);
  for (const auto& r : run.track) {
    track.num(r.t, 1)
        .num(r.north, 3)
        .num(r.east, 3)
        .num(r.depth, 3)
        .num(radToDeg(r.headingRad), 2)
        .num(radToDeg(r.pitchRad), 2)
        .num(r.speedMps, 3)
        .num(r.navNorth, 3)
        .num(r.navEast, 3)
        .num(radToDeg(r.navHeadingRad), 2)
        .num(std::hypot(r.north - r.navNorth, r.east - r.navEast), 3)
        .num(r.altitudeM, 3)
        .num(r.bottomDepthM, 3)
        .integer(r.grounded ? 1 : 0)
        .text(run.states[r.state]);
    track.end();
  }
  writeText(tmp / "track.csv", track.str());

  Csv pings("t,north,east,nav_north,nav_east,depth,pitch_deg,status,slant_range_m,bottom_depth_m,filtered_depth_m");
  pings.reserve(run.pings.size() * 100);
  for (const auto& r : run.pings) {
    pings.num(r.t, 1)
        .num(r.north, 3)
        .num(r.east, 3)
        .num(r.navNorth, 3)
        .num(r.navEast, 3)
        .num(r.depthM, 3)
        .num(radToDeg(r.pitchRad), 2)
        .text(toString(r.status))
        .num(r.slantRangeM, 3)
        .num(r.bottomDepthM, 3)
        .num(r.filteredDepthM, 3);
    pings.end();
  }
  writeText(tmp / "pings.csv", pings.str());

  Csv fixes(
      "t,kind,status,north,east,true_north,true_east,prior_north,prior_east,error_m,prior_error_m,residual_m,beacons");
  for (const auto& r : run.fixes) {
    fixes.num(r.t, 1)
        .text(r.kind)
        .text(r.status)
        .num(r.north, 3)
        .num(r.east, 3)
        .num(r.trueNorth, 3)
        .num(r.trueEast, 3)
        .num(r.priorNorth, 3)
        .num(r.priorEast, 3)
        .num(std::hypot(r.north - r.trueNorth, r.east - r.trueEast), 3)
        .num(std::hypot(r.priorNorth - r.trueNorth, r.priorEast - r.trueEast), 3)
        .num(r.residualM, 3)
        .integer(r.beacons);
    fixes.end();
  }
  writeText(tmp / "fixes.csv", fixes.str());

  if (run.maps) {
    // The feature-hits curve (thesis figure 4-5): feature cells mapped, and true ones found.
    Csv hits("t,feature_cells,true_cells_found");
    std::size_t k = 0;
    long long found = 0;
    for (const auto& h : run.hits) {
      while (k < run.truthHits.size() && run.truthHits[k][0] <= h[0])
        found = static_cast<long long>(run.truthHits[k++][1]);
      hits.num(h[0], 1).integer(static_cast<long long>(h[1])).integer(found);
      hits.end();
    }
    writeText(tmp / "hits.csv", hits.str());
    // One GeoTIFF per map layer, in the map CRS.
    fs::create_directories(tmp / "maps");
    const auto& frame = terrain.tin().frame;
    const auto& maps = *run.maps;
    auto tif = [&](const char* name, std::vector<double> values, io::RasterType type, double nodata, const char* what,
                   std::string description, const char* unit) {
      io::RasterMeta meta;
      meta.layerName = name;
      meta.description = std::move(description);
      meta.unit = unit;
      meta.type = type;
      meta.nodata = nodata;
      meta.tags = {{"AFM_VERSION", version()},
                   {"AFM_LAYER", what},
                   {"AFM_CELL_SIZE_M", formatDouble(maps.spec().cellM)},
                   {"AFM_MISSION_HASH", inputs.missionHash}};
      io::writeGridGeoTiff(tmp / "maps" / (std::string(name) + ".tif"), maps.spec(), values, frame, meta);
    };
    auto asDouble = [](const std::vector<int>& v, bool zeroIsNone) {
      std::vector<double> d(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) d[i] = (zeroIsNone && v[i] == 0) ? std::nan("") : v[i];
      return d;
    };
    tif("visitation", asDouble(maps.visitCounts(), false), io::RasterType::UInt16, 65535, "pings per cell",
        "pings per cell (a count)", "");
    tif("feature", asDouble(maps.featureCounts(), false), io::RasterType::UInt16, 65535, "feature samples per cell",
        "feature samples per cell (a count)", "");
    tif("feature_depth", maps.featureMeanDepths(), io::RasterType::Float32, -9999,
        "mean depth of the feature samples (m)",
        io::depthBandDescription("mean depth of the feature samples per cell", frame.crs), "metre");
    tif("depth", maps.meanDepths(), io::RasterType::Float32, -9999, "mean filtered bottom depth (m)",
        io::depthBandDescription("mean filtered bottom depth per cell", frame.crs), "metre");
    tif("first_visit", maps.firstVisitTimes(), io::RasterType::Float32, -9999, "time of the first visit (s)",
        "time of the first visit, seconds since launch", "s");
    // Every visited or feature cell as a CSV row (row 0 = south): what afm metrics and the
    // contour of a run read back.
    const auto& spec = run.maps->spec();
    Csv cells(
        "row,col,north,east,visits,first_visit_s,feature_count,feature_mean_depth_m,first_feature_s,mean_depth_m");
    for (int r = 0; r < spec.rows; ++r) {
      for (int c = 0; c < spec.cols; ++c) {
        const mapping::Cell cell{r, c};
        if (run.maps->visits(cell) == 0 && !run.maps->isFeature(cell)) continue;
        const auto ctr = spec.centre(cell);
        cells.integer(r).integer(c).num(ctr.north, 2).num(ctr.east, 2).integer(run.maps->visits(cell));
        cells.num(run.maps->firstVisitS(cell), 1).integer(run.maps->featureCount(cell));
        cells.num(run.maps->featureMeanDepth(cell), 3)
            .num(run.maps->firstFeatureS(cell), 1)
            .num(run.maps->meanDepth(cell), 3);
        cells.end();
      }
    }
    writeText(tmp / "cells.csv", cells.str());
  }

  std::string ev;
  for (const auto& e : run.events) {
    nlohmann::json j = {{"t", roundDecimals(e.t, 3)}, {"source", e.source}, {"kind", e.kind}, {"detail", e.detail}};
    ev += j.dump();
    ev += '\n';
  }
  writeText(tmp / "events.jsonl", ev);

  const auto& frame = terrain.tin().frame;
  nlohmann::json summary;
  summary["afm_version"] = version();
  summary["mission"] = {{"name", mission.name}, {"path", inputs.missionPath}, {"hash", inputs.missionHash}};
  summary["terrain"] = {{"path", inputs.terrainPath}, {"hash", inputs.terrainHash}};
  summary["frame"] = {{"crs", frame.crs.name()},
                      {"crs_wkt", frame.crs.wkt()},
                      {"origin", {{"x", frame.originX}, {"y", frame.originY}}},
                      {"axes", "north = Y - origin.y, east = X - origin.x, depth positive down (m)"}};
  if (!frame.crs.authorityCode().empty()) summary["frame"]["crs_code"] = frame.crs.authorityCode();
  summary["seed"] = inputs.seed;
  summary["overrides"] = inputs.overrides;
  summary["unmodelled_keys"] = mission.unmodelledKeys();
  summary["behaviors"] = nlohmann::json::array();
  for (const auto& b : mission.behaviors) summary["behaviors"].push_back({{"type", b.type}, {"priority", b.priority}});
  summary["metrics"] = run.metrics;
  summary["files"] = {"mission.msn", "summary.json", "track.csv", "pings.csv", "fixes.csv", "events.jsonl"};
  if (run.maps) {
    const auto& spec = run.maps->spec();
    summary["mapping"] = {{"behavior", run.mapBehavior},
                          {"cell_size_m", spec.cellM},
                          {"rows", spec.rows},
                          {"cols", spec.cols},
                          {"south_m", spec.southM},
                          {"west_m", spec.westM},
                          {"cells_visited", run.maps->visitedCount()},
                          {"feature_cells", run.maps->featureCellCount()}};
    summary["files"].push_back("hits.csv");
    for (const char* m : {"maps/visitation.tif", "maps/feature.tif", "maps/feature_depth.tif", "maps/depth.tif",
                          "maps/first_visit.tif"}) {
      summary["files"].push_back(m);
    }
    summary["files"].push_back("cells.csv");
  }
  roundLengths(summary);  // the rule of every report: lengths to the millimetre
  writeText(tmp / "summary.json", summary.dump(2) + "\n");
  out.commit();
  return summary;
}

}  // namespace afm::sim
