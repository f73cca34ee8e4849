# tests of src/io
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
# stb_image and stb_image_write, the references of the PNG tests, compiled here and nowhere else.
add_library(phasespace_stb_reference STATIC stb_reference.cpp)
target_include_directories(phasespace_stb_reference SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(phasespace_stb_reference PUBLIC phasespace_io PRIVATE PkgConfig::LIBDEFLATE)
set_source_files_properties(stb_reference.cpp PROPERTIES COMPILE_OPTIONS "-w")
phasespace_add_test(phasespace_io_tests
  SOURCES png_tests.cpp png_decode_tests.cpp atomic_file_tests.cpp
  LIBRARIES phasespace_io phasespace_stb_reference ZLIB::ZLIB)
