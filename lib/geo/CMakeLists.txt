afm_module(geo
  SOURCES
    src/Crs.cpp
    src/Gdal.cpp
    src/Kml.cpp
  PUBLIC_DEPS afm::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS GDAL::GDAL PROJ::proj)
