# The golden hashes: every example mission and the product commands, each output file's
# hash against tests/golden/hashes.txt (AFM_GOLDEN_UPDATE=1 regenerates it). It runs the
# afm binary, and reads the library versions the output bytes depend on.
afm_test(afm_golden_tests
  SOURCES GoldenTest.cpp
  LIBS GDAL::GDAL PROJ::proj PkgConfig::Cairo ZLIB::ZLIB
  LABELS slow cli
  TIMEOUT 900)
target_include_directories(afm_golden_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(afm_golden_tests PRIVATE AFM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(afm_golden_tests afm)
# About 60 s under the sanitizers: started among the first (tests/cli/CMakeLists.txt says why).
set_tests_properties(afm_golden_tests PROPERTIES COST 60)
