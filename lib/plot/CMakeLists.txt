# Figures of a run directory (afm plot); Cairo stays private (src/ only).
afm_module(plot
  SOURCES
    src/Plot.cpp
  PUBLIC_DEPS afm::core afm::io afm::terrain nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::Cairo)
