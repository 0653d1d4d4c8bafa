# GeoTIFF output of grid layers; GDAL stays private (src/ only).
afm_module(io
  SOURCES
    src/GeoTiff.cpp
  PUBLIC_DEPS afm::core afm::geo afm::mapping
  PRIVATE_DEPS GDAL::GDAL)
