// The run directory's one writer (docs/formats.md, "Run directory").
#include "afm/io/RunWriter.hpp"

#include <cmath>
#include <string_view>
#include <system_error>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/ReportRounding.hpp"
#include "afm/core/Version.hpp"
#include "afm/geo/CrsJson.hpp"
#include "afm/io/GeoTiff.hpp"

namespace afm::io {
namespace fs = std::filesystem;

namespace {

//! Rows formatted into a buffer: fixed-point numbers (NaN → empty field, no "-0").
class Csv {
 public:
  Csv& num(double v, int decimals) {
    sep();
    if (std::isfinite(v)) appendFixed(buf_, v, decimals);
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
  void line(std::string_view s) {
    buf_.append(s);
    buf_ += '\n';
  }
  void end() {
    buf_ += '\n';
    first_ = true;
  }
  std::string& buffer() { return buf_; }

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
  f.close();  // a short file sits in the stream's buffer until then; a full disk shows here
  if (!f) throw IoError("cannot write '" + p.string() + "': the disk may be full");
}

constexpr std::size_t kFlushBytes = 1 << 20;

}  // namespace

//! A file of the run written as it goes: rows gather in a buffer flushed to disk in blocks.
struct RunWriter::Table {
  Table(const fs::path& p, std::string_view header) : path(p), file(p, std::ios::binary | std::ios::trunc) {
    if (!file) throw IoError("cannot create '" + p.string() + "'");
    if (!header.empty()) csv.line(header);
  }
  void maybeFlush() {
    if (csv.buffer().size() >= kFlushBytes) flush();
  }
  void flush() {
    auto& b = csv.buffer();
    file.write(b.data(), static_cast<std::streamsize>(b.size()));
    if (!file) throw IoError("cannot write '" + path.string() + "': the disk may be full");
    b.clear();
  }
  void close() {
    flush();
    file.close();
    if (!file) throw IoError("cannot write '" + path.string() + "': the disk may be full");
  }
  fs::path path;
  std::ofstream file;
  Csv csv;
};

void checkRunOutput(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    const bool isRun = fs::is_directory(dir, ec) && fs::exists(dir / "summary.json", ec);
    const bool isEmptyDir = fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
    if (!isRun && !isEmptyDir) {
      throw UsageError("'" + dir.string() +
                       "' exists and is not an afm run directory; give a new path, or remove it first");
    }
  }
}

static fs::path checkedTarget(const fs::path& dir) {
  checkRunOutput(dir);
  return dir;
}

RunWriter::RunWriter(const fs::path& dir, const std::string& missionScript) : dir_(dir), out_(checkedTarget(dir)) {
  std::error_code ec;
  fs::create_directories(out_.tempPath(), ec);
  if (ec) throw IoError("cannot create the run directory '" + dir.string() + "': " + ec.message());
  const fs::path tmp = out_.tempPath();
  writeText(tmp / "mission.msn", missionScript);
  track_ = std::make_unique<Table>(
      tmp / "track.csv",
      "t,north,east,depth,heading_deg,pitch_deg,speed_mps,nav_north,nav_east,nav_heading_deg,nav_error_m,altitude_m,"
      "bottom_depth_m,grounded,state,compass_deg,speed_log_mps,depth_sensor_m");
  pings_ = std::make_unique<Table>(
      tmp / "pings.csv",
      "t,north,east,nav_north,nav_east,depth,pitch_deg,status,slant_range_m,bottom_depth_m,filtered_depth_m");
  fixes_ = std::make_unique<Table>(
      tmp / "fixes.csv",
      "t,kind,status,north,east,true_north,true_east,prior_north,prior_east,error_m,prior_error_m,residual_m,beacons,"
      "sigma_m");
  events_ = std::make_unique<Table>(tmp / "events.jsonl", "");
}

RunWriter::~RunWriter() = default;

void RunWriter::track(const TrackRecord& r) {
  track_->csv.num(r.t, 1)
      .num(r.north, 3)
      .num(r.east, 3)
      .num(r.depth, 3)
      .num(r.headingDeg, 2)
      .num(r.pitchDeg, 2)
      .num(r.speedMps, 3)
      .num(r.navNorth, 3)
      .num(r.navEast, 3)
      .num(r.navHeadingDeg, 2)
      .num(r.navErrorM, 3)
      .num(r.altitudeM, 3)
      .num(r.bottomDepthM, 3)
      .integer(r.grounded ? 1 : 0)
      .text(r.state)
      .num(r.compassDeg, 4)
      .num(r.speedLogMps, 4)
      .num(r.depthSensorM, 3)
      .end();
  track_->maybeFlush();
}

void RunWriter::ping(const PingRecord& r) {
  pings_->csv.num(r.t, 1)
      .num(r.north, 3)
      .num(r.east, 3)
      .num(r.navNorth, 3)
      .num(r.navEast, 3)
      .num(r.depthM, 3)
      .num(r.pitchDeg, 2)
      .text(r.status)
      .num(r.slantRangeM, 3)
      .num(r.bottomDepthM, 3)
      .num(r.filteredDepthM, 3)
      .end();
  pings_->maybeFlush();
}

void RunWriter::fix(const FixRecord& r) {
  fixes_->csv.num(r.t, 1)
      .text(r.kind)
      .text(r.status)
      .num(r.north, 3)
      .num(r.east, 3)
      .num(r.trueNorth, 3)
      .num(r.trueEast, 3)
      .num(r.priorNorth, 3)
      .num(r.priorEast, 3)
      .num(r.errorM, 3)
      .num(r.priorErrorM, 3)
      .num(r.residualM, 3)
      .integer(r.beacons)
      .num(r.sigmaM, 3)
      .end();
  fixes_->maybeFlush();
}

void RunWriter::event(const EventRecord& e) {
  const nlohmann::json j = {{"t", roundDecimals(e.t, 3)}, {"source", e.source}, {"kind", e.kind}, {"detail", e.detail}};
  events_->csv.line(j.dump());
  events_->maybeFlush();
}

std::vector<CellRecord> cellRecords(const mapping::GridMaps& maps) {
  std::vector<CellRecord> out;
  const auto& spec = maps.spec();
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c) {
      const mapping::Cell cell{r, c};
      if (maps.visits(cell) == 0 && !maps.isFeature(cell)) continue;
      const auto ctr = spec.centre(cell);
      out.push_back({r, c, ctr.north, ctr.east, maps.visits(cell), maps.firstVisitS(cell), maps.featureCount(cell),
                     maps.featureMeanDepth(cell), maps.firstFeatureS(cell), maps.meanDepth(cell)});
    }
  }
  return out;
}

