afm_module(behavior
  SOURCES
    src/Arbiter.cpp
    src/Basic.cpp
    src/Patterns.cpp
    src/ContourTracker.cpp
    src/Registry.cpp
    src/TrenchFinder.cpp
  PUBLIC_DEPS afm::core afm::mapping afm::mission)
