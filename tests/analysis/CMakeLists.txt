# Tests of analysis: see afm_test() in tests/CMakeLists.txt.
afm_test(afm_analysis_tests
  SOURCES
    ContourCompareTest.cpp
    ContourReconTest.cpp
    RunProductsTest.cpp
    TruthCellsTest.cpp
    TruthCheckTest.cpp
    LogImportTest.cpp
    MetricsTest.cpp
    NavCorrectionTest.cpp
    RunNavCorrectionTest.cpp
    ZoneContourTest.cpp
    RunJudgeTest.cpp
  LIBS afm::analysis)
