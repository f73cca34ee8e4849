phasespace_add_test(phasespace_plot_tests
  SOURCES
    layout_test.cpp
    ticks_test.cpp
  LIBRARIES phasespace_plot)
