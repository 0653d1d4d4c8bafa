afm_module(behavior
  SOURCES
    src/Arbiter.cpp
    src/Basic.cpp
    src/Patterns.cpp
  PUBLIC_DEPS afm::core)
