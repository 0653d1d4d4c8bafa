afm_test(afm_sim_tests SOURCES LblTest.cpp NavigatorTest.cpp AltimeterTest.cpp SimulationTest.cpp NavErrorCasesTest.cpp
    RecorderTest.cpp
  LIBS afm::sim afm::sweep afm::terrain)
