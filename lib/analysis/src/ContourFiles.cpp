// Reading contour lines from vector files and TINs, and comparing two such files.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>

#include "afm/analysis/ContourCompare.hpp"
#include "afm/analysis/RunProducts.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/Version.hpp"
#include "afm/geo/CrsJson.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::analysis {

namespace {

bool isTinPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".afmtin";
}

bool sameLevel(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b));
}

std::string listLevels(const std::vector<double>& levels) {
  std::string s;
  for (double l : levels) s += (s.empty() ? "" : ", ") + formatDouble(l);
  return s;
}

}  // namespace

std::vector<double> vectorLevels(const std::string& path) {
  if (isTinPath(path)) return {};
  std::set<double> levels;
  for (const auto& l : geo::readLines(path).lines) {
    const auto it = l.attributes.find("level");
    if (it != l.attributes.end() && l.isNumber.at("level") && std::isfinite(it->second.number)) {
      levels.insert(it->second.number);
    }
  }
  return {levels.begin(), levels.end()};
}

ContourSource loadContourSource(const std::string& path, double levelM, const std::string& method, const char* role) {
  ContourSource src;
  src.path = path;
  if (isTinPath(path)) {
    src.kind = "tin";
    auto tin = std::make_shared<terrain::Tin>(terrain::readTin(path));
    terrain::contourLevels(*tin, {levelM}, std::nullopt, true);  // throws when the level lies outside
    const auto frame = tin->frame;
    src.crs = frame.crs;
    src.frame = frame;
    for (const auto& iso : terrain::isolines(*tin, {levelM})) {
      Polyline p;
      for (const auto& q : iso.points) p.push_back({frame.toX(q.east), frame.toY(q.north)});
      src.lines.push_back(std::move(p));
    }
    auto surface = std::make_shared<terrain::TinTerrain>(std::move(*tin));
    src.depth = [surface, frame](double x, double y) {
      terrain::TerrainHint hint;
      return surface->depthAt(frame.toNorth(y), frame.toEast(x), hint);
    };
  } else {
    src.kind = "vector";
    auto set = geo::readLines(path);
    src.crs = set.crs;
    std::vector<const geo::ReadLine*> kept;
    std::set<double> levels;
    bool hasLevel = false;
    for (const auto& l : set.lines) {
      const auto it = l.attributes.find("level");
      if (it == l.attributes.end() || !l.isNumber.at("level")) {
        kept.push_back(&l);
        continue;
      }
      hasLevel = true;
      if (std::isfinite(it->second.number)) levels.insert(it->second.number);
      if (sameLevel(it->second.number, levelM)) kept.push_back(&l);
    }
    if (kept.empty()) {
      throw GeometryError(std::string("the ") + role + " '" + path + "' has no line at level " + formatDouble(levelM) +
                          " m" + (hasLevel ? " (its levels: " + listLevels({levels.begin(), levels.end()}) + ")" : "") +
                          "; give " + option("level") + " one of its levels");
    }
    std::set<std::string> methods;
    for (const auto* l : kept) {
      const auto it = l->attributes.find("method");
      if (it != l->attributes.end() && !l->isNumber.at("method")) methods.insert(it->second.text);
    }
    std::string chosen;
    if (methods.size() == 1) chosen = *methods.begin();
    if (methods.size() > 1) chosen = method.empty() ? "edgels" : method;
    if (!method.empty() && !methods.empty() && methods.count(method) == 0) {
      std::string names;
      for (const auto& m : methods) names += (names.empty() ? "" : ", ") + m;
      throw GeometryError(std::string("the ") + role + " '" + path + "' has no line of method '" + method +
                          "' at level " + formatDouble(levelM) + " m; its methods are: " + names);
    }
    src.method = chosen;
    for (const auto* l : kept) {
      if (!chosen.empty()) {
        const auto it = l->attributes.find("method");
        if (it == l->attributes.end() || it->second.text != chosen) continue;
      }
      Polyline p;
      for (const auto& q : l->points) p.push_back(q);
      src.lines.push_back(std::move(p));
    }
  }
  if (src.lines.empty()) {
    throw GeometryError(std::string("the ") + role + " '" + path + "' has no line at level " + formatDouble(levelM) +
                        " m");
  }
  return src;
}

