# Tests of cli: see afm_test() in tests/CMakeLists.txt.
