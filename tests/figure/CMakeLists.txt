phasespace_add_test(phasespace_figure_tests
  SOURCES
    figure_test.cpp
    lecture_figs_test.cpp
    schemes_test.cpp
    limits_test.cpp
    stability_figure_test.cpp
    cost_test.cpp
    density_figure_test.cpp
    density_stream_test.cpp
    contrast_test.cpp
    portrait_figure_test.cpp
  LIBRARIES phasespace_figure GTest::gmock)
