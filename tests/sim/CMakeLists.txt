afm_test(afm_sim_tests SOURCES LblTest.cpp NavigatorTest.cpp AltimeterTest.cpp SimulationTest.cpp NavErrorCasesTest.cpp LIBS afm::sim afm::terrain)
