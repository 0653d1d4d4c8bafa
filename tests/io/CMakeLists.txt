# Tests of io: see afm_test() in tests/CMakeLists.txt.
afm_test(afm_io_tests
  SOURCES
    GeoTiffTest.cpp
    RunDirectoryTest.cpp
    RunRasterTest.cpp
    RunWriterTest.cpp
    VehicleLogTest.cpp
  LIBS afm::io GDAL::GDAL)
