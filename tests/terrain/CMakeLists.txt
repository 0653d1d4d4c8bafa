# Tests of terrain: see afm_test() in tests/CMakeLists.txt.
