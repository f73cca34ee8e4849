# tests of src/io
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
# stb_image and stb_image_write, the references of the PNG tests, compiled here and nowhere else.
add_library(phasespace_reference_codec STATIC reference_codec.cpp)
target_include_directories(phasespace_reference_codec SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(phasespace_reference_codec PUBLIC phasespace_io PRIVATE PkgConfig::LIBDEFLATE)
set_source_files_properties(reference_codec.cpp PROPERTIES COMPILE_OPTIONS "-w")
phasespace_add_test(phasespace_io_tests
  SOURCES png_tests.cpp png_decode_tests.cpp atomic_file_tests.cpp bounded_io_tests.cpp
          image_file_tests.cpp video_read_tests.cpp
  LIBRARIES phasespace_io phasespace_reference_codec ZLIB::ZLIB)
