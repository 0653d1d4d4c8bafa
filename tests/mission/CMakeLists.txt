afm_test(afm_mission_tests SOURCES MissionTest.cpp LIBS afm::mission)
