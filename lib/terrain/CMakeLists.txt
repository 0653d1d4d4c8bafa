# TinBuilder.cpp is the only translation unit that includes CGAL.
afm_module(terrain
  SOURCES
    src/Import.cpp
    src/ImportGdal.cpp
    src/ImportText.cpp
    src/Isolines.cpp
    src/PolygonMask.cpp
    src/Rasterize.cpp
    src/Synth.cpp
    src/Tin.cpp
    src/TinBuilder.cpp
    src/TinFile.cpp
    src/TinReport.cpp
    src/TinTerrain.cpp
  PUBLIC_DEPS afm::core afm::geo nlohmann_json::nlohmann_json
  PRIVATE_DEPS GDAL::GDAL CGAL::CGAL ZLIB::ZLIB)
