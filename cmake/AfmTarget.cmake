# Common compile settings for every afm target.
add_library(afm_warnings INTERFACE)
target_compile_options(afm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports -Wrestrict inside libstdc++'s std::string concatenation at -O2/-O3
# (GCC bug 105329, a false positive); it is not about afm's code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(afm_warnings INTERFACE -Wno-restrict)
endif()
if(AFM_WARNINGS_AS_ERRORS)
  target_compile_options(afm_warnings INTERFACE -Werror)
endif()
if(AFM_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis gives false -Wmaybe-uninitialized under the sanitizers' instrumentation
  # (in libstdc++'s own std::function and std::regex at -O1); the Release build keeps the
  # warning as an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(afm_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(AFM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AFM_FUZZ=ON needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library is instrumented for coverage and checked; only the fuzz targets link
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# afm_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
function(afm_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(afm_${name} ${ARG_SOURCES})
  add_library(afm::${name} ALIAS afm_${name})
  set_target_properties(afm_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME afm_${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(afm_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(afm_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:afm_warnings>)
  set_property(GLOBAL APPEND PROPERTY AFM_MODULES afm_${name})
endfunction()
