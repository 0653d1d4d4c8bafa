#pragma once
//! afm's own KML writer, used by writeVectorLayers for .kml (see Kml.cpp for why).

#include <filesystem>
#include <vector>

#include "afm/geo/Gdal.hpp"

class OGRSpatialReference;

namespace afm::geo::detail {

//! Writes `layers` (coordinates in `source`, or already longitude/latitude when it is null)
//! to a KML file, atomically: a shared style and a Schema a layer, a Placemark a feature.
void writeKml(const std::filesystem::path& path, const OGRSpatialReference* source,
              const std::vector<VectorLayer>& layers);

}  // namespace afm::geo::detail
