phasespace_add_test(phasespace_analysis_tests
  SOURCES
    convergence_test.cpp
    energy_test.cpp
    exact_test.cpp
    geometry_test.cpp
    invariants_test.cpp
    stability_test.cpp
    step_matrix_test.cpp
  LIBRARIES phasespace_analysis GTest::gmock)
