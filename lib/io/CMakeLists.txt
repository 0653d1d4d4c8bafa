# GeoTIFF output of grid layers; GDAL stays private (src/ only).
afm_module(io
  SOURCES
    src/GeoTiff.cpp
    src/RunDirectory.cpp
    src/RunRaster.cpp
    src/RunWriter.cpp
    src/VehicleLog.cpp
  PUBLIC_DEPS afm::core afm::geo afm::mapping nlohmann_json::nlohmann_json
  PRIVATE_DEPS GDAL::GDAL)
