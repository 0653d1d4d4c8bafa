# Runs in process: one mission flown to a run directory, or flown for its metrics alone; and
# sweeps of many such runs over a parameter grid and seeds, on a pool of threads.
find_package(Threads REQUIRED)
afm_module(sweep
  SOURCES
    src/Recorders.cpp
    src/SimulateRun.cpp
    src/Stats.cpp
    src/Sweep.cpp
    src/SweepFile.cpp
  PUBLIC_DEPS afm::core afm::sim afm::analysis afm::io afm::mission afm::terrain nlohmann_json::nlohmann_json
  PRIVATE_DEPS Threads::Threads)
