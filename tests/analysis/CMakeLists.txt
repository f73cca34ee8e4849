phasespace_add_test(phasespace_analysis_tests
  SOURCES
    convergence_test.cpp
    energy_test.cpp
    exact_test.cpp
    geometry_test.cpp
    invariants_test.cpp
    phase_portrait_test.cpp
    stability_test.cpp
    step_matrix_test.cpp
    step_matrix_exact_test.cpp
    yoshida_damping_test.cpp
  LIBRARIES phasespace_analysis GTest::gmock)
# boost::multiprecision (header-only, libboost-dev) for the exact reference analysis
find_package(Boost 1.74 REQUIRED)
target_link_libraries(phasespace_analysis_tests PRIVATE Boost::headers)
