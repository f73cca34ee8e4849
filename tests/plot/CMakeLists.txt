phasespace_add_test(phasespace_plot_tests
  SOURCES
    layout_test.cpp
    ticks_test.cpp
    theme_test.cpp
  LIBRARIES phasespace_plot)

# draw_figure on a Canvas (GL): legend and note placement, density panels, on rendered pixels.
phasespace_add_test(phasespace_plot_draw_tests
  SOURCES draw_test.cpp density_test.cpp
  LIBRARIES phasespace_plot phasespace_render
  ENVIRONMENT LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan-mesa.supp:print_suppressions=0)
