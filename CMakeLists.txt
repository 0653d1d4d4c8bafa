cmake_minimum_required(VERSION 3.22)
project(afm VERSION 0.1.0 DESCRIPTION "Adaptive feature mapping for AUVs" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AFM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AFM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(AFM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(AFM_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AFM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; see scripts/fuzz.sh)" OFF)
option(AFM_WITH_MPI "Build afm sweep with MPI (Open MPI, libopenmpi-dev): mpirun -n N afm sweep …" OFF)

# Third-party packages, each found once here.
find_package(GDAL 3.6 REQUIRED)             # raster/vector input and output (geo, terrain)
find_package(PROJ 9.1 REQUIRED CONFIG)      # CRS and coordinate transformation (geo)
find_package(CGAL 5.5 REQUIRED)             # Delaunay triangulation (terrain, one translation unit)
find_package(Eigen3 3.4 REQUIRED NO_MODULE) # least squares (sim, analysis)
find_package(Ceres 2.1 REQUIRED)            # robust non-linear least squares: navigation-bias estimation (analysis)
find_package(CLI11 REQUIRED)                # command-line parsing (apps/afm)
find_package(nlohmann_json 3.10 REQUIRED)   # JSON reports
find_package(ZLIB REQUIRED)                 # CRC-32 of the TIN file
find_package(PkgConfig REQUIRED)            # Cairo ships only a pkg-config file
pkg_check_modules(Cairo REQUIRED IMPORTED_TARGET cairo)  # figures of afm plot (PNG, SVG, PDF)

include(cmake/AfmTarget.cmake)

add_subdirectory(lib/core)
add_subdirectory(lib/geo)
add_subdirectory(lib/terrain)
add_subdirectory(lib/mission)
add_subdirectory(lib/mapping)
add_subdirectory(lib/io)
add_subdirectory(lib/analysis)
add_subdirectory(lib/behavior)
add_subdirectory(lib/sim)
add_subdirectory(lib/plot)
add_subdirectory(lib/sweep)
add_subdirectory(apps/afm)

if(AFM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AFM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(AFM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

include(cmake/AfmInstall.cmake)
