afm_module(sim
  SOURCES
    src/Altimeter.cpp
    src/Lbl.cpp
    src/Navigator.cpp
    src/RunWriter.cpp
    src/SimulateToDirectory.cpp
    src/Simulation.cpp
    src/Vehicle.cpp
  PUBLIC_DEPS afm::core afm::terrain afm::mission afm::behavior afm::io afm::analysis nlohmann_json::nlohmann_json
  PRIVATE_DEPS Eigen3::Eigen)
