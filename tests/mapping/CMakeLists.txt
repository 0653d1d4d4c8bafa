afm_test(afm_mapping_tests SOURCES GridMapsTest.cpp DetectorTest.cpp CandidatesTest.cpp RankingTest.cpp UnmappedTest.cpp PingMapperTest.cpp LevelCrossingsTest.cpp LIBS afm::mapping)
