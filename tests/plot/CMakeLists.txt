# Tests of plot: see afm_test() in tests/CMakeLists.txt. They read the PNGs back with Cairo.
afm_test(afm_plot_tests
  SOURCES PlotTest.cpp
  LIBS afm::plot afm::terrain PkgConfig::Cairo)
