afm_module(geo
  SOURCES
    src/Crs.cpp
    src/Gdal.cpp
  PUBLIC_DEPS afm::core
  PRIVATE_DEPS GDAL::GDAL PROJ::proj)
