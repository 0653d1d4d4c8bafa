# Tests of terrain: see afm_test() in tests/CMakeLists.txt.
afm_test(afm_terrain_tests
  SOURCES
    TinBuilderTest.cpp
    TinTerrainTest.cpp
    IsolinesTest.cpp
    GdalContourTest.cpp
    TinFileTest.cpp
    RasterizeTest.cpp
    SynthTest.cpp
  LIBS afm::terrain GDAL::GDAL ZLIB::ZLIB)
