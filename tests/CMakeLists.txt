# The GoogleTest suite. Each folder holds the tests of one module or command
# group; afm_test() builds one test program and registers its tests with CTest.

# afm_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT SECONDS])
# LABELS say what kind of test the program is (docs/development.md): `unit` (the library, in
# process, seconds), `cli` (runs the afm binary), `slow` (over about 20 s in Release; left out
# of the fast subset `ctest -LE slow`). Default: unit. TIMEOUT (default 300 s, far above what
# any library test needs, so that a hang fails rather than blocks) is the limit in a Release
# build; a sanitizer build (AFM_SANITIZERS or AFM_FUZZ), several times slower, gets four times
# as long.
# AFM_TEST_COMPILE_OPTIONS: compile options for the test programs alone, after the build
# type's (the libraries and the afm binary the tests check keep those). scripts/test.sh gives
# -O0: the test programs' own code (GoogleTest's expanded assertions) is no faster to run at
# -O1 or -O3, only about twice as slow to compile (docs/performance.md, "CI time").
set(AFM_TEST_COMPILE_OPTIONS "" CACHE STRING "Compile options for the test programs only (e.g. -O0)")
set(AFM_LSAN_OPTIONS "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan-suppressions.txt:print_suppressions=0")
function(afm_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(AFM_SANITIZERS OR AFM_FUZZ)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 4")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} afm_test_support GTest::gtest GTest::gtest_main afm_warnings)
  target_compile_options(${name} PRIVATE ${AFM_TEST_COMPILE_OPTIONS})
  # One CTest test per program: each process start loads GDAL's ~100 shared
  # libraries, so a process per GoogleTest case would cost minutes under ASan.
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # LeakSanitizer's suppressions (fontconfig's cache, kept until exit by Cairo) for every
  # program: any test that runs `afm plot` needs them.
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "AFM_NO_PROGRESS=1;${AFM_LSAN_OPTIONS}" LABELS "${ARG_LABELS}"
                                          TIMEOUT ${ARG_TIMEOUT})
endfunction()

# Paths every test may need: the bundled data and the afm binary.
add_library(afm_test_support INTERFACE)
target_include_directories(afm_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(afm_test_support INTERFACE afm::core)
target_compile_definitions(afm_test_support INTERFACE
  AFM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  AFM_BINARY="$<TARGET_FILE:afm>")

add_subdirectory(core)
add_subdirectory(terrain)
add_subdirectory(import)
add_subdirectory(cli)
add_subdirectory(mission)
add_subdirectory(mapping)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(behavior)
add_subdirectory(sim)
add_subdirectory(sweep)
add_subdirectory(plot)
add_subdirectory(golden)

# The module boundaries the compiler does not enforce (docs/architecture.md, "Dependencies").
add_test(NAME afm_layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P
                                   ${CMAKE_CURRENT_SOURCE_DIR}/Layering.cmake)
set_tests_properties(afm_layering PROPERTIES LABELS unit)
