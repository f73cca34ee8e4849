phasespace_add_test(phasespace_core_tests
  SOURCES
    names_test.cpp
  LIBRARIES phasespace_core)
