# tests of src/io
find_package(ZLIB REQUIRED)
phasespace_add_test(phasespace_io_tests
  SOURCES png_tests.cpp png_decode_tests.cpp atomic_file_tests.cpp
  LIBRARIES phasespace_io ZLIB::ZLIB)
