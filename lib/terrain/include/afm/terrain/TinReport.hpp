#pragma once
//! What `afm info` and `afm contour` report and write for a TIN.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

//! The JSON description of a TIN: CRS, origin, counts, masks, bounds, depth range and the
//! import report it carries.
nlohmann::json describeTin(const Tin& tin, const std::string& path);

//! Writes isolines as a line layer "isobaths" (fields level, closed, length_m) in map
//! coordinates with the TIN's CRS, to .gpkg or .geojson, atomically.
void writeIsolines(const std::filesystem::path& path, const geo::LocalFrame& frame, const std::vector<Isoline>& lines);

}  // namespace afm::terrain
