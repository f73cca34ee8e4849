# tests of src/render
phasespace_add_test(render_tests
  SOURCES canvas_test.cpp context_test.cpp
  LIBRARIES phasespace_render)
