# tests of src/core
phasespace_add_test(phasespace_core_tests
  SOURCES core_test.cpp names_test.cpp sha256_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
