#include "afm/io/RunDirectory.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>

#include "LineCursor.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::io {

namespace fs = std::filesystem;

const std::vector<double>& CsvTable::numbers(const std::string& column) const {
  const auto it = numbers_.find(column);
  if (it == numbers_.end()) {
    throw ParseError(path_.string() + " has no numeric column '" + column + "'");
  }
  return it->second;
}

const std::vector<std::string>& CsvTable::text(const std::string& column) const {
  const auto it = text_.find(column);
  if (it == text_.end()) throw ParseError(path_.string() + " has no text column '" + column + "'");
  return it->second;
}

struct CsvReader {
  // With `numericOnly`, the columns it names are numbers and every other one is text;
  // without, the columns of `textColumns` are text and every other one a number.
  static CsvTable read(const fs::path& path, const std::set<std::string>& textColumns,
                       const std::vector<std::string>& required, const std::set<std::string>* numericOnly = nullptr) {
    // A missing or unreadable file, and a line over 1 MiB, are refused by readTextFile.
    const std::string all = readTextFile(path);

    CsvTable t;
    t.path_ = path;
    detail::LineCursor lines(all);
    auto split = [](std::string_view line, std::vector<std::string_view>& out) {
      out.clear();
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = line.find(',', start);
        if (comma == std::string_view::npos) {
          out.push_back(line.substr(start));
          return;
        }
        out.push_back(line.substr(start, comma - start));
        start = comma + 1;
      }
    };

    std::string_view line;
    if (!lines.next(line) || trim(line).empty())
      throw ParseError(path.string() + " is empty; it should start with a header line");
    std::vector<std::string_view> fields;
    split(line, fields);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string name(trim(fields[i]));
      // Two columns of one name would fill one list with both, and which is meant is
      // not known: refused, as the vehicle log's reader refuses it.
      if (!t.index_.emplace(name, i).second) {
        throw ParseError(path.string() + ":1: the header names the column '" + name + "' twice; give each column once");
      }
      t.header_.push_back(name);
    }
    for (const auto& r : required) {
      if (t.index_.count(r) == 0) {
        throw ParseError(path.string() + ":1: the header has no column '" + r + "'");
      }
    }
    const std::size_t n = t.header_.size();
    std::vector<std::vector<double>*> num(n, nullptr);
    std::vector<std::vector<std::string>*> txt(n, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      const bool text =
          numericOnly != nullptr ? numericOnly->count(t.header_[i]) == 0 : textColumns.count(t.header_[i]) != 0;
      if (text) {
        txt[i] = &t.text_[t.header_[i]];
      } else {
        num[i] = &t.numbers_[t.header_[i]];
      }
    }
    while (lines.next(line)) {
      if (line.empty()) continue;
      split(line, fields);
      if (fields.size() != n) {
        throw ParseError(path.string() + ":" + std::to_string(lines.lineNo()) + ": " + std::to_string(fields.size()) +
                         " fields, but the header names " + std::to_string(n));
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (txt[i] != nullptr) {
          txt[i]->emplace_back(fields[i]);
          continue;
        }
        const std::string_view f = trim(fields[i]);
        if (f.empty()) {
          num[i]->push_back(std::nan(""));
          continue;
        }
        const auto v = parseDouble(f);
        if (!v) {
          throw ParseError(path.string() + ":" + std::to_string(lines.lineNo()) + ": column '" + t.header_[i] +
                           "' is '" + std::string(f) + "', which is not a number");
        }
        num[i]->push_back(*v);
      }
      t.lines_.push_back(lines.lineNo());
      ++t.rows_;
    }
    return t;
  }
};

CsvTable readCsvTable(const fs::path& path, const std::set<std::string>& textColumns,
                      const std::vector<std::string>& required) {
  return CsvReader::read(path, textColumns, required);
}

CsvTable readCsvNumbers(const fs::path& path, const std::set<std::string>& numericColumns,
                        const std::vector<std::string>& required) {
  return CsvReader::read(path, {}, required, &numericColumns);
}