nlohmann::json RunWriter::finish(RunSummary& summary, const mapping::GridMaps* maps, const std::string& mapBehavior,
                                 const std::vector<HitRecord>& hits) {
  const fs::path tmp = out_.tempPath();
  for (auto* t : {track_.get(), pings_.get(), fixes_.get(), events_.get()}) t->close();
  if (maps != nullptr) {
    Csv h;
    h.line("t,feature_cells,true_cells_found");
    for (const auto& r : hits) h.num(r.t, 1).integer(r.featureCells).integer(r.trueCellsFound).end();
    writeText(tmp / "hits.csv", h.buffer());
    // One GeoTIFF per map layer, in the map CRS.
    fs::create_directories(tmp / "maps");
    auto tif = [&](const char* name, const std::vector<double>& values, RasterType type, double nodata,
                   const char* what, std::string description, const char* unit) {
      RasterMeta meta;
      meta.layerName = name;
      meta.description = std::move(description);
      meta.unit = unit;
      meta.type = type;
      meta.nodata = nodata;
      meta.tags = {{"AFM_VERSION", version()},
                   {"AFM_LAYER", what},
                   {"AFM_CELL_SIZE_M", formatDouble(maps->spec().cellM)},
                   {"AFM_MISSION_HASH", summary.missionHash}};
      writeGridGeoTiff(tmp / "maps" / (std::string(name) + ".tif"), maps->spec(), values, summary.frame, meta);
    };
    auto asDouble = [](const std::vector<int>& v) {
      std::vector<double> d(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) d[i] = v[i];
      return d;
    };
    const geo::Crs& crs = summary.frame.crs;
    tif("visitation", asDouble(maps->visitCounts()), RasterType::UInt16, 65535, "pings per cell",
        "pings per cell (a count)", "");
    tif("feature", asDouble(maps->featureCounts()), RasterType::UInt16, 65535, "feature samples per cell",
        "feature samples per cell (a count)", "");
    tif("feature_depth", maps->featureMeanDepths(), RasterType::Float32, -9999, "mean depth of the feature samples (m)",
        runDepthBandDescription("mean depth of the feature samples per cell", crs, summary.imported), "metre");
    tif("depth", maps->meanDepths(), RasterType::Float32, -9999, "mean filtered bottom depth (m)",
        runDepthBandDescription("mean filtered bottom depth per cell", crs, summary.imported), "metre");
    tif("first_visit", maps->firstVisitTimes(), RasterType::Float32, -9999, "time of the first visit (s)",
        "time of the first visit, seconds since launch", "s");
    Csv cells;
    cells.line(
        "row,col,north,east,visits,first_visit_s,feature_count,feature_mean_depth_m,first_feature_s,mean_depth_m");
    for (const auto& c : cellRecords(*maps)) {
      cells.integer(c.row).integer(c.col).num(c.north, 2).num(c.east, 2).integer(c.visits);
      cells.num(c.firstVisitS, 1).integer(c.featureCount);
      cells.num(c.featureMeanDepthM, 3).num(c.firstFeatureS, 1).num(c.meanDepthM, 3);
      cells.end();
    }
    writeText(tmp / "cells.csv", cells.buffer());
    summary.mapping = MappingSummary{mapBehavior, maps->spec(), maps->visitedCount(), maps->featureCellCount()};
  } else {
    summary.mapping.reset();
  }
  nlohmann::json j = summaryJson(summary);
  roundLengths(j);  // the rule of every report: lengths to the millimetre
  writeText(tmp / "summary.json", j.dump(2) + "\n");
  out_.commit();
  return j;
}

