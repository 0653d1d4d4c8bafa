# The simulator: it hands its records to a recorder and knows no file format.
afm_module(sim
  SOURCES
    src/Altimeter.cpp
    src/Lbl.cpp
    src/MissionChecks.cpp
    src/Navigator.cpp
    src/Simulation.cpp
    src/Vehicle.cpp
    src/ZoneCoverage.cpp
  PUBLIC_DEPS afm::core afm::terrain afm::mission afm::behavior nlohmann_json::nlohmann_json
  PRIVATE_DEPS Eigen3::Eigen)
