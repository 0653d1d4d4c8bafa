#include "afm/terrain/TinReport.hpp"
#include "afm/core/Numbers.hpp"

#include <algorithm>
#include <limits>

#include "afm/core/Version.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::terrain {
nlohmann::json describeTin(const Tin& tin, const std::string& path) {
  const TinBounds b = tin.bounds();
  std::uint64_t counts[3] = {0, 0, 0};
  for (auto m : tin.mask) {
    if ((m & kMaskLongEdge) != 0) ++counts[0];
    if ((m & kMaskOutsideClip) != 0) ++counts[1];
    if ((m & kMaskExcluded) != 0) ++counts[2];
  }
  nlohmann::json j;
  j["afm_version"] = version();
  j["file"] = path;
  j["format_version"] = kTinFormatVersion;
  j["crs"] = {{"name", tin.frame.crs.name()}, {"wkt", tin.frame.crs.wkt()}};
  if (!tin.frame.crs.authorityCode().empty()) j["crs"]["code"] = tin.frame.crs.authorityCode();
  j["origin"] = {{"x", tin.frame.originX}, {"y", tin.frame.originY}};
  j["vertices"] = tin.vertices.size();
  j["triangles"] = tin.triangles.size();
  j["masked_triangles"] = {
      {"total", tin.maskedCount()}, {"long_edge", counts[0]}, {"outside_clip", counts[1]}, {"excluded", counts[2]}};
  j["bounds_local"] = {{"north", {roundMm(b.minNorth), roundMm(b.maxNorth)}},
                       {"east", {roundMm(b.minEast), roundMm(b.maxEast)}}};
  j["bounds_map"] = {{"x", {roundMm(b.minEast + tin.frame.originX), roundMm(b.maxEast + tin.frame.originX)}},
                     {"y", {roundMm(b.minNorth + tin.frame.originY), roundMm(b.maxNorth + tin.frame.originY)}}};
  j["depth_range_m"] = {roundMm(b.minDepth), roundMm(b.maxDepth)};
  if (!tin.metadata.empty()) {
    auto meta = nlohmann::json::parse(tin.metadata, nullptr, false);
    if (!meta.is_discarded()) j["import"] = meta;
  }
  return j;
}

void writeIsolines(const std::filesystem::path& path, const geo::LocalFrame& frame, const std::vector<Isoline>& lines) {
  std::vector<geo::FieldDef> fields = {{"level", geo::FieldDef::Type::Real},
                                       {"closed", geo::FieldDef::Type::Integer},
                                       {"length_m", geo::FieldDef::Type::Real}};
  std::vector<geo::LineFeature> features;
  features.reserve(lines.size());
  for (const auto& l : lines) {
    geo::LineFeature f;
    f.points.reserve(l.points.size());
    for (const auto& p : l.points) f.points.push_back({frame.toX(p.east), frame.toY(p.north)});
    f.values = {{l.level, {}}, {l.closed ? 1.0 : 0.0, {}}, {l.lengthM, {}}};
    features.push_back(std::move(f));
  }
  geo::writeLineLayer(path, frame.crs, "isobaths", fields, features);
}

}  // namespace afm::terrain
