// A vehicle's log as a CSV (docs/formats.md, "Vehicle log"): reader and writer.
#include "afm/io/VehicleLog.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <string_view>
#include <system_error>

#include "LineCursor.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::io {
namespace fs = std::filesystem;

const char* logPositionColumns(LogPosition p) {
  switch (p) {
    case LogPosition::Local:
      return "north,east";
    case LogPosition::Geographic:
      return "lon,lat";
    case LogPosition::Projected:
      return "x,y";
  }
  return "north,east";
}

namespace {

constexpr const char* kNeeds =
    "a vehicle log needs t, north and east (or lon and lat, or x and y), heading_deg, speed_mps, depth_m and "
    "altitude_m (docs/formats.md, \"Vehicle log\")";

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

}  // namespace

VehicleLog readVehicleLog(const fs::path& path) {
  const std::string all = readTextFile(path);
  const std::string file = path.string();
  VehicleLog log;
  detail::LineCursor lines(all);
  std::string_view line;
  if (!lines.nextNonBlank(line))
    throw ParseError(file + " is empty; it should start with a header line (" + kNeeds + ")");
  std::vector<std::string_view> fields;
  split(line, fields);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string name = lower(fields[i]);
    if (name.empty()) continue;
    if (!index.emplace(name, i).second) {
      std::string message = file + ":" + std::to_string(lines.lineNo());
      message += ": the header names the column '" + name + "' twice; give each column once";
      throw ParseError(message);
    }
  }
  const std::size_t headerLine = lines.lineNo();
  const std::size_t headerFields = fields.size();
  auto has = [&](const char* name) { return index.count(name) != 0; };
  auto missing = [&](const std::string& name) {
    return ParseError(file + ":" + std::to_string(headerLine) + ": the header has no column '" + name + "'; " + kNeeds);
  };
  // The position columns: exactly one of the three pairs.
  const std::array<std::pair<LogPosition, std::array<const char*, 2>>, 3> pairs = {
      {{LogPosition::Local, {"east", "north"}},
       {LogPosition::Geographic, {"lon", "lat"}},
       {LogPosition::Projected, {"x", "y"}}}};
  int found = 0;
  for (const auto& [kind, names] : pairs) {
    if (!has(names[0]) && !has(names[1])) continue;
    if (++found > 1) {
      throw ParseError(file + ":" + std::to_string(headerLine) +
                       ": the header gives the position twice (north/east, lon/lat, x/y: give one pair)");
    }
    for (const char* n : names) {
      if (!has(n)) throw missing(n);
    }
    log.position = kind;
  }
  if (found == 0) throw missing("north");
  const char* xName = pairs[static_cast<std::size_t>(log.position)].second[0];
  const char* yName = pairs[static_cast<std::size_t>(log.position)].second[1];
  for (const char* n : {"t", "heading_deg", "speed_mps", "depth_m", "altitude_m"}) {
    if (!has(n)) throw missing(n);
  }
  log.hasFilteredDepth = has("filtered_depth_m");
  log.hasPitch = has("pitch_deg");

  struct Column {
    const char* name;
    double VehicleLogRow::*field;
    bool mayBeEmpty;
  };
  std::vector<Column> columns = {{"t", &VehicleLogRow::t, false},
                                 {xName, &VehicleLogRow::x, false},
                                 {yName, &VehicleLogRow::y, false},
                                 {"heading_deg", &VehicleLogRow::headingDeg, false},
                                 {"speed_mps", &VehicleLogRow::speedMps, false},
                                 {"depth_m", &VehicleLogRow::depthM, false},
                                 {"altitude_m", &VehicleLogRow::altitudeM, true}};
  if (log.hasFilteredDepth) columns.push_back({"filtered_depth_m", &VehicleLogRow::filteredDepthM, true});
  if (log.hasPitch) columns.push_back({"pitch_deg", &VehicleLogRow::pitchDeg, false});

  std::size_t lastLine = 0;
  while (lines.nextNonBlank(line)) {
    split(line, fields);
    const std::string where = file + ":" + std::to_string(lines.lineNo()) + ": ";
    if (fields.size() != headerFields) {
      throw ParseError(where + std::to_string(fields.size()) + " fields, but the header names " +
                       std::to_string(headerFields));
    }
    VehicleLogRow r;
    for (const auto& c : columns) {
      const std::size_t i = index.at(c.name);
      const std::string_view f = fields[i];
      if (f.empty() && c.mayBeEmpty) {
        r.*c.field = std::nan("");
        continue;
      }
      const auto v = parseDouble(f);
      if (!v || !std::isfinite(*v)) {
        throw ParseError(where + "column '" + c.name + "' is '" + std::string(f) + "', which is not a " +
                         (v ? "finite " : "") + "number" +
                         (c.mayBeEmpty ? " (leave it empty for a ping without a return)" : ""));
      }
      r.*c.field = *v;
    }
    if (!log.rows.empty() && r.t < log.rows.back().t) {
      throw ParseError(where + "t is " + formatDouble(r.t) + " s, earlier than " + formatDouble(log.rows.back().t) +
                       " s on line " + std::to_string(lastLine) +
                       ": the log's time goes backwards; sort it by time, or split it into logs of one mission");
    }
    if (r.altitudeM < 0) {
      throw ParseError(where + "altitude_m is " + formatDouble(r.altitudeM) +
                       ", but should be at least 0 m (the height above the bottom; empty for no return)");
    }
    // A longitude or latitude off the globe would fail later in the projection, far from its line.
    if (log.position == LogPosition::Geographic && (r.y < -90 || r.y > 90)) {
      throw ParseError(where + "lat is " + formatDouble(r.y) +
                       ", but a latitude lies within -90 to 90 degrees; are the lon and lat columns swapped?");
    }
    if (log.position == LogPosition::Geographic && (r.x < -180 || r.x > 360)) {
      throw ParseError(where + "lon is " + formatDouble(r.x) + ", but a longitude lies within -180 to 360 degrees");
    }
    log.rows.push_back(r);
    lastLine = lines.lineNo();
  }
  if (log.rows.empty()) throw ParseError(file + " has a header but no rows; a vehicle log needs at least one row");
  return log;
}

