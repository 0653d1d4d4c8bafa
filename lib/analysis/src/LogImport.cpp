// afm import-log and afm export-log: a vehicle's log as a run directory, and back.
#include "afm/analysis/LogImport.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "afm/analysis/RunJudge.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/Units.hpp"
#include "afm/geo/Crs.hpp"
#include "afm/geo/CrsJson.hpp"
#include "afm/io/RunWriter.hpp"
#include "afm/mapping/Detector.hpp"

namespace afm::analysis {
namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

//! The row whose position lies farthest from the median north and east of the track.
std::size_t farthestFromMedian(const std::vector<double>& north, const std::vector<double>& east) {
  const double mn = median(north);
  const double me = median(east);
  std::size_t far = 0;
  double most = -1;
  for (std::size_t i = 0; i < north.size(); ++i) {
    const double d = std::hypot(north[i] - mn, east[i] - me);
    if (d > most) {
      most = d;
      far = i;
    }
  }
  return far;
}

//! Row i's position as the log gives it, and its time: "north 1e+05 m and east 200 m, logged at t = 999.6 s".
std::string loggedPosition(const io::VehicleLog& log, std::size_t i) {
  const io::VehicleLogRow& r = log.rows[i];
  std::string at;
  switch (log.position) {
    case io::LogPosition::Local:
      at = "north " + formatDouble(r.y) + " m and east " + formatDouble(r.x) + " m";
      break;
    case io::LogPosition::Geographic:
      at = "lon " + formatDouble(r.x) + " and lat " + formatDouble(r.y);
      break;
    case io::LogPosition::Projected:
      at = "x " + formatDouble(r.x) + " m and y " + formatDouble(r.y) + " m";
      break;
  }
  return at + ", is logged at t = " + formatDouble(r.t) + " s";
}

//! The working frame of a log and how its positions get there.
struct LogFrame {
  geo::LocalFrame frame;
  std::optional<geo::Transformer> toWorking;  //!< lon,lat / x,y → working CRS; none for north,east
  std::string originSource;
};

LogFrame logFrame(const io::VehicleLog& log, const LogImportOptions& o) {
  LogFrame f;
  if (log.position == io::LogPosition::Local) {
    if (o.targetCrs) {
      throw UsageError(option("target_srs") +
                       " applies to a log of lon,lat or x,y positions; a north,east log is in its own local "
                       "frame: give that frame's projected CRS with " +
                       option("crs"));
    }
    if (o.crs) {
      f.frame.crs = geo::Crs::fromUserText(*o.crs, option("crs"));
      if (!f.frame.crs.isProjected()) {
        throw UsageError(option("crs") + " '" + *o.crs +
                         "' is not a projected CRS; the north,east of a log are metres in a "
                         "projected CRS, e.g. a UTM zone such as EPSG:32615");
      }
    }
    f.frame.originX = o.origin ? o.origin->first : 0.0;
    f.frame.originY = o.origin ? o.origin->second : 0.0;
    f.originSource = o.origin ? option("origin") : "the log's own frame (0, 0)";
    return f;
  }
  geo::Crs source;
  if (log.position == io::LogPosition::Geographic) {
    source = geo::Crs::fromUserText(o.crs.value_or("EPSG:4326"), option("crs"));
    if (!source.isGeographic()) {
      throw UsageError(option("crs") + " '" + o.crs.value_or("") +
                       "' is not a geographic CRS, but the log gives lon,lat; give e.g. " + option("crs") +
                       " EPSG:4326, or name "
                       "the columns x,y for projected coordinates");
    }
  } else {
    if (!o.crs) {
      throw UsageError("the log gives x,y positions, whose CRS afm cannot guess; give it with " + option("crs") +
                       " (for example " + option("crs") + " EPSG:32615)");
    }
    source = geo::Crs::fromUserText(*o.crs, option("crs"));
    if (!source.isProjected()) {
      throw UsageError(option("crs") + " '" + *o.crs +
                       "' is not a projected CRS, but the log gives x,y in metres; name the "
                       "columns lon,lat for longitudes and latitudes");
    }
  }
  if (o.targetCrs) {
    f.frame.crs = geo::Crs::fromUserText(*o.targetCrs, option("target_srs"));
  } else if (log.position == io::LogPosition::Projected) {
    f.frame.crs = source;
  } else {
    std::vector<double> lon, lat;
    for (const auto& r : log.rows) {
      lon.push_back(r.x);
      lat.push_back(r.y);
    }
    f.frame.crs = geo::Crs::utmFor(median(lon), median(lat));
  }
  if (!f.frame.crs.isProjected()) {
    throw UsageError(option("target_srs") + " '" + o.targetCrs.value_or("") +
                     "' is not a projected CRS; afm works in metres, so give e.g. a UTM zone such as EPSG:32615");
  }
  f.toWorking.emplace(source, f.frame.crs);
  return f;
}

//! Transforms `x`, `y` (as the log gives them) into the local frame: east into x, north into y.
void toLocal(LogFrame& f, std::vector<double>& x, std::vector<double>& y, const std::string& what) {
  if (f.toWorking) f.toWorking->transform(x, y, what);
}

std::string lowerAscii(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct ImportFix {
  double t = 0, x = 0, y = 0, sigmaM = 0;
  std::string kind;
  std::size_t line = 0;  //!< of the fixes file, for messages
};

//! The fixes CSV of an import: t, the position as the log gives it, sigma_m, optional kind;
//! a run's own fixes.csv is such a file (io::readFixRows).
std::vector<ImportFix> readImportFixes(const fs::path& path, io::LogPosition position) {
  const std::string cols = io::logPositionColumns(position);
  const std::string a = cols.substr(0, cols.find(',')), b = cols.substr(cols.find(',') + 1);
  std::vector<ImportFix> out;
  for (const io::FixRow& r : io::readFixRows(path, a, b)) {
    ImportFix f;
    f.t = r.t;
    // north,east logs give (north, east): x is east.
    f.x = position == io::LogPosition::Local ? r.b : r.a;
    f.y = position == io::LogPosition::Local ? r.a : r.b;
    f.sigmaM = r.sigmaM;
    f.line = r.line;
    f.kind = r.kind;
    out.push_back(f);
  }
  return out;
}

//! The log's navigated position at `t` (linear between rows; rows at one time: the last).
std::pair<double, double> positionAt(const std::vector<double>& time, const std::vector<double>& north,
                                     const std::vector<double>& east, double t) {
  const auto it = std::upper_bound(time.begin(), time.end(), t);
  if (it == time.begin()) return {north.front(), east.front()};
  if (it == time.end()) return {north.back(), east.back()};
  const auto j = static_cast<std::size_t>(it - time.begin());
  const auto i = j - 1;
  const double w = (t - time[i]) / (time[j] - time[i]);
  return {north[i] + w * (north[j] - north[i]), east[i] + w * (east[j] - east[i])};
}

std::string missionScript(const fs::path& logPath, double durationS, const Zone& z, double cellM,
                          const mapping::DetectParams& d) {
  auto num = [](double v) { return formatDouble(v); };
  std::string s;
  s += "# Written by afm import-log from " + logPath.string() + ".\n";
  s += "# Not a mission that was flown: the mapping the log's pings were given (zone, cells and\n";
  s += "# detector of a trench_finder), which afm contour, correct-nav and the exports read.\n";
  s += "P_state: one\n";
  s += "behavior: mission_timer 1\n";
  s += "b_arg: time(s) " + num(std::max(1.0, std::ceil(durationS))) + "\n";
  s += "behavior: trench_finder 2\n";
  s += "b_arg: north_lim(m) " + num(z.north) + "\n";
  s += "b_arg: south_lim(m) " + num(z.south) + "\n";
  s += "b_arg: east_lim(m) " + num(z.east) + "\n";
  s += "b_arg: west_lim(m) " + num(z.west) + "\n";
  s += "b_arg: cell_size(m) " + num(cellM) + "\n";
  s += "b_arg: detect_thresh(m) " + num(d.threshM) + "\n";
  s += std::string("b_arg: detect_type(int) ") + mapping::detectTypeName(d.type) + "\n";
  s += "b_arg: dead_band(m) " + num(d.deadBandM) + "\n";
  s += std::string("b_arg: follow_mode(int) ") + mapping::followModeName(d.follow) + "\n";
  return s;
}

}  // namespace

std::vector<double> filteredBottomDepths(const io::VehicleLog& log, int window, const std::vector<double>& reduceM) {
  if (window < 1) {
    throw UsageError(option("filter_window") + " is " + std::to_string(window) +
                     ", but should be a whole number of at least 1");
  }
  const auto w = static_cast<std::size_t>(window);
  std::vector<double> ring(w, 0.0);
  std::size_t next = 0, count = 0;
  std::vector<double> out(log.rows.size(), std::nan(""));
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const auto& r = log.rows[i];
    if (std::isfinite(r.altitudeM)) {
      ring[next] = r.depthM + r.altitudeM - (reduceM.empty() ? 0.0 : reduceM[i]);
      next = (next + 1) % w;
      count = std::min(count + 1, w);
    }
    if (count > 0) {
      // Summed afresh each time (a window of a few pings): no running sum to drift.
      double sum = 0;
      for (std::size_t k = 0; k < count; ++k) sum += ring[(next + w - 1 - k) % w];
      out[i] = sum / static_cast<double>(count);
    }
  }
  return out;
}

