# libFuzzer targets for the readers of outside input (docs/reliability.md). Built only with
# -DAFM_FUZZ=ON under clang; scripts/fuzz.sh configures, builds and runs them.
#
# With the GoogleTest suite (scripts/test.sh's sanitizer build), the targets link the libraries
# the tests use. Without it (scripts/fuzz.sh's own build-fuzz/), the terrain readers and the
# sweep file reader are compiled here from their own sources, so that the fuzz build need not
# compile the CGAL translation unit, nor the simulator and the analysis that afm_sweep links.
if(AFM_BUILD_TESTS)
  add_library(afm_fuzz_terrain_readers INTERFACE)
  target_link_libraries(afm_fuzz_terrain_readers INTERFACE afm::terrain)
  add_library(afm_fuzz_sweep_reader INTERFACE)
  target_link_libraries(afm_fuzz_sweep_reader INTERFACE afm::sweep)
else()
  add_library(afm_fuzz_terrain_readers STATIC
    ${PROJECT_SOURCE_DIR}/lib/terrain/src/ImportText.cpp
    ${PROJECT_SOURCE_DIR}/lib/terrain/src/Tin.cpp
    ${PROJECT_SOURCE_DIR}/lib/terrain/src/TinFile.cpp)
  target_include_directories(afm_fuzz_terrain_readers PUBLIC ${PROJECT_SOURCE_DIR}/lib/terrain/include)
  target_link_libraries(afm_fuzz_terrain_readers PUBLIC afm::core afm::geo nlohmann_json::nlohmann_json ZLIB::ZLIB)
  add_library(afm_fuzz_sweep_reader STATIC ${PROJECT_SOURCE_DIR}/lib/sweep/src/SweepFile.cpp)
  target_include_directories(afm_fuzz_sweep_reader PUBLIC ${PROJECT_SOURCE_DIR}/lib/sweep/include)
  target_link_libraries(afm_fuzz_sweep_reader PUBLIC afm::core afm::mission)
  target_compile_options(afm_fuzz_terrain_readers PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(afm_fuzz_sweep_reader PRIVATE -fsanitize=fuzzer-no-link)
endif()

function(afm_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(afm_fuzz ${name})
endfunction()

add_custom_target(afm_fuzz)
afm_fuzz_target(fuzz_text afm_fuzz_terrain_readers)
afm_fuzz_target(fuzz_afmtin afm_fuzz_terrain_readers)
afm_fuzz_target(fuzz_mission afm::mission)
afm_fuzz_target(fuzz_override afm::mission)
afm_fuzz_target(fuzz_units afm::core)
afm_fuzz_target(fuzz_sweep afm_fuzz_sweep_reader)
afm_fuzz_target(fuzz_fixes afm::io)
afm_fuzz_target(fuzz_rundir afm::io)
afm_fuzz_target(fuzz_vehicle_log afm::io)
afm_fuzz_target(fuzz_vector afm::geo)
