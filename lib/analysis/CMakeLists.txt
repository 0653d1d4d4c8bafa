# Ground truth and run metrics of a simulated mapping mission.
afm_module(analysis
  SOURCES
    src/Metrics.cpp
    src/RunEvaluation.cpp
    src/TruthCells.cpp
  PUBLIC_DEPS afm::core afm::terrain afm::mapping afm::io afm::mission nlohmann_json::nlohmann_json)