ZoneSpec parseZoneSpec(const std::string& text) {
  ZoneSpec z;
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    parts.emplace_back(trim(std::string_view(text).substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() == 4) {
    std::array<double, 4> v{};
    for (std::size_t i = 0; i < 4; ++i) {
      const auto d = parseDouble(parts[i]);
      if (!d || !std::isfinite(*d)) {
        throw UsageError(
            option("zone") + " '" + text + "': '" + parts[i] +
            "' is not a number; give N,S,E,W (the zone's limits in the local frame, m) or a run directory");
      }
      v[i] = *d;
    }
    if (!(v[0] > v[1]) || !(v[2] > v[3])) {
      throw UsageError(option("zone") + " '" + text +
                       "' is not a zone: give N,S,E,W with north > south and east > west (m)");
    }
    z.zone = Zone{v[1], v[0], v[3], v[2]};
    return z;
  }
  if (!std::filesystem::is_directory(text)) {
    throw UsageError(
        option("zone") + " '" + text +
        "' is neither N,S,E,W (four numbers, the zone's limits in the local frame, m) nor a run directory");
  }
  z.runDir = text;
  return z;
}

ContourCompareOutcome compareContourFiles(const ContourCompareOptions& o) {
  std::string levelSource = option("level");
  double level = 0;
  if (o.levelM) {
    level = *o.levelM;
  } else {
    const auto levels = vectorLevels(o.reconPath);
    if (levels.size() != 1) {
      throw UsageError("give the level to compare with " + option("level") +
                       (levels.empty() ? std::string(" (the recon '" + o.reconPath + "' has no level attribute)")
                                       : " (the recon '" + o.reconPath + "' holds levels " + listLevels(levels) + ")"));
    }
    level = levels.front();
    levelSource = "the recon's level attribute";
  }
  auto truth = loadContourSource(o.truthPath, level, "", "truth");
  auto recon = loadContourSource(o.reconPath, level, o.method, "recon");

  if (recon.crs.empty() != truth.crs.empty()) {
    const auto& with = recon.crs.empty() ? truth : recon;
    const auto& without = recon.crs.empty() ? recon : truth;
    throw CrsError("'" + without.path + "' carries no CRS but '" + with.path + "' is in " +
                   (with.crs.authorityCode().empty() ? with.crs.name() : with.crs.authorityCode()) +
                   "; write both files with their CRS");
  }
  if (!truth.crs.empty() && !truth.crs.isProjected()) {
    throw CrsError("the truth '" + truth.path + "' is in the geographic CRS " + truth.crs.name() +
                   ", but distances need a projected CRS in metres; reproject it, e.g. to its UTM zone");
  }
  bool reprojected = false;
  if (!recon.crs.empty() && !recon.crs.equivalentTo(truth.crs)) {
    try {
      const geo::Transformer tr(recon.crs, truth.crs);
      for (auto& line : recon.lines) {
        std::vector<double> x, y;
        for (const auto& p : line) {
          x.push_back(p.x);
          y.push_back(p.y);
        }
        tr.transform(x, y, "the recon '" + recon.path + "'");
        for (std::size_t i = 0; i < line.size(); ++i) line[i] = {x[i], y[i]};
      }
    } catch (const CrsError& e) {
      throw CrsError("cannot reproject the recon '" + recon.path + "' from " + recon.crs.name() + " into the truth's " +
                     truth.crs.name() + " (" + e.marked() + "); write both files in one CRS");
    }
    reprojected = true;
  }

  CompareOptions co;
  co.levelM = level;
  co.densifyM = o.densifyM;
  std::string tolSource;
  if (o.toleranceM) {
    co.toleranceM = *o.toleranceM;
    tolSource = option("tolerance_m");
  } else {
    co.toleranceM = s44HorizontalUncertaintyM(o.order, level);
    const std::string formula = o.order == S44Order::Exclusive ? "1 m"
                                : o.order == S44Order::Special ? "2 m"
                                : o.order == S44Order::Order2  ? "20 m + 10 % of depth"
                                                               : "5 m + 5 % of depth";
    tolSource =
        "IHO S-44 (6th edition) order " + s44OrderName(o.order) + " THU at " + formatDouble(level) + " m: " + formula;
  }
  co.truthDepth = truth.depth;

  nlohmann::json zoneJson = nullptr;
  if (o.zone) {
    double n = o.zone->zone.north, sth = o.zone->zone.south, e = o.zone->zone.east, w = o.zone->zone.west;
    std::string source = option("zone") + " limits";
    geo::LocalFrame frame;
    if (!o.zone->runDir.empty()) {
      const auto run = io::openRunDirectory(o.zone->runDir);
      const auto z = runZone(run);
      if (!z) {
        throw UsageError(option("zone") + " '" + o.zone->runDir +
                         "': the run's mission.msn gives no zone limits and the run has no map grid; give N,S,E,W");
      }
      if (!truth.crs.empty() && run.frame.crs.empty()) {
        throw CrsError(
            "the run '" + o.zone->runDir +
            "' has no CRS (a vehicle log imported without its CRS), so its zone cannot be placed on the truth '" +
            truth.path + "' in " + truth.crs.name() +
            "; give the zone as N,S,E,W, or import the log again with its CRS");
      }
      if (!truth.crs.empty() && !run.frame.crs.empty() && !run.frame.crs.equivalentTo(truth.crs)) {
        throw CrsError("the zone of the run '" + o.zone->runDir + "' is in " + run.frame.crs.name() +
                       " but the truth '" + truth.path + "' is in " + truth.crs.name() + "; compare in the run's CRS");
      }
      n = z->north;
      sth = z->south;
      e = z->east;
      w = z->west;
      source = o.zone->runDir + " (" + z->source + ")";
      frame = run.frame;
    } else {
      if (!truth.frame) {
        throw UsageError(option("zone") + " N,S,E,W is in the local frame of a TIN, but the truth '" + truth.path +
                         "' is a vector file; give the truth as a .afmtin, or the zone as a run directory");
      }
      frame = *truth.frame;
    }
    const Rect rect{frame.toX(w), frame.toY(sth), frame.toX(e), frame.toY(n)};
    const double truthBefore = totalLength(truth.lines), reconBefore = totalLength(recon.lines);
    truth.lines = clipToRect(truth.lines, rect);
    recon.lines = clipToRect(recon.lines, rect);
    if (truth.lines.empty()) {
      throw GeometryError("the true isobath at " + formatDouble(level) + " m of '" + truth.path +
                          "' does not enter the zone N " + formatDouble(n) + ", S " + formatDouble(sth) + ", E " +
                          formatDouble(e) + ", W " + formatDouble(w) + " m; give a zone or level where it does");
    }
    co.allowEmptyRecon = true;
    zoneJson = {{"north_m", n},
                {"south_m", sth},
                {"east_m", e},
                {"west_m", w},
                {"source", source},
                {"map_bounds",
                 {{"min_x", roundMm(rect.minX)},
                  {"min_y", roundMm(rect.minY)},
                  {"max_x", roundMm(rect.maxX)},
                  {"max_y", roundMm(rect.maxY)}}},
                {"truth_length_m", roundMm(truthBefore)},
                {"truth_length_in_zone_m", roundMm(totalLength(truth.lines))},
                {"recon_length_m", roundMm(reconBefore)},
                {"recon_length_in_zone_m", roundMm(totalLength(recon.lines))}};
  }
  const auto r = compareContours(recon.lines, truth.lines, co);

  ContourCompareOutcome out;
  auto& j = out.report;
  j["afm_version"] = version();
  auto side = [&](const ContourSource& s) {
    nlohmann::json k = {{"path", s.path}, {"kind", s.kind}, {"crs", geo::crsJson(s.crs)}, {"lines", s.lines.size()}};
    if (!s.method.empty()) k["method"] = s.method;
    return k;
  };
  j["recon"] = side(recon);
  j["recon"]["reprojected"] = reprojected;
  j["truth"] = side(truth);
  j["level_m"] = level;
  j["level_source"] = levelSource;
  j["tolerance_m"] = roundMm(co.toleranceM);
  j["tolerance_source"] = tolSource;
  j["densify_m"] = co.densifyM;
  j["zone"] = zoneJson;
  j.update(toJson(r));

  nlohmann::json thresholds = nlohmann::json::object();
  const double p95 = std::max(r.reconToTruth.p95M, r.truthToRecon.p95M);
  if (o.maxP95M) {
    const bool ok = p95 <= *o.maxP95M;
    thresholds["max_p95_m"] = {{"limit", *o.maxP95M}, {"value", roundMm(p95)}, {"pass", ok}};
    if (!ok) {
      out.failures.push_back("the p95 distance " + formatFixed(p95, 3) + " m exceeds " + option("max_p95_m") + " " +
                             formatDouble(*o.maxP95M));
    }
  }
  if (o.minCompleteness) {
    const double c = r.truthToRecon.withinShare;
    const bool ok = c >= *o.minCompleteness;
    thresholds["min_completeness"] = {{"limit", *o.minCompleteness}, {"value", roundDecimals(c, 6)}, {"pass", ok}};
    if (!ok) {
      out.failures.push_back("the completeness " + formatFixed(c, 4) + " is below " + option("min_completeness") + " " +
                             formatDouble(*o.minCompleteness));
    }
  }
  j["thresholds"] = thresholds;
  j["pass"] = out.failures.empty();
  return out;
}

}  // namespace afm::analysis
