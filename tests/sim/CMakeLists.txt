phasespace_add_test(phasespace_sim_tests
  SOURCES
    butcher_test.cpp
    column_program_test.cpp
    elementary_test.cpp
    force_test.cpp
    initial_conditions_test.cpp
    notes_schemes_test.cpp
    recording_test.cpp
    run_test.cpp
    stepper_test.cpp
  LIBRARIES phasespace_sim GTest::gmock)
