find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(GIFLIB REQUIRED IMPORTED_TARGET libgif)
# Debian's libstb-dev installs the single-file headers under /usr/include/stb; the
# implementations are compiled once, in stb_impl.cpp (Debian's libstb.a is not linked).
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

add_library(phasespace_io STATIC
  atomic_file.cpp
  gif.cpp
  image.cpp
  png.cpp
  stb_impl.cpp
)
phasespace_include_root(phasespace_io io)
target_include_directories(phasespace_io SYSTEM PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(phasespace_io PUBLIC phasespace_core PRIVATE PkgConfig::LIBDEFLATE
                      PUBLIC PkgConfig::GIFLIB)
# Third-party code: keep our warnings for our files only.
set_source_files_properties(stb_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
