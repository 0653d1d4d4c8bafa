afm_test(afm_core_tests
  SOURCES
    NumbersTest.cpp
    AtomicFileTest.cpp
    RandomTest.cpp
    ErrorTest.cpp
    UnitsTest.cpp
    LocalFrameTest.cpp
  LIBS afm::core)
