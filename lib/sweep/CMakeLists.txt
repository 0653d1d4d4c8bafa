# Runs in process: one mission flown to a run directory, or flown for its metrics alone.
afm_module(sweep
  SOURCES
    src/Recorders.cpp
    src/SimulateRun.cpp
  PUBLIC_DEPS afm::core afm::sim afm::analysis afm::io afm::mission afm::terrain nlohmann_json::nlohmann_json)
