phasespace_add_test(phasespace_scene_tests
  SOURCES
    scene_test.cpp
    scene_errors_test.cpp
    budget_test.cpp
    figure_size_test.cpp
    force_scene_test.cpp
  LIBRARIES phasespace_scene GTest::gmock)
