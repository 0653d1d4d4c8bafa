# Tests of import: see afm_test() in tests/CMakeLists.txt.
afm_test(afm_import_tests
  SOURCES ImportTextTest.cpp ImportErrorTest.cpp ImportRealDataTest.cpp
  LIBS afm::terrain afm::geo afm::core nlohmann_json::nlohmann_json GDAL::GDAL PROJ::proj)
