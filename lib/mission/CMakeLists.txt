afm_module(mission
  SOURCES
    src/Mission.cpp
    src/Schema.cpp
  PUBLIC_DEPS afm::core)
