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
if(AFM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AFM_FUZZ=ON needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
# AFM_FUZZ implies the sanitizers: the fuzz targets run under ASan and UBSan, and a build with
# both AFM_FUZZ and the GoogleTest suite serves the sanitizer suite and the fuzz pass at once
# (scripts/test.sh; docs/reliability.md, "In CI").
if(AFM_SANITIZERS OR AFM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis gives false -Wmaybe-uninitialized under the sanitizers' instrumentation
  # (in libstdc++'s own std::function and std::regex at -O1); the Release build keeps the
  # warning as an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(afm_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
# AFM_FUZZ: the modules the fuzz targets reach (tests/fuzz/CMakeLists.txt) are instrumented
# for libFuzzer's coverage (-fsanitize=fuzzer-no-link), and so are the targets themselves;
# only the targets link libFuzzer's main. The other modules, the afm binary and the test
# programs are not: the sanitizer suite runs them as fast as in a sanitizer build without
# AFM_FUZZ, and the sanitizer runtime supplies the coverage callbacks the instrumented
# modules call there, which then do nothing.
set(AFM_FUZZ_MODULES core geo terrain mission mapping io sweep)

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
  if(AFM_FUZZ AND name IN_LIST AFM_FUZZ_MODULES)
    target_compile_options(afm_${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  set_property(GLOBAL APPEND PROPERTY AFM_MODULES afm_${name})
endfunction()
