afm_test(afm_core_tests SOURCES NumbersTest.cpp LIBS afm::core)
