# Tests of import: see afm_test() in tests/CMakeLists.txt.