nlohmann::json importVehicleLog(const fs::path& logPath, const fs::path& out, const LogImportOptions& o) {
  // Everything is read and checked before anything is written.
  io::checkRunOutput(out);
  if (!std::isfinite(o.levelM)) throw UsageError(option("level") + " is required: the depth of the feature to map (m)");
  if (o.levelM < 0) {
    throw UsageError(option("level") + " is " + formatDouble(o.levelM) +
                     ", but should be a depth of at least 0 (m, positive down), as a mission's detect_thresh is");
  }
  if (!(o.cellM > 0) || !std::isfinite(o.cellM)) {
    throw UsageError(option("cell_size_m") + " is " + formatDouble(o.cellM) +
                     ", but should be a number greater than 0");
  }
  mapping::DetectParams detect;
  detect.type = mapping::parseDetectType(lowerAscii(o.detectType));
  detect.follow = mapping::parseFollowMode(lowerAscii(o.followMode));
  detect.threshM = o.levelM;
  detect.deadBandM = o.deadBandM;
  if (detect.type == mapping::DetectType::DepthRange) {
    throw UsageError(option("detect_type") +
                     " depth_range needs a second threshold, which afm import-log does not take; give "
                     "contour, depth, slope, contour_or_slope or depth_and_slope");
  }
  const io::VehicleLog log = io::readVehicleLog(logPath);
  LogFrame lf = logFrame(log, o);
  const std::size_t n = log.rows.size();
  std::vector<double> x(n), y(n), time(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = log.rows[i].x;
    y[i] = log.rows[i].y;
  }
  toLocal(lf, x, y, logPath.string());
  if (lf.toWorking && !o.origin) {
    const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
    const auto [ylo, yhi] = std::minmax_element(y.begin(), y.end());
    lf.frame.originX = std::round((*xlo + *xhi) / 2 / 100) * 100;
    lf.frame.originY = std::round((*ylo + *yhi) / 2 / 100) * 100;
    lf.originSource = "the centre of the track's bounding box, rounded to 100 m";
  } else if (lf.toWorking) {
    lf.frame.originX = o.origin->first;
    lf.frame.originY = o.origin->second;
    lf.originSource = option("origin");
  }
  const double t0 = log.rows.front().t;
  std::vector<double> north(n), east(n);
  for (std::size_t i = 0; i < n; ++i) {
    time[i] = log.rows[i].t - t0;
    // A north,east log is in the local frame already; the others are in the working CRS now.
    east[i] = lf.toWorking ? lf.frame.toEast(x[i]) : x[i];
    north[i] = lf.toWorking ? lf.frame.toNorth(y[i]) : y[i];
  }
  const double duration = time.back();

  // The tide: the water's height above the chart datum at each row, which every depth loses.
  std::vector<double> tideM;
  nlohmann::json tideReport;
  if (o.tidePath) {
    const std::vector<io::TideRow> tide = io::readTideRows(*o.tidePath);
    const double first = log.rows.front().t, last = log.rows.back().t;
    if (first < tide.front().t || last > tide.back().t) {
      throw GeometryError(o.tidePath->string() + ": its heights span t = " + formatDouble(tide.front().t) + " to " +
                          formatDouble(tide.back().t) + " s, but the log " + logPath.string() +
                          " runs from t = " + formatDouble(first) + " to " + formatDouble(last) +
                          " s; give heights over the whole log, on the log's clock");
    }
    tideM.resize(n);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = log.rows[i].t;
      while (k + 2 < tide.size() && tide[k + 1].t < t) ++k;
      const io::TideRow& a = tide[k];
      const io::TideRow& b = tide[k + 1];
      tideM[i] = a.heightM + (t - a.t) / (b.t - a.t) * (b.heightM - a.heightM);
    }
    const auto [lo, hi] = std::minmax_element(tideM.begin(), tideM.end());
    tideReport = {{"file", o.tidePath->string()},
                  {"rows", tide.size()},
                  {"height_min_m", roundDecimals(*lo, 3)},
                  {"height_max_m", roundDecimals(*hi, 3)}};
  }
  const auto reduce = [&](std::size_t i) { return tideM.empty() ? 0.0 : tideM[i]; };

  // The fixes, on the run's clock and in its frame.
  std::vector<ImportFix> fixes;
  if (o.fixesPath) {
    fixes = readImportFixes(*o.fixesPath, log.position);
    std::vector<double> fx, fy;
    for (const auto& f : fixes) {
      fx.push_back(f.x);
      fy.push_back(f.y);
    }
    toLocal(lf, fx, fy, o.fixesPath->string());
    // A fix up to one logging interval beyond either end is taken at that end, its σ grown by
    // how far the vehicle moved in between (the log's speed there): a vehicle's log ends with
    // its last row, and the recovery fix comes as the mission ends, a row later.
    std::vector<double> steps;
    for (std::size_t i = 1; i < log.rows.size(); ++i) {
      if (log.rows[i].t > log.rows[i - 1].t) steps.push_back(log.rows[i].t - log.rows[i - 1].t);
    }
    const double step = steps.empty() ? 0.0 : median(steps);
    const double t1 = log.rows.back().t;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      auto& f = fixes[i];
      if (f.t < t0 - step || f.t > t1 + step) {
        throw GeometryError(o.fixesPath->string() + ":" + std::to_string(f.line) + ": the fix at " + formatDouble(f.t) +
                            " s lies outside the log's time span " + formatDouble(t0) + "–" + formatDouble(t1) +
                            " s by more than its logging interval of " + formatDouble(roundDecimals(step, 3)) +
                            " s; give fixes within it, on the log's clock");
      }
      const double at = std::clamp(f.t, t0, t1);
      const double speed = std::abs(f.t < t0 ? log.rows.front().speedMps : log.rows.back().speedMps);
      if (at != f.t) f.sigmaM = std::hypot(f.sigmaM, std::isfinite(speed) ? speed * (f.t - at) : 0.0);
      f.t = at - t0;
      f.x = lf.toWorking ? lf.frame.toEast(fx[i]) : fx[i];
      f.y = lf.toWorking ? lf.frame.toNorth(fy[i]) : fy[i];
    }
  }

  // The zone: given, or the track's bounding box in whole cells.
  Zone zone;
  std::string zoneSource;
  mapping::GridNames gridNames{"the " + option("zone"), "a smaller " + option("zone"), option("cell_size_m"), {}};
  if (o.zone) {
    zone = *o.zone;
    zoneSource = option("zone");
    if (!(zone.north > zone.south) || !(zone.east > zone.west)) {
      throw UsageError(option("zone") + " is north " + formatDouble(zone.north) + ", south " +
                       formatDouble(zone.south) + ", east " + formatDouble(zone.east) + ", west " +
                       formatDouble(zone.west) + ": north should be greater than south and east greater than west");
    }
  } else {
    const auto [nlo, nhi] = std::minmax_element(north.begin(), north.end());
    const auto [elo, ehi] = std::minmax_element(east.begin(), east.end());
    const auto box = [nlo = *nlo, nhi = *nhi, elo = *elo, ehi = *ehi](double c) {
      Zone z;
      z.south = std::floor(nlo / c) * c;
      z.west = std::floor(elo / c) * c;
      z.north = std::max(std::ceil(nhi / c) * c, z.south + c);
      z.east = std::max(std::ceil(ehi / c) * c, z.west + c);
      return z;
    };
    zone = box(o.cellM);
    zoneSource = "the track's bounding box, in whole cells";
    // One stray position makes the box, and so the grid, huge: name it in the refusal.
    gridNames.zone = "the track's bounding box";
    gridNames.zoneFix = "the area to map with " + option("zone") + " (the position farthest from the track's median, " +
                        loggedPosition(log, farthestFromMedian(north, east)) + ")";
    gridNames.zoneAt = box;
  }
  mapping::PingMapper mapper(zone, o.cellM, detect, gridNames);

  const std::vector<double> filtered =
      log.hasFilteredDepth ? std::vector<double>{} : filteredBottomDepths(log, o.filterWindow, tideM);

  io::RunWriter w(out, missionScript(logPath, duration, zone, o.cellM, detect));
  double pathM = 0;
  std::size_t returns = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& r = log.rows[i];
    if (i > 0) pathM += std::hypot(north[i] - north[i - 1], east[i] - east[i - 1]);
    const bool ret = std::isfinite(r.altitudeM);
    returns += ret ? 1 : 0;
    // Below the chart datum with a tide file: the vehicle's depth and the bottom's less the
    // water's height (the depth sensor's reading stays as logged in track.csv).
    const double depth = r.depthM - reduce(i);
    const double bottom = ret ? depth + r.altitudeM : std::nan("");
    const double fd = log.hasFilteredDepth ? r.filteredDepthM - reduce(i) : filtered[i];
    const double heading = wrap360(r.headingDeg);
    io::TrackRecord tr;
    tr.t = time[i];
    tr.north = tr.east = tr.depth = tr.headingDeg = tr.speedMps = std::nan("");
    // The attitude sensor's pitch, as a simulated run's track holds it: afm correct-nav
    // projects the logged speed onto the horizontal with it. Without the column, level.
    tr.pitchDeg = log.hasPitch ? r.pitchDeg : std::nan("");
    tr.navNorth = north[i];
    tr.navEast = east[i];
    tr.navHeadingDeg = heading;
    tr.navErrorM = std::nan("");
    tr.altitudeM = r.altitudeM;
    tr.bottomDepthM = bottom;
    tr.state = "log";
    tr.compassDeg = heading;
    tr.speedLogMps = r.speedMps;
    tr.depthSensorM = r.depthM;
    w.track(tr);
    const double slant = ret ? r.altitudeM / std::cos(degToRad(r.pitchDeg)) : std::nan("");
    w.ping({time[i], std::nan(""), std::nan(""), north[i], east[i], depth, r.pitchDeg, ret ? "valid" : "no_return",
            slant, bottom, fd});
    mapper.add({time[i], north[i], east[i], bottom, fd});
  }
  for (const auto& f : fixes) {
    io::FixRecord fr;
    fr.t = f.t;
    fr.kind = f.kind;
    fr.status = "ok";
    fr.north = f.y;
    fr.east = f.x;
    fr.trueNorth = fr.trueEast = std::nan("");
    const auto [pn, pe] = positionAt(time, north, east, f.t);
    fr.priorNorth = pn;
    fr.priorEast = pe;
    fr.errorM = std::nan("");
    fr.priorErrorM = std::nan("");
    fr.residualM = std::nan("");
    fr.beacons = 0;
    fr.sigmaM = f.sigmaM;
    w.fix(fr);
  }

  io::RunSummary s;
  s.missionName = logPath.stem().string();
  s.missionPath = logPath.string();
  s.missionHash = hashFile(logPath);
  s.frame = lf.frame;
  io::ImportedLog imp;
  imp.logPath = logPath.string();
  imp.logHash = s.missionHash;
  imp.positions = io::logPositionColumns(log.position);
  imp.fixesPath = o.fixesPath ? o.fixesPath->string() : std::string();
  imp.tidePath = o.tidePath ? o.tidePath->string() : std::string();
  imp.rows = n;
  imp.timeOffsetS = t0;
  imp.filter = log.hasFilteredDepth
                   ? "log"
                   : "moving window of " + std::to_string(o.filterWindow) + (o.filterWindow == 1 ? " ping" : " pings");
  s.imported = imp;
  s.metrics = {{"duration_s", duration},
               {"path_length_m", pathM},
               {"pings", n},
               {"returns", returns},
               {"fixes", fixes.size()},
               {"feature", {{"level_m", o.levelM}, {"mode", mapping::followModeName(detect.follow)}}}};
  const auto hits = hitRecords(mapper.hits(), {});
  const nlohmann::json written = w.finish(s, &mapper.maps(), "trench_finder", hits);

  nlohmann::json report;
  report["log"] = logPath.string();
  report["output"] = out.string();
  report["positions"] = imp.positions;
  report["rows"] = n;
  report["returns"] = returns;
  report["fixes"] = fixes.size();
  report["duration_s"] = duration;
  report["time_offset_s"] = t0;
  report["path_length_m"] = pathM;
  report["filter"] = imp.filter;
  report["tide"] = tideReport;
  report["crs"] = geo::crsJson(lf.frame.crs);
  report["origin"] = {{"x", lf.frame.originX}, {"y", lf.frame.originY}, {"source", lf.originSource}};
  report["zone"] = {{"north_m", zone.north},
                    {"south_m", zone.south},
                    {"east_m", zone.east},
                    {"west_m", zone.west},
                    {"source", zoneSource}};
  report["detector"] = {{"level_m", o.levelM},
                        {"detect_type", mapping::detectTypeName(detect.type)},
                        {"follow_mode", mapping::followModeName(detect.follow)},
                        {"dead_band_m", detect.deadBandM}};
  report["mapping"] = written["mapping"];
  return report;
}