std::vector<FixRow> readFixRows(const fs::path& path, const std::string& a, const std::string& b) {
  const CsvTable f = readCsvNumbers(path, {"t", a, b, "sigma_m"});
  for (const std::string& c : {std::string("t"), a, b, std::string("sigma_m")}) {
    if (!f.has(c)) {
      throw ParseError(path.string() + ":1: the header has no column '" + c + "'; a fixes file needs t, " + a + ", " +
                       b + " and sigma_m, and may give kind (docs/formats.md)");
    }
  }
  const auto& t = f.numbers("t");
  const auto& va = f.numbers(a);
  const auto& vb = f.numbers(b);
  const auto& s = f.numbers("sigma_m");
  std::vector<FixRow> out;
  for (std::size_t i = 0; i < f.rows(); ++i) {
    if (f.has("status") && trim(f.text("status")[i]) != "ok") continue;
    const std::string where = path.string() + ":" + std::to_string(f.line(i)) + ": ";
    for (const auto& [name, v] : {std::pair{"t", t[i]}, {a.c_str(), va[i]}, {b.c_str(), vb[i]}, {"sigma_m", s[i]}}) {
      if (!std::isfinite(v)) throw ParseError(where + name + " is empty or not a finite number");
    }
    if (!(s[i] > 0)) {
      throw ParseError(where + "sigma_m is " + formatDouble(s[i]) + ", but should be greater than 0 (the fix's 1σ, m)");
    }
    const std::string kind = f.has("kind") ? std::string(trim(f.text("kind")[i])) : std::string();
    out.push_back({t[i], va[i], vb[i], s[i], kind.empty() ? std::string("fix") : kind, f.line(i)});
  }
  return out;
}

std::vector<TideRow> readTideRows(const fs::path& path) {
  const CsvTable f = readCsvNumbers(path, {"t", "height_m"});
  for (const char* c : {"t", "height_m"}) {
    if (!f.has(c)) {
      throw ParseError(path.string() + ":1: the header has no column '" + c +
                       "'; a tide file needs t (s, the log's clock) and height_m (m above the chart datum) "
                       "(docs/formats.md)");
    }
  }
  const auto& t = f.numbers("t");
  const auto& h = f.numbers("height_m");
  std::vector<TideRow> out;
  for (std::size_t i = 0; i < f.rows(); ++i) {
    const std::string where = path.string() + ":" + std::to_string(f.line(i)) + ": ";
    for (const auto& [name, v] : {std::pair{"t", t[i]}, {"height_m", h[i]}}) {
      if (!std::isfinite(v)) throw ParseError(where + name + " is empty or not a finite number");
    }
    if (!out.empty() && !(t[i] > out.back().t)) {
      throw ParseError(where + "t is " + formatDouble(t[i]) + " s, but should be later than the row before (" +
                       formatDouble(out.back().t) + " s): heights in time order, one per time");
    }
    out.push_back({t[i], h[i]});
  }
  if (out.size() < 2) {
    throw ParseError(path.string() + " has " + std::to_string(out.size()) + (out.size() == 1 ? " row" : " rows") +
                     " of heights, but a tide file needs at least two, spanning the log's time");
  }
  return out;
}

fs::path RunDirectory::file(const std::string& name) const {
  fs::path p = dir / name;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    throw IoError("the run directory " + dir.string() + " has no " + name +
                  "; give a complete run directory written by afm simulate or afm import-log");
  }
  return p;
}

CsvTable RunDirectory::track() const {
  return readCsvTable(file("track.csv"), {"state"},
                      {"t", "north", "east", "depth", "heading_deg", "nav_north", "nav_east", "nav_error_m",
                       "altitude_m", "bottom_depth_m", "state"});
}

CsvTable RunDirectory::pings() const {
  return readCsvTable(file("pings.csv"), {"status"},
                      {"t", "north", "east", "nav_north", "nav_east", "depth", "status", "slant_range_m",
                       "bottom_depth_m", "filtered_depth_m"});
}

CsvTable RunDirectory::fixes() const {
  return readCsvTable(file("fixes.csv"), {"kind", "status"},
                      {"t", "kind", "status", "north", "east", "true_north", "true_east", "error_m"});
}

namespace {

//! A numeric column of `t`, or a column of NaN (one per row) when the file leaves it out.
class Columns {
 public:
  explicit Columns(const CsvTable& t) : t_(t), none_(t.rows(), std::nan("")) {}
  [[nodiscard]] const std::vector<double>& operator()(const char* name) const {
    return t_.has(name) ? t_.numbers(name) : none_;
  }

 private:
  const CsvTable& t_;
  std::vector<double> none_;
};

}  // namespace

