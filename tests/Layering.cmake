# The module boundaries of docs/architecture.md that the compiler does not enforce, checked on
# the sources: `cmake -DROOT=<source dir> -P tests/Layering.cmake` exits non-zero naming the
# file and the rule it breaks.
#  - lib/sim knows no file format and nothing of judging: it includes nothing from io or analysis;
#  - lib/analysis, lib/io and lib/plot read a run through io's run model: they never parse a
#    mission script again (mission::loadMission, parseMission).
set(broken "")
file(GLOB_RECURSE sim_sources "${ROOT}/lib/sim/*.cpp" "${ROOT}/lib/sim/*.hpp")
foreach(f IN LISTS sim_sources)
  file(STRINGS "${f}" hits REGEX "#include [<\"]afm/(io|analysis)/")
  if(hits)
    file(RELATIVE_PATH rel "${ROOT}" "${f}")
    list(APPEND broken "${rel} includes io or analysis (lib/sim must not): ${hits}")
  endif()
endforeach()
file(GLOB_RECURSE reader_sources "${ROOT}/lib/analysis/*.cpp" "${ROOT}/lib/analysis/*.hpp" "${ROOT}/lib/io/*.cpp"
     "${ROOT}/lib/io/*.hpp" "${ROOT}/lib/plot/*.cpp" "${ROOT}/lib/plot/*.hpp")
foreach(f IN LISTS reader_sources)
  file(STRINGS "${f}" hits REGEX "(loadMission|parseMission)[ ]*\\(")
  if(hits)
    file(RELATIVE_PATH rel "${ROOT}" "${f}")
    list(APPEND broken "${rel} parses a mission script (read mission.msn through io::RunDirectory instead): ${hits}")
  endif()
endforeach()
if(broken)
  list(JOIN broken "\n" text)
  message(FATAL_ERROR "module boundaries broken:\n${text}")
endif()
message(STATUS "module boundaries hold")
