#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include "afm/core/Memory.hpp"
#include "afm/core/Numbers.hpp"

#include "PolygonMask.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/Version.hpp"
#include "afm/geo/CrsJson.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::terrain {
namespace {

//! The working CRS: --t-srs, else the first input's projected CRS, else the UTM zone of the
//! data when the input is geographic.
geo::Crs workingCrs(const ImportOptions& options, const std::vector<RawPoints>& inputs) {
  if (options.targetSrs) {
    geo::Crs t = geo::Crs::fromUserText(*options.targetSrs, option("target_srs")).horizontal();
    if (!t.isProjected()) {
      throw UsageError(option("target_srs") + " '" + *options.targetSrs +
                       "' is not a projected CRS; afm works in metres, so give e.g. a UTM zone such as EPSG:32619");
    }
    return t;
  }
  geo::Crs first = inputs.front().crs.horizontal();
  if (first.isProjected()) return first;
  if (!first.isGeographic()) {
    throw CrsError("the CRS of " + inputs.front().info.value("path", std::string("the first input")) +
                   " is neither projected nor geographic; give a projected working CRS with " + option("target_srs"));
  }
  // Centre of the first input in longitude and latitude (GIS order after normalisation).
  std::vector<double> x = inputs.front().x;
  std::vector<double> y = inputs.front().y;
  const auto mid = static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), x.begin() + mid, x.end());
  std::nth_element(y.begin(), y.begin() + mid, y.end());
  const double lon = x[static_cast<std::size_t>(mid)];
  const double lat = y[static_cast<std::size_t>(mid)];
  if (std::abs(lat) > 84.0) {
    throw CrsError("the data lie at latitude " + formatDouble(lat) + ", outside the UTM zones; give " +
                   option("target_srs"));
  }
  return geo::Crs::utmFor(lon, lat);
}

}  // namespace

ZPositive parseZPositive(const std::string& text) {
  if (text == "auto") return ZPositive::Auto;
  if (text == "up") return ZPositive::Up;
  if (text == "down") return ZPositive::Down;
  throw UsageError("value of " + option("z_positive") + " is '" + text + "', but should be up, down or auto");
}

