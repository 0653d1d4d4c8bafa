# Tests of cli: see afm_test() in tests/CMakeLists.txt. They run the afm binary itself, so
# each is labelled cli; afm_cli_tests (about 30 s of CPU) is slow too.
afm_test(afm_cli_tests
  SOURCES CliConventionsTest.cpp CliErrorsTest.cpp CliImportTest.cpp CliRealDataTest.cpp CliSimulateTest.cpp
    CliTruthTest.cpp CliVectorTest.cpp
  LIBS nlohmann_json::nlohmann_json GDAL::GDAL
  LABELS cli slow
  TIMEOUT 900)
add_dependencies(afm_cli_tests afm)

# afm export-geotiff: reads its GeoTIFFs back with GDAL and the TIN with afm::terrain.
afm_test(afm_cli_export_tests
  SOURCES CliExportGeoTiffTest.cpp
  LIBS afm::terrain nlohmann_json::nlohmann_json GDAL::GDAL
  LABELS cli
  TIMEOUT 600)
add_dependencies(afm_cli_export_tests afm)

# afm plot: reads its PNGs back with Cairo and checks them against afm::plot's transform.
afm_test(afm_cli_plot_tests
  SOURCES CliPlotTest.cpp
  LIBS afm::plot afm::terrain nlohmann_json::nlohmann_json PkgConfig::Cairo
  LABELS cli
  TIMEOUT 600)
add_dependencies(afm_cli_plot_tests afm)

# The walkthrough: every afm command of README.md and docs/guide.md, in order, in a fresh
# temporary folder (the commands are read from the documents, so the docs cannot drift).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME afm_cli_walkthrough
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/walkthrough.py $<TARGET_FILE:afm> ${PROJECT_SOURCE_DIR})
# afm plot is among the commands: the same LeakSanitizer suppressions as afm_cli_plot_tests
# (fontconfig's cached patterns, which Cairo keeps until exit).
set_tests_properties(afm_cli_walkthrough PROPERTIES TIMEOUT 600 ENVIRONMENT "AFM_NO_PROGRESS=1;${AFM_LSAN_OPTIONS}")

# afm correct-nav: the thesis' combined error case corrected, the corrected run read by the
# product commands, and the refused inputs.
afm_test(afm_cli_correct_nav_tests
  SOURCES CliCorrectNavTest.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli
  TIMEOUT 600)
add_dependencies(afm_cli_correct_nav_tests afm)

# afm sweep: interrupted (SIGINT, SIGKILL) and resumed, failed runs, bad sweep files.
afm_test(afm_cli_sweep_tests
  SOURCES CliSweepTest.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli
  TIMEOUT 600)
add_dependencies(afm_cli_sweep_tests afm)

# afm sweep under MPI (AFM_WITH_MPI): mpirun -n 2 and -n 3 against the threaded sweep.
if(AFM_WITH_MPI)
  afm_test(afm_cli_sweep_mpi_tests
    SOURCES CliSweepMpiTest.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS cli
    TIMEOUT 600)
  target_compile_definitions(afm_cli_sweep_mpi_tests PRIVATE AFM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(afm_cli_sweep_mpi_tests afm)
endif()

# afm import-log and export-log: a simulated run through a vehicle log and back, the imported
# run read by the product commands, the Lake 227 transects as a log, and the refused logs.
afm_test(afm_cli_import_log_tests
  SOURCES CliImportLogTest.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli
  TIMEOUT 600)
add_dependencies(afm_cli_import_log_tests afm)

# Faults: a disk filling up (RLIMIT_FSIZE) during simulate, import, export-geotiff and sweep;
# SIGINT and SIGTERM during import and export-geotiff; numerical edge cases flown end to end.
afm_test(afm_cli_faults_tests
  SOURCES CliFaultsTest.cpp CliEdgeCasesTest.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS cli
  TIMEOUT 600)
add_dependencies(afm_cli_faults_tests afm)

# ctest starts the longest programs first when it knows their cost (a clean build has no
# record of earlier runs): the seconds each took under the sanitizers, where the whole
# suite is longest. The golden test's is in tests/golden.
set_tests_properties(afm_cli_tests PROPERTIES COST 175)
set_tests_properties(afm_cli_walkthrough PROPERTIES COST 130)
set_tests_properties(afm_cli_correct_nav_tests PROPERTIES COST 60)
set_tests_properties(afm_cli_export_tests PROPERTIES COST 34)
set_tests_properties(afm_cli_import_log_tests PROPERTIES COST 31)
set_tests_properties(afm_cli_faults_tests PROPERTIES COST 30)
