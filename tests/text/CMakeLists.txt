# tests of src/render, CPU side (font atlas, markup layout)
phasespace_add_test(phasespace_text_tests
  SOURCES text_tests.cpp
  LIBRARIES phasespace_text)
