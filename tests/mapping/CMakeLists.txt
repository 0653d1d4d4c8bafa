afm_test(afm_mapping_tests SOURCES GridMapsTest.cpp DetectorTest.cpp CandidatesTest.cpp RankingTest.cpp UnmappedTest.cpp LIBS afm::mapping)