ImportResult importTin(const ImportOptions& options) {
  if (options.inputs.empty()) throw UsageError("no input given; name one or more files of soundings");
  if (options.maxEdgeM && !(*options.maxEdgeM > 0)) {
    throw UsageError("value of " + option("max_edge_m") + " is " + formatDouble(*options.maxEdgeM) +
                     ", but should be > 0");
  }
  // An unknown --s-srs is refused whether or not the inputs name their own CRS.
  std::optional<geo::Crs> given;
  if (options.sourceSrs) given = geo::Crs::fromUserText(*options.sourceSrs, option("source_srs"));
  std::vector<std::string> warnings;
  std::vector<RawPoints> inputs;
  for (const auto& path : options.inputs) {
    RawPoints pts = isTextInput(path) ? readTextPoints(path, options) : readGdalPoints(path, options);
    if (given && !pts.crs.empty() && !pts.crs.equivalentTo(*given)) {
      // As GDAL's -s_srs: the given CRS overrides the file's own, but not silently. A given
      // CRS that is the file's horizontal part keeps the file's CRS (and its vertical datum).
      if (!given->verticalName().empty() || !pts.crs.horizontal().equivalentTo(*given)) {
        warnings.push_back(path + " names its own CRS " + pts.crs.name() + ", but " + option("source_srs") + " '" +
                           *options.sourceSrs + "' (" + given->name() + ") overrides it");
        pts.info["crs_in_file"] = {{"name", pts.crs.name()}};
        pts.crs = *given;
      }
    }
    if (pts.crs.empty()) {
      throw CrsError(path + " carries no CRS; give its CRS with " + option("source_srs") + " (for example " +
                     option("source_srs") + " EPSG:32619)");
    }
    pts.info["crs"] = {{"name", pts.crs.name()}};
    if (!pts.crs.authorityCode().empty()) pts.info["crs"]["code"] = pts.crs.authorityCode();
    if (!pts.crs.verticalName().empty()) pts.info["crs"]["vertical"] = pts.crs.verticalName();
    inputs.push_back(std::move(pts));
  }
  const geo::Crs target = workingCrs(options, inputs);

  // Reproject each input in place, then fill the local vertices straight from it: no
  // intermediate copy of the whole survey (fresh pages cost as much as CGAL's own work).
  std::size_t total = 0;
  for (const auto& in : inputs) total += in.x.size();
  double minX = std::numeric_limits<double>::infinity(), minY = minX;
  double maxX = -minX, maxY = -minX;
  for (auto& in : inputs) {
    geo::Transformer tr(in.crs.horizontal(), target);
    tr.transform(in.x, in.y, in.info.value("path", std::string("an input")));
    for (std::size_t i = 0; i < in.x.size(); ++i) {
      minX = std::min(minX, in.x[i]);
      maxX = std::max(maxX, in.x[i]);
      minY = std::min(minY, in.y[i]);
      maxY = std::max(maxY, in.y[i]);
    }
  }
  Tin tin;
  // The depths keep their vertical datum (BAG: MLLW) when every input names the same one.
  tin.frame.crs = target;
  const auto& vertical = inputs.front().crs.verticalName();
  if (!vertical.empty() && std::all_of(inputs.begin(), inputs.end(),
                                       [&](const RawPoints& in) { return in.crs.verticalName() == vertical; })) {
    tin.frame.crs = target.withVerticalOf(inputs.front().crs);
  }
  const auto& hint = inputs.front().originHint;
  if (options.origin || hint) {
    tin.frame.originX = options.origin ? options.origin->first : hint->first;
    tin.frame.originY = options.origin ? options.origin->second : hint->second;
  } else {
    // The centre of the data rounded to 100 m, so UTM coordinates keep millimetre precision.
    tin.frame.originX = std::round((minX + maxX) / 200.0) * 100.0;
    tin.frame.originY = std::round((minY + maxY) / 200.0) * 100.0;
  }
  std::vector<Vertex> local;
  resizeHuge(local, total);
  std::size_t at = 0;
  for (auto& in : inputs) {
    for (std::size_t i = 0; i < in.x.size(); ++i, ++at) {
      local[at] = {in.y[i] - tin.frame.originY, in.x[i] - tin.frame.originX, in.depth[i]};
    }
    in.x = {};
    in.y = {};
    in.depth = {};
  }

  BuildStats stats;
  Tin built;
  try {
    built = triangulate(std::move(local), options.duplicates, &stats);
  } catch (const GeometryError& e) {
    // Name the inputs: "all 3 distinct points lie on one line" alone does not say of which file.
    std::string names;
    for (const auto& path : options.inputs) names += (names.empty() ? "" : ", ") + path;
    throw GeometryError("the points of " + names + " cannot be triangulated: " + e.what());
  }
  tin.vertices = std::move(built.vertices);
  tin.triangles = std::move(built.triangles);
  tin.neighbors = std::move(built.neighbors);
  tin.mask = std::move(built.mask);

  // Masks: long edges, outside the water polygons, inside excluded (land) polygons.
  std::uint64_t longEdge = 0, outsideClip = 0, excluded = 0;
  if (options.maxEdgeM) {
    const double lim2 = *options.maxEdgeM * *options.maxEdgeM;
    for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
      const auto& tri = tin.triangles[t];
      for (int i = 0; i < 3; ++i) {
        const Vertex& a = tin.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>(i)])];
        const Vertex& b = tin.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>((i + 1) % 3)])];
        const double dn = a.north - b.north;
        const double de = a.east - b.east;
        if (dn * dn + de * de > lim2) {
          tin.mask[t] |= kMaskLongEdge;
          ++longEdge;
          break;
        }
      }
    }
  }
  auto toLocal = [&](std::vector<geo::Polygon> polys) {
    for (auto& p : polys) {
      for (auto& ring : p) {
        for (auto& pt : ring) pt = {pt.x - tin.frame.originX, pt.y - tin.frame.originY};
      }
    }
    return polys;
  };
  auto applyMask = [&](const std::vector<std::string>& specs, bool keepInside, std::uint8_t bit, std::uint64_t& count) {
    if (specs.empty()) return;
    std::vector<geo::Polygon> all;
    for (const auto& spec : specs) {
      auto polys = toLocal(geo::readPolygons(spec, target));
      all.insert(all.end(), std::make_move_iterator(polys.begin()), std::make_move_iterator(polys.end()));
    }
    PolygonMask mask(all);
    for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
      const auto& tri = tin.triangles[t];
      const Vertex& a = tin.vertices[static_cast<std::size_t>(tri[0])];
      const Vertex& b = tin.vertices[static_cast<std::size_t>(tri[1])];
      const Vertex& c = tin.vertices[static_cast<std::size_t>(tri[2])];
      const bool in = mask.contains((a.east + b.east + c.east) / 3.0, (a.north + b.north + c.north) / 3.0);
      if (in != keepInside) {
        tin.mask[t] |= bit;
        ++count;
      }
    }
  };
  applyMask(options.clip, true, kMaskOutsideClip, outsideClip);
  applyMask(options.exclude, false, kMaskExcluded, excluded);
  const std::size_t masked = tin.maskedCount();
  if (masked == tin.triangles.size()) {
    throw GeometryError("every one of the " + std::to_string(masked) + " triangles is masked; check " +
                        option("max_edge_m") + ", " + option("clip") + " and " + option("exclude"));
  }

  const TinBounds b = tin.bounds();
  nlohmann::json report;
  report["afm_version"] = version();
  nlohmann::json ins = nlohmann::json::array();
  for (auto& in : inputs) ins.push_back(std::move(in.info));
  report["inputs"] = ins;
  report["crs"] = geo::crsJson(tin.frame.crs);
  report["origin"] = {{"x", tin.frame.originX},
                      {"y", tin.frame.originY},
                      {"from", options.origin ? option("origin")
                               : hint         ? "input"
                                              : "centre of the data"}};
  report["points"] = stats.inputPoints;
  report["merged_duplicates"] = {{"count", stats.mergedDuplicates}, {"rule", toString(options.duplicates)}};
  report["vertices"] = tin.vertices.size();
  report["triangles"] = tin.triangles.size();
  report["masked_triangles"] = {
      {"total", masked}, {"long_edge", longEdge}, {"outside_clip", outsideClip}, {"excluded", excluded}};
  if (options.maxEdgeM) report["max_edge_m"] = *options.maxEdgeM;
  if (!options.clip.empty()) report["clip"] = options.clip;
  if (!options.exclude.empty()) report["exclude"] = options.exclude;
  report["bounds_local"] = {{"north", {roundMm(b.minNorth), roundMm(b.maxNorth)}},
                            {"east", {roundMm(b.minEast), roundMm(b.maxEast)}}};
  report["bounds_map"] = {{"x", {roundMm(b.minEast + tin.frame.originX), roundMm(b.maxEast + tin.frame.originX)}},
                          {"y", {roundMm(b.minNorth + tin.frame.originY), roundMm(b.maxNorth + tin.frame.originY)}}};
  report["depth_range_m"] = {roundMm(b.minDepth), roundMm(b.maxDepth)};
  if (!warnings.empty()) report["warnings"] = warnings;
  nlohmann::json meta = report;
  meta.erase("crs");  // the file holds the CRS itself
  tin.metadata = meta.dump();
  return {std::move(tin), std::move(report)};
}

}  // namespace afm::terrain