namespace {

//! A field of the log: empty for a value that is not finite.
void appendField(std::string& out, double v, int decimals) {
  if (std::isfinite(v)) appendFixed(out, v, decimals);
}

}  // namespace

void writeVehicleLog(const fs::path& path, const VehicleLog& log) {
  const bool geographic = log.position == LogPosition::Geographic;
  std::string out = "t,";
  // x, y in the order the header names them: north,east puts y first.
  const bool yFirst = log.position == LogPosition::Local;
  out += log.position == LogPosition::Local ? "north,east" : geographic ? "lon,lat" : "x,y";
  out += ",heading_deg,speed_mps,depth_m,altitude_m";
  if (log.hasFilteredDepth) out += ",filtered_depth_m";
  if (log.hasPitch) out += ",pitch_deg";
  out += '\n';
  const int posDecimals = geographic ? 9 : 3;
  for (const auto& r : log.rows) {
    appendField(out, r.t, 3);
    out += ',';
    appendField(out, yFirst ? r.y : r.x, posDecimals);
    out += ',';
    appendField(out, yFirst ? r.x : r.y, posDecimals);
    out += ',';
    appendField(out, r.headingDeg, 4);
    out += ',';
    appendField(out, r.speedMps, 4);
    out += ',';
    appendField(out, r.depthM, 3);
    out += ',';
    appendField(out, r.altitudeM, 3);
    if (log.hasFilteredDepth) {
      out += ',';
      appendField(out, r.filteredDepthM, 3);
    }
    if (log.hasPitch) {
      out += ',';
      appendField(out, r.pitchDeg, 2);
    }
    out += '\n';
  }
  writeFileAtomically(path, out);
}

}  // namespace afm::io
