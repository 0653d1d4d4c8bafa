# afm::sweep: the sweep file, its runs, the journal and tables, the summary statistics.
afm_test(afm_sweep_tests SOURCES SweepFileTest.cpp SweepRunTest.cpp StatsTest.cpp
  LIBS afm::sweep afm::analysis afm::terrain)