io::VehicleLog runVehicleLog(const io::RunDirectory& run, const LogExportOptions& o) {
  io::VehicleLog log;
  log.position = o.position;
  log.hasFilteredDepth = o.filteredDepth;
  log.hasPitch = true;
  std::optional<geo::Transformer> toLonLat;
  if (o.position == io::LogPosition::Geographic) {
    if (run.frame.crs.empty()) {
      throw UsageError("the run " + run.dir.string() +
                       " has no CRS, so its positions cannot be given as longitude and latitude; export them as "
                       "north,east");
    }
    toLonLat.emplace(run.frame.crs, geo::Crs::fromUserText("EPSG:4326", "EPSG:4326"));
  } else if (o.position != io::LogPosition::Local) {
    throw UsageError("afm export-log writes north,east or lon,lat positions");
  }
  const io::CsvTable track = run.track();
  const auto& tt = track.numbers("t");
  auto trackColumn = [&](const char* name) -> const std::vector<double>& {
    if (!track.has(name)) {
      throw ParseError(track.path().string() + " has no column '" + name +
                       "' (the sensors' readings, which afm simulate records since correct-nav exists); re-run afm "
                       "simulate");
    }
    return track.numbers(name);
  };
  const auto& compass = trackColumn("compass_deg");
  const auto& speed = trackColumn("speed_log_mps");
  const io::CsvTable pings = run.pings();
  const auto& t = pings.numbers("t");
  const auto& n = pings.numbers("nav_north");
  const auto& e = pings.numbers("nav_east");
  const auto& d = pings.numbers("depth");
  const auto& bd = pings.numbers("bottom_depth_m");
  const auto& fd = pings.numbers("filtered_depth_m");
  static const std::vector<double> kNone;
  const auto& pitch = pings.has("pitch_deg") ? pings.numbers("pitch_deg") : kNone;
  log.rows.reserve(pings.rows());
  for (std::size_t i = 0; i < pings.rows(); ++i) {
    if (!std::isfinite(n[i]) || !std::isfinite(e[i]) || !std::isfinite(d[i])) continue;
    io::VehicleLogRow r;
    r.t = t[i];
    r.x = run.frame.toX(e[i]);
    r.y = run.frame.toY(n[i]);
    if (o.position == io::LogPosition::Local) {
      r.x = e[i];
      r.y = n[i];
    }
    // The track's readings at the ping: linear in time between rows, the heading along the
    // shorter arc.
    const auto it = std::upper_bound(tt.begin(), tt.end(), t[i]);
    std::size_t a = it == tt.begin() ? 0 : static_cast<std::size_t>(it - tt.begin()) - 1;
    std::size_t b = std::min(a + 1, tt.size() - 1);
    const double wgt = b == a || !(tt[b] > tt[a]) ? 0.0 : std::clamp((t[i] - tt[a]) / (tt[b] - tt[a]), 0.0, 1.0);
    double dh = std::fmod(compass[b] - compass[a] + 540.0, 360.0) - 180.0;
    double h = std::fmod(compass[a] + wgt * dh + 360.0, 360.0);
    r.headingDeg = h;
    r.speedMps = speed[a] + wgt * (speed[b] - speed[a]);
    r.depthM = d[i];
    r.altitudeM = std::isfinite(bd[i]) ? std::max(0.0, bd[i] - d[i]) : std::nan("");
    r.filteredDepthM = fd[i];
    r.pitchDeg = pitch.empty() || !std::isfinite(pitch[i]) ? 0.0 : pitch[i];
    log.rows.push_back(r);
  }
  if (toLonLat) {
    std::vector<double> x, y;
    for (const auto& r : log.rows) {
      x.push_back(r.x);
      y.push_back(r.y);
    }
    toLonLat->transform(x, y, (run.dir / "pings.csv").string());
    for (std::size_t i = 0; i < log.rows.size(); ++i) {
      log.rows[i].x = x[i];
      log.rows[i].y = y[i];
    }
  }
  if (log.rows.empty()) {
    throw GeometryError("the run " + run.dir.string() + " has no ping with a navigated position; nothing to export");
  }
  return log;
}

nlohmann::json exportVehicleLog(const io::RunDirectory& run, const fs::path& out, const LogExportOptions& o) {
  const io::VehicleLog log = runVehicleLog(run, o);
  io::writeVehicleLog(out, log);
  std::size_t returns = 0;
  for (const auto& r : log.rows) returns += std::isfinite(r.altitudeM) ? 1 : 0;
  return {
      {"run", run.dir.string()},
      {"output", out.string()},
      {"positions", io::logPositionColumns(log.position)},
      {"rows", log.rows.size()},
      {"returns", returns},
      {"filtered_depth", log.hasFilteredDepth},
      {"crs", o.position == io::LogPosition::Geographic ? geo::crsJson(geo::Crs::fromUserText("EPSG:4326", "EPSG:4326"))
                                                        : geo::crsJson(run.frame.crs)}};
}

void requireSimulatedRun(const io::RunDirectory& run, const std::string& what, const std::string& advice) {
  if (!run.isImportedLog()) return;
  throw UsageError("the run " + run.dir.string() +
                   " was imported from a vehicle log (afm import-log) and has no truth (true track, terrain), which " +
                   what + " needs; " + advice);
}

}  // namespace afm::analysis
