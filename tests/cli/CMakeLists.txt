# Tests of cli: see afm_test() in tests/CMakeLists.txt. They run the afm binary itself.
afm_test(afm_cli_tests
  SOURCES CliErrorsTest.cpp CliImportTest.cpp CliRealDataTest.cpp CliSimulateTest.cpp CliVectorTest.cpp
  LIBS nlohmann_json::nlohmann_json GDAL::GDAL)
add_dependencies(afm_cli_tests afm)