std::vector<TrackRecord> RunDirectory::trackRecords() const {
  const CsvTable t = track();
  const Columns c(t);
  const auto &time = c("t"), &north = c("north"), &east = c("east"), &depth = c("depth");
  const auto &heading = c("heading_deg"), &pitch = c("pitch_deg"), &speed = c("speed_mps");
  const auto &navNorth = c("nav_north"), &navEast = c("nav_east"), &navHeading = c("nav_heading_deg");
  const auto &navError = c("nav_error_m"), &altitude = c("altitude_m"), &bottom = c("bottom_depth_m");
  const auto &grounded = c("grounded"), &compass = c("compass_deg"), &speedLog = c("speed_log_mps");
  const auto& depthSensor = c("depth_sensor_m");
  const auto& state = t.text("state");
  std::vector<TrackRecord> out(t.rows());
  for (std::size_t i = 0; i < out.size(); ++i) {
    TrackRecord& r = out[i];
    r.t = time[i];
    r.north = north[i];
    r.east = east[i];
    r.depth = depth[i];
    r.headingDeg = heading[i];
    r.pitchDeg = pitch[i];
    r.speedMps = speed[i];
    r.navNorth = navNorth[i];
    r.navEast = navEast[i];
    r.navHeadingDeg = navHeading[i];
    r.navErrorM = navError[i];
    r.altitudeM = altitude[i];
    r.bottomDepthM = bottom[i];
    r.grounded = std::isfinite(grounded[i]) && grounded[i] != 0;
    r.state = state[i];
    r.compassDeg = compass[i];
    r.speedLogMps = speedLog[i];
    r.depthSensorM = depthSensor[i];
  }
  return out;
}

std::vector<PingRecord> RunDirectory::pingRecords() const {
  const CsvTable t = pings();
  const Columns c(t);
  const auto &time = c("t"), &north = c("north"), &east = c("east"), &navNorth = c("nav_north");
  const auto &navEast = c("nav_east"), &depth = c("depth"), &pitch = c("pitch_deg");
  const auto &slant = c("slant_range_m"), &bottom = c("bottom_depth_m"), &filtered = c("filtered_depth_m");
  const auto& status = t.text("status");
  std::vector<PingRecord> out(t.rows());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {time[i],  north[i],  east[i],  navNorth[i], navEast[i], depth[i],
              pitch[i], status[i], slant[i], bottom[i],   filtered[i]};
  }
  return out;
}

std::vector<FixRecord> RunDirectory::fixRecords() const {
  const CsvTable t = fixes();
  const Columns c(t);
  const auto &time = c("t"), &north = c("north"), &east = c("east"), &trueNorth = c("true_north");
  const auto &trueEast = c("true_east"), &priorNorth = c("prior_north"), &priorEast = c("prior_east");
  const auto &error = c("error_m"), &priorError = c("prior_error_m"), &residual = c("residual_m");
  const auto &beacons = c("beacons"), &sigma = c("sigma_m");
  const auto &kind = t.text("kind"), &status = t.text("status");
  std::vector<FixRecord> out(t.rows());
  for (std::size_t i = 0; i < out.size(); ++i) {
    FixRecord& r = out[i];
    r.t = time[i];
    r.kind = kind[i];
    r.status = status[i];
    r.north = north[i];
    r.east = east[i];
    r.trueNorth = trueNorth[i];
    r.trueEast = trueEast[i];
    r.priorNorth = priorNorth[i];
    r.priorEast = priorEast[i];
    r.errorM = error[i];
    r.priorErrorM = priorError[i];
    r.residualM = residual[i];
    r.beacons = std::isfinite(beacons[i]) ? static_cast<int>(beacons[i]) : 0;
    r.sigmaM = sigma[i];
  }
  return out;
}

std::vector<EventRecord> RunDirectory::events() const {
  const fs::path path = file("events.jsonl");
  const std::string all = readTextFile(path);
  detail::LineCursor lines(all);
  std::string_view line;
  std::vector<EventRecord> out;
  while (lines.next(line)) {
    if (trim(line).empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("t") || !j["t"].is_number()) {
      throw ParseError(path.string() + ":" + std::to_string(lines.lineNo()) + ": not a JSON object with a time 't'");
    }
    auto text = [&](const char* k) { return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : ""; };
    out.push_back({j["t"].get<double>(), text("source"), text("kind"), text("detail")});
  }
  return out;
}