nlohmann::json summaryJson(const RunSummary& s) {
  const auto& frame = s.frame;
  nlohmann::json j;
  j["afm_version"] = version();
  j["mission"] = {{"name", s.missionName}, {"path", s.missionPath}, {"hash", s.missionHash}};
  j["terrain"] = {{"path", s.terrainPath}, {"hash", s.terrainHash}};
  j["frame"] = {{"crs", geo::crsJson(frame.crs)},
                {"origin", {{"x", frame.originX}, {"y", frame.originY}}},
                {"axes", "north = Y - origin.y, east = X - origin.x, depth positive down (m)"}};
  j["seed"] = s.seed;
  j["overrides"] = s.overrides;
  j["unmodelled_keys"] = s.unmodelledKeys;
  j["behaviors"] = nlohmann::json::array();
  for (const auto& b : s.behaviors) j["behaviors"].push_back({{"type", b.type}, {"priority", b.priority}});
  j["metrics"] = s.metrics;
  j["files"] = {"mission.msn", "summary.json", "track.csv", "pings.csv", "fixes.csv", "events.jsonl"};
  if (s.mapping) {
    const auto& m = *s.mapping;
    j["mapping"] = {{"behavior", m.behavior},
                    {"cell_size_m", m.grid.cellM},
                    {"rows", m.grid.rows},
                    {"cols", m.grid.cols},
                    {"south_m", m.grid.southM},
                    {"west_m", m.grid.westM},
                    {"cells_visited", m.cellsVisited},
                    {"feature_cells", m.featureCells}};
    j["files"].push_back("hits.csv");
    for (const char* f : {"maps/visitation.tif", "maps/feature.tif", "maps/feature_depth.tif", "maps/depth.tif",
                          "maps/first_visit.tif"}) {
      j["files"].push_back(f);
    }
    j["files"].push_back("cells.csv");
  }
  if (s.imported) {
    const auto& i = *s.imported;
    j["imported"] = {
        {"log", i.logPath},         {"log_hash", i.logHash},
        {"positions", i.positions}, {"fixes", i.fixesPath.empty() ? nlohmann::json() : nlohmann::json(i.fixesPath)},
        {"rows", i.rows},           {"time_offset_s", i.timeOffsetS},
        {"filter", i.filter},       {"tide", i.tidePath.empty() ? nlohmann::json() : nlohmann::json(i.tidePath)}};
  }
  return j;
}

