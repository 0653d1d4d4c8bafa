configure_file(src/Version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/Version.cpp @ONLY)
afm_module(core
  SOURCES
    src/AtomicFile.cpp
    src/Hash.cpp
    src/Memory.cpp
    src/Numbers.cpp
    src/Progress.cpp
    src/Random.cpp
    src/Units.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/Version.cpp)
