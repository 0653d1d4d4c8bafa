#pragma once
//! The one shape of a CRS in afm's JSON (every report and a run's summary.json):
//! {"name": …, "code": "EPSG:…" (when it has one), "wkt": …, "vertical": … (when it has a
//! vertical datum)}, or null for no CRS.

#include <nlohmann/json.hpp>

#include "afm/geo/Crs.hpp"

namespace afm::geo {

inline nlohmann::json crsJson(const Crs& crs) {
  if (crs.empty()) return nullptr;
  nlohmann::json j = {{"name", crs.name()}, {"wkt", crs.wkt()}};
  if (!crs.authorityCode().empty()) j["code"] = crs.authorityCode();
  if (!crs.verticalName().empty()) j["vertical"] = crs.verticalName();
  return j;
}

}  // namespace afm::geo
