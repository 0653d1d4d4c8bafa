afm_module(geo
  SOURCES
    src/Crs.cpp
    src/Gdal.cpp
    src/Kml.cpp
  PUBLIC_DEPS afm::core
  PRIVATE_DEPS GDAL::GDAL PROJ::proj)
