#include "afm/analysis/RunProducts.hpp"

#include "afm/analysis/TruthCheck.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/io/RunRaster.hpp"

namespace afm::analysis {

namespace fs = std::filesystem;

namespace {

//! The first behavior of `type` in the run's mission.msn, if any.
std::optional<io::RunBehavior> runBehavior(const io::RunDirectory& run, std::string_view type) {
  if (const auto bs = run.missionBehaviors()) {
    for (const auto& b : *bs) {
      if (b.type == type) return b;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<LevelChoice> runLevel(const io::RunDirectory& run, std::optional<double> given) {
  if (given) return LevelChoice{*given, option("level")};
  if (const auto level = run.featureLevelM()) return LevelChoice{*level, "summary.json metrics.feature.level_m"};
  if (const auto b = runBehavior(run, "trench_finder")) {
    const double v = b->number("detect_thresh");
    if (std::isfinite(v)) return LevelChoice{v, "mission.msn trench_finder detect_thresh"};
  }
  return std::nullopt;
}

std::vector<PingSample> validPings(const io::RunDirectory& run) {
  const auto t = run.pings();
  const auto& time = t.numbers("t");
  const auto& n = t.numbers("nav_north");
  const auto& e = t.numbers("nav_east");
  const auto& d = t.numbers("filtered_depth_m");
  const auto& raw = t.numbers("bottom_depth_m");
  const auto& status = t.text("status");
  PingSamples out;
  for (std::size_t i = 0; i < t.rows(); ++i) out.add(time[i], n[i], e[i], d[i], raw[i], status[i] == "valid");
  return out.take();
}

std::vector<mapping::PingSample> mapperPings(const io::RunDirectory& run) {
  const io::CsvTable pings = run.pings();
  const auto& t = pings.numbers("t");
  const auto& n = pings.numbers("nav_north");
  const auto& e = pings.numbers("nav_east");
  const auto& raw = pings.numbers("bottom_depth_m");
  const auto& filtered = pings.numbers("filtered_depth_m");
  std::vector<mapping::PingSample> samples(pings.rows());
  for (std::size_t i = 0; i < pings.rows(); ++i) samples[i] = {t[i], n[i], e[i], raw[i], filtered[i]};
  return samples;
}

mapping::DetectParams runDetector(const io::RunBehavior* behavior, double levelM) {
  mapping::DetectParams dp;
  dp.type = mapping::DetectType::Contour;
  dp.threshM = levelM;
  if (behavior == nullptr) return dp;
  const auto& b = *behavior;
  if (const auto v = b.choice("detect_type")) dp.type = mapping::parseDetectType(*v);
  if (b.has("dead_band")) dp.deadBandM = b.number("dead_band");
  if (const auto v = b.choice("follow_mode")) dp.follow = mapping::parseFollowMode(*v);
  if (b.has("detect_thresh2")) dp.thresh2M = b.number("detect_thresh2");
  if (b.has("slope_thresh")) dp.slopeThreshRad = degToRad(b.number("slope_thresh"));
  return dp;
}

mapping::GridSpec gridForContours(const io::RunDirectory& run) {
  const auto& s = run.summary;
  if (!s.contains("mapping") || !s["mapping"].is_object()) {
    throw UsageError("the run directory " + run.dir.string() + " has no maps (summary.json has no 'mapping'), so " +
                     option("method") + " grid cannot be used; use " + option("method") +
                     " "
                     "edgels, which works for any run");
  }
  return io::runGrid(run);
}

std::optional<double> runCellM(const io::RunDirectory& run) {
  return run.hasMaps() ? std::optional<double>(io::runGrid(run).cellM) : std::nullopt;
}

std::vector<double> runCellDepths(const io::RunDirectory& run, const mapping::GridSpec& grid) {
  const std::vector<io::CellRecord> cells = run.cells();
  std::vector<double> out(grid.cellCount(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const mapping::Cell c{cells[i].row, cells[i].col};
    if (!grid.contains(c)) {
      throw ParseError((run.dir / "cells.csv").string() + ":" + std::to_string(i + 2) + ": cell (row " +
                       std::to_string(c.row) + ", col " + std::to_string(c.col) + ") lies outside the " +
                       std::to_string(grid.rows) + " × " + std::to_string(grid.cols) + " grid of summary.json");
    }
    out[static_cast<std::size_t>(grid.index(c))] = cells[i].meanDepthM;
  }
  return out;
}

ReconMethod parseReconMethod(const std::string& name) {
  if (name == "edgels") return ReconMethod::Edgels;
  if (name == "grid") return ReconMethod::Grid;
  if (name == "both") return ReconMethod::Both;
  throw UsageError(option("method") + " '" + name + "' is not a reconstruction method; give edgels, grid or both");
}

RunContour reconstructRunContour(const io::RunDirectory& run, const RunContourOptions& options) {
  RunContour rc;
  const auto level = runLevel(run, options.levelM);
  if (!level) {
    throw UsageError("the run directory " + run.dir.string() +
                     " names no feature level (no metrics.feature.level_m in summary.json, no trench_finder "
                     "detect_thresh in mission.msn); give one with " +
                     option("level") + ", e.g. " + option("level") + " 7");
  }
  rc.level = *level;
  rc.method = options.method;
  const double levelDepth = rc.level.levelM;
  if (!std::isfinite(levelDepth)) throw UsageError(option("level") + " must be a finite depth in metres");
  std::optional<mapping::GridSpec> grid;
  if (run.hasMaps()) grid = gridForContours(run);
  if (options.maxGapM) {
    if (!(*options.maxGapM > 0)) {
      throw UsageError(option("max_gap_m") + " is " + formatDouble(*options.maxGapM) +
                       ", but should be greater than 0 m");
    }
    rc.maxGapM = rc.maxPairGapM = *options.maxGapM;
  } else {
    const auto cellM = grid ? std::optional<double>(grid->cellM) : std::nullopt;
    rc.maxGapM = defaultEdgelLinkM(cellM);
    rc.maxPairGapM = defaultEdgelPairM(cellM);
  }

  if (options.method != ReconMethod::Grid) {
    const auto pings = validPings(run);
    rc.validPings = pings.size();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : pings) {
      lo = std::min(lo, p.depthM);
      hi = std::max(hi, p.depthM);
    }
    if (pings.empty() || levelDepth < lo || levelDepth > hi) {
      throw GeometryError(
          "contour level " + formatDouble(levelDepth) + " m lies outside the filtered depths of the " +
          std::to_string(pings.size()) + " valid pings of " + run.dir.string() +
          (pings.empty() ? std::string() : " (" + formatFixed(lo, 2) + " to " + formatFixed(hi, 2) + " m)") +
          "; give a level the vehicle crossed");
    }
    const auto edgels = findEdgels(pings, levelDepth, rc.maxPairGapM);
    rc.edgels = edgels.size();
    rc.edgelLines = chainEdgels(edgels, rc.maxGapM, &rc.isolatedEdgels);
  }
  if (options.method != ReconMethod::Edgels) {
    if (!grid) gridForContours(run);  // throws: no maps
    const auto depths = runCellDepths(run, *grid);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double d : depths) {
      if (!std::isfinite(d)) continue;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    if (!(levelDepth >= lo && levelDepth <= hi)) {
      throw GeometryError("contour level " + formatDouble(levelDepth) +
                          " m lies outside the mean depths of the visited cells of " + run.dir.string() +
                          "; give a level the vehicle crossed");
    }
    rc.gridLines = gridIsolines(*grid, depths, levelDepth);
  }
  return rc;
}

void writeRunContour(const fs::path& path, const io::RunDirectory& run, const RunContour& contour) {
  const geo::LocalFrame& frame = run.frame;
  const std::vector<geo::FieldDef> fields = {{"level", geo::FieldDef::Type::Real},
                                             {"method", geo::FieldDef::Type::String},
                                             {"length_m", geo::FieldDef::Type::Real},
                                             {"edgels", geo::FieldDef::Type::Integer},
                                             {"closed", geo::FieldDef::Type::Integer}};
  std::vector<geo::LineFeature> features;
  auto add = [&](const std::vector<ReconLine>& lines, const char* method) {
    for (const auto& l : lines) {
      geo::LineFeature f;
      for (const auto& p : l.points) f.points.push_back({frame.toX(p.east), frame.toY(p.north)});
      f.values = {{contour.level.levelM, {}},
                  {0, method},
                  {roundMm(l.lengthM), {}},
                  {static_cast<double>(l.edgels), {}},
                  {l.closed ? 1.0 : 0.0, {}}};
      features.push_back(std::move(f));
    }
  };
  add(contour.edgelLines, "edgels");
  add(contour.gridLines, "grid");
  std::string description;
  const auto& s = run.summary;
  if (s.contains("terrain") && s["terrain"].is_object() && s["terrain"].contains("hash") &&
      s["terrain"]["hash"].is_string() && !s["terrain"]["hash"].get<std::string>().empty()) {
    description = describeRunTerrain(run.dir.string(), s["terrain"]["hash"].get<std::string>());
  }
  geo::writeLineLayer(path, frame.crs, "isobaths", fields, features, description);
}

nlohmann::json describeRunContour(const RunContour& c) {
  nlohmann::json j;
  j["level_m"] = c.level.levelM;
  j["level_source"] = c.level.source;
  j["max_gap_m"] = c.maxGapM;
  j["max_pair_gap_m"] = c.maxPairGapM;
  auto per = [](const std::vector<ReconLine>& lines) {
    std::size_t closed = 0;
    double len = 0;
    for (const auto& l : lines) {
      closed += l.closed ? 1 : 0;
      len += l.lengthM;
    }
    return nlohmann::json{{"lines", lines.size()}, {"closed", closed}, {"length_m", roundMm(len)}};
  };
  nlohmann::json methods = nlohmann::json::object();
  if (c.method != ReconMethod::Grid) {
    auto e = per(c.edgelLines);
    e["valid_pings"] = c.validPings;
    e["edgels"] = c.edgels;
    e["isolated_edgels"] = c.isolatedEdgels;
    methods["edgels"] = e;
  }
  if (c.method != ReconMethod::Edgels) methods["grid"] = per(c.gridLines);
  j["methods"] = methods;
  return j;
}

std::optional<RunZone> runZone(const io::RunDirectory& run) {
  if (const auto bs = run.missionBehaviors()) {
    for (const auto& b : *bs) {
      if (b.has("north_lim") && b.has("south_lim") && b.has("east_lim") && b.has("west_lim")) {
        return RunZone{b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim"),
                       "mission.msn " + b.type + " limits"};
      }
    }
  }
  if (run.hasMaps()) {
    const auto g = gridForContours(run);
    return RunZone{g.southM, g.northM(), g.westM, g.eastM(), "summary.json mapping grid"};
  }
  return std::nullopt;
}

namespace {

// The layers' looks in KML (OGR style strings; colours #RRGGBBAA): the truth in black, what the
// vehicle believed in orange, the zone as a blue outline over a faint fill, points as small dots.
constexpr const char* kDot = "http://maps.google.com/mapfiles/kml/shapes/shaded_dot.png";
std::string pointStyle(const char* colour, double scale) {
  return std::string("SYMBOL(id:\"") + kDot + "\",c:" + colour + ",s:" + formatDouble(scale) + ")";
}

}  // namespace

std::vector<geo::VectorLayer> runVectorLayers(const io::RunDirectory& run, const fs::path& output,
                                              const RunVectorOptions& options, nlohmann::json& report) {
  const std::optional<double>& levelM = options.levelM;
  const bool kml = geo::multiLayerDriverFor(output).find("KML") != std::string::npos;
  // KML is longitude and latitude on WGS 84: a run without a CRS (a log imported without
  // --crs) has only its local metres, which written there would be places on the globe.
  if (kml && run.frame.crs.empty()) {
    throw CrsError("the run " + run.dir.string() +
                   " has no CRS (a vehicle log imported without its CRS), so its positions cannot be written to KML, "
                   "which is longitude and latitude; write a .gpkg or .geojson in the run's local metres, or import "
                   "the log again with its CRS");
  }
  const bool withPings = options.pings.value_or(!kml);
  using geo::FieldDef;
  using Geometry = geo::VectorLayer::Geometry;
  const auto& fr = run.frame;
  std::vector<geo::VectorLayer> layers;
  nlohmann::json counts = nlohmann::json::object();
  nlohmann::json omitted = nlohmann::json::object();

  const auto track = run.track();
  {
    const auto& t = track.numbers("t");
    for (const auto& [name, nn, ee] :
         {std::tuple{"track_true", "north", "east"}, std::tuple{"track_nav", "nav_north", "nav_east"}}) {
      if (run.isImportedLog() && std::string(name) == "track_true") {
        omitted["track_true"] = "the run was imported from a vehicle log (afm import-log): it has no true track";
        continue;
      }
      geo::VectorLayer l;
      l.name = name;
      l.geometry = Geometry::LineString;
      l.fields = {{"start_t", FieldDef::Type::Real}, {"end_t", FieldDef::Type::Real}};
      l.style = std::string(name) == "track_true" ? "PEN(c:#000000FF,w:2px)" : "PEN(c:#FF6600FF,w:2px)";
      geo::Feature f;
      const auto& n = track.numbers(nn);
      const auto& e = track.numbers(ee);
      for (std::size_t i = 0; i < track.rows(); ++i) {
        if (!std::isfinite(n[i]) || !std::isfinite(e[i])) continue;
        f.points.push_back({fr.toX(e[i]), fr.toY(n[i])});
        f.m.push_back(t[i]);
      }
      if (f.points.size() >= 2) {
        f.values = {{f.m.front(), {}}, {f.m.back(), {}}};
        l.features.push_back(std::move(f));
      }
      counts[name] = l.features.size();
      layers.push_back(std::move(l));
    }
  }

  if (!withPings) {
    omitted["pings"] = options.pings ? option("no_pings") + " leaves the pings out"
                                     : "a KML file leaves the pings out (a placemark each); give " + option("pings") +
                                           " to include them";
  } else {
    const auto pings = run.pings();
    geo::VectorLayer l;
    l.name = "pings";
    l.geometry = Geometry::Point;
    l.style = pointStyle("#1E90FFFF", 0.3);
    l.fields = {{"t", FieldDef::Type::Real},
                {"status", FieldDef::Type::String},
                {"filtered_depth_m", FieldDef::Type::Real},
                {"bottom_depth_m", FieldDef::Type::Real},
                {"true_x", FieldDef::Type::Real},
                {"true_y", FieldDef::Type::Real}};
    const auto& t = pings.numbers("t");
    const auto& n = pings.numbers("nav_north");
    const auto& e = pings.numbers("nav_east");
    const auto& tn = pings.numbers("north");
    const auto& te = pings.numbers("east");
    const auto& fd = pings.numbers("filtered_depth_m");
    const auto& bd = pings.numbers("bottom_depth_m");
    const auto& st = pings.text("status");
    for (std::size_t i = 0; i < pings.rows(); ++i) {
      if (!std::isfinite(n[i]) || !std::isfinite(e[i])) continue;
      geo::Feature f;
      f.points = {{fr.toX(e[i]), fr.toY(n[i])}};
      f.values = {{t[i], {}}, {0, st[i]}, {fd[i], {}}, {bd[i], {}}, {fr.toX(te[i]), {}}, {fr.toY(tn[i]), {}}};
      l.features.push_back(std::move(f));
    }
    counts["pings"] = l.features.size();
    layers.push_back(std::move(l));
  }

  if (const auto level = runLevel(run, levelM)) {
    geo::VectorLayer l;
    l.name = "edgels";
    l.geometry = Geometry::Point;
    l.fields = {{"t", FieldDef::Type::Real}, {"level", FieldDef::Type::Real}, {"deepening", FieldDef::Type::Integer}};
    l.style = pointStyle("#FF00FFFF", 0.5);
    const double gap = defaultEdgelPairM(runCellM(run));
    for (const auto& ed : findEdgels(validPings(run), level->levelM, gap)) {
      geo::Feature f;
      f.points = {{fr.toX(ed.east), fr.toY(ed.north)}};
      f.values = {{ed.t, {}}, {level->levelM, {}}, {ed.deepening ? 1.0 : 0.0, {}}};
      l.features.push_back(std::move(f));
    }
    counts["edgels"] = l.features.size();
    report["level_m"] = level->levelM;
    report["level_source"] = level->source;
    layers.push_back(std::move(l));
  } else {
    omitted["edgels"] = "the run names no feature level; give one with " + option("level");
  }

  {
    const auto fixes = run.fixes();
    geo::VectorLayer l;
    l.name = "fixes";
    l.geometry = Geometry::Point;
    l.style = pointStyle("#00C000FF", 0.7);
    l.fields = {{"t", FieldDef::Type::Real},
                {"kind", FieldDef::Type::String},
                {"status", FieldDef::Type::String},
                {"error_m", FieldDef::Type::Real}};
    const auto& t = fixes.numbers("t");
    const auto& n = fixes.numbers("north");
    const auto& e = fixes.numbers("east");
    const auto& err = fixes.numbers("error_m");
    const auto& kind = fixes.text("kind");
    const auto& st = fixes.text("status");
    for (std::size_t i = 0; i < fixes.rows(); ++i) {
      if (!std::isfinite(n[i]) || !std::isfinite(e[i])) continue;
      geo::Feature f;
      f.points = {{fr.toX(e[i]), fr.toY(n[i])}};
      f.values = {{t[i], {}}, {0, kind[i]}, {0, st[i]}, {err[i], {}}};
      l.features.push_back(std::move(f));
    }
    counts["fixes"] = l.features.size();
    layers.push_back(std::move(l));
  }

  if (const auto z = runZone(run)) {
    geo::VectorLayer l;
    l.name = "zone";
    l.geometry = Geometry::SimplePolygon;
    l.fields = {{"source", FieldDef::Type::String}};
    l.style = "PEN(c:#0000FFFF,w:3px);BRUSH(fc:#0000FF20)";
    geo::Feature f;
    f.points = {{fr.toX(z->west), fr.toY(z->south)},
                {fr.toX(z->east), fr.toY(z->south)},
                {fr.toX(z->east), fr.toY(z->north)},
                {fr.toX(z->west), fr.toY(z->north)}};
    f.values = {{0, z->source}};
    l.features.push_back(std::move(f));
    counts["zone"] = 1;
    report["zone_source"] = z->source;
    layers.push_back(std::move(l));
  } else {
    omitted["zone"] = "mission.msn gives no zone limits and the run has no map grid";
  }
  report["layers"] = counts;
  if (!omitted.empty()) report["omitted"] = omitted;
  return layers;
}

}  // namespace afm::analysis
