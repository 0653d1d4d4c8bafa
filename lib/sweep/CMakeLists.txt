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
# MPI: rank 0 hands out runs, the other ranks fly them (src/SweepMpi.cpp); without it, one process.
if(AFM_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(afm_sweep PRIVATE src/SweepMpi.cpp)
  target_link_libraries(afm_sweep PRIVATE MPI::MPI_CXX)
else()
  target_sources(afm_sweep PRIVATE src/SweepNoMpi.cpp)
endif()