std::optional<std::vector<RunBehavior>> RunDirectory::missionBehaviors() const {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "mission.msn", ec)) return std::nullopt;
  return readRunBehaviors(readTextFile(dir / "mission.msn"));
}

std::vector<CellRecord> RunDirectory::cells() const {
  const CsvTable t = readCsvTable(file("cells.csv"), {}, {"row", "col"});
  // The columns beyond row and col may be left out of a hand-made table: NaN, or 0 for counts.
  const Columns column(t);
  const auto& row = t.numbers("row");
  const auto& col = t.numbers("col");
  const auto& north = column("north");
  const auto& east = column("east");
  const auto& visits = column("visits");
  const auto& firstVisit = column("first_visit_s");
  const auto& features = column("feature_count");
  const auto& featureDepth = column("feature_mean_depth_m");
  const auto& firstFeature = column("first_feature_s");
  const auto& depth = column("mean_depth_m");
  auto whole = [&](double v, std::size_t i, const char* what) {
    if (!(std::isfinite(v) && std::floor(v) == v && std::abs(v) < 1e9)) {
      throw ParseError(t.path().string() + ":" + std::to_string(i + 2) + ": " + what + " is '" + formatDouble(v) +
                       "', but should be a whole number");
    }
    return static_cast<int>(v);
  };
  std::vector<CellRecord> out;
  out.reserve(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    CellRecord c;
    c.row = whole(row[i], i, "row");
    c.col = whole(col[i], i, "col");
    c.north = north[i];
    c.east = east[i];
    c.visits = std::isfinite(visits[i]) ? whole(visits[i], i, "visits") : 0;
    c.firstVisitS = firstVisit[i];
    c.featureCount = std::isfinite(features[i]) ? whole(features[i], i, "feature_count") : 0;
    c.featureMeanDepthM = featureDepth[i];
    c.firstFeatureS = firstFeature[i];
    c.meanDepthM = depth[i];
    out.push_back(c);
  }
  return out;
}

RunDirectory openRunDirectory(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw IoError(dir.string() + " is not a directory; give a run directory written by afm simulate or afm import-log");
  }
  RunDirectory run;
  run.dir = dir;
  const fs::path summaryPath = run.file("summary.json");
  const std::string summaryText = readFile(summaryPath);
  try {
    run.summary = nlohmann::json::parse(summaryText);
  } catch (const nlohmann::json::exception& e) {
    throw ParseError(summaryPath.string() + " is not valid JSON (" + e.what() + ")");
  }
  const auto& s = run.summary;
  // The frame's CRS: {"crs": {"wkt": …, …}} or null, as afm writes it; the older
  // {"crs": NAME, "crs_wkt": WKT} of earlier run directories is read too.
  const auto frameCrsWkt = [&]() -> std::optional<std::string> {
    if (!s.is_object() || !s.contains("frame") || !s["frame"].is_object()) return std::nullopt;
    const auto& f = s["frame"];
    if (f.contains("crs") && f["crs"].is_null()) return std::string();
    if (f.contains("crs") && f["crs"].is_object() && f["crs"].contains("wkt") && f["crs"]["wkt"].is_string()) {
      return f["crs"]["wkt"].get<std::string>();
    }
    if (f.contains("crs_wkt") && f["crs_wkt"].is_string()) return f["crs_wkt"].get<std::string>();
    return std::nullopt;
  };
  const auto crsWkt = frameCrsWkt();
  if (!crsWkt || !s["frame"].contains("origin") || !s["frame"]["origin"].contains("x") ||
      !s["frame"]["origin"].contains("y") || !s["frame"]["origin"]["x"].is_number() ||
      !s["frame"]["origin"]["y"].is_number()) {
    throw ParseError(summaryPath.string() + " has no frame with a crs and origin x, y");
  }
  const std::string& wkt = *crsWkt;
  if (!wkt.empty()) run.frame.crs = geo::Crs::fromWkt(wkt, summaryPath.string());
  run.frame.originX = s["frame"]["origin"]["x"].get<double>();
  run.frame.originY = s["frame"]["origin"]["y"].get<double>();
  if (s.contains("mission") && s["mission"].is_object() && s["mission"].contains("name") &&
      s["mission"]["name"].is_string()) {
    run.missionName = s["mission"]["name"].get<std::string>();
  }
  return run;
}

}  // namespace afm::io