std::optional<ImportedLog> importedLog(const nlohmann::json& s) {
  if (!s.is_object() || !s.contains("imported") || !s["imported"].is_object()) return std::nullopt;
  const auto& j = s["imported"];
  auto str = [&](const char* k) { return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string(); };
  ImportedLog i;
  i.logPath = str("log");
  i.logHash = str("log_hash");
  i.positions = str("positions");
  i.fixesPath = str("fixes");
  i.tidePath = str("tide");
  i.filter = str("filter");
  if (j.contains("rows") && j["rows"].is_number_unsigned()) i.rows = j["rows"].get<std::size_t>();
  if (j.contains("time_offset_s") && j["time_offset_s"].is_number()) i.timeOffsetS = j["time_offset_s"].get<double>();
  return i;
}

std::string runDepthBandDescription(const std::string& what, const geo::Crs& crs,
                                    const std::optional<ImportedLog>& imported) {
  if (!imported) return depthBandDescription(what, crs);
  if (imported->tidePath.empty()) {
    return what + " below the water surface when sounded (not reduced to a datum), metres, positive down";
  }
  if (crs.verticalName().empty()) return what + " below the chart datum of the tide heights, metres, positive down";
  return depthBandDescription(what, crs);
}

double RunBehavior::number(std::string_view name) const {
  const auto it = numbers.find(name);
  return it == numbers.end() ? std::nan("") : it->second;
}

std::optional<std::string> RunBehavior::choice(std::string_view name) const {
  const auto it = choices.find(name);
  if (it == choices.end()) return std::nullopt;
  return it->second;
}

std::vector<RunBehavior> readRunBehaviors(std::string_view script) {
  std::vector<RunBehavior> out;
  std::size_t pos = 0;
  while (pos < script.size()) {
    std::size_t end = script.find('\n', pos);
    if (end == std::string_view::npos) end = script.size();
    std::string_view line = trim(script.substr(pos, end - pos));
    pos = end + 1;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = trim(line.substr(0, hash));
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string_view key = trim(line.substr(0, colon));
    const std::string_view rest = trim(line.substr(colon + 1));
    const auto space = rest.find_first_of(" \t");
    const std::string_view name = rest.substr(0, space);
    const std::string_view value = space == std::string_view::npos ? std::string_view{} : trim(rest.substr(space));
    if (key == "behavior") {
      RunBehavior b;
      b.type = std::string(name);
      if (const auto p = parseDouble(value)) b.priority = static_cast<int>(*p);
      out.push_back(std::move(b));
    } else if (key == "b_arg" && !out.empty()) {
      const std::string_view bare = name.substr(0, name.find('('));
      if (const auto v = parseDouble(value)) {
        out.back().numbers[std::string(bare)] = *v;
      } else if (!value.empty()) {
        out.back().choices[std::string(bare)] = std::string(value);
      }
    }
  }
  return out;
}

std::optional<double> featureLevel(const nlohmann::json& s) {
  if (s.is_object() && s.contains("metrics") && s["metrics"].is_object() && s["metrics"].contains("feature") &&
      s["metrics"]["feature"].is_object() && s["metrics"]["feature"].contains("level_m") &&
      s["metrics"]["feature"]["level_m"].is_number()) {
    return s["metrics"]["feature"]["level_m"].get<double>();
  }
  return std::nullopt;
}

std::optional<std::string> featureMode(const nlohmann::json& s) {
  if (s.is_object() && s.contains("metrics") && s["metrics"].is_object() && s["metrics"].contains("feature") &&
      s["metrics"]["feature"].is_object() && s["metrics"]["feature"].contains("mode") &&
      s["metrics"]["feature"]["mode"].is_string()) {
    return s["metrics"]["feature"]["mode"].get<std::string>();
  }
  return std::nullopt;
}

}  // namespace afm::io
