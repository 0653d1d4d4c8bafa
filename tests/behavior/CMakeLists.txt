afm_test(afm_behavior_tests SOURCES BasicTest.cpp PatternsTest.cpp TrenchFinderTest.cpp ContourTrackerTest.cpp RegistryTest.cpp LIBS afm::behavior)
